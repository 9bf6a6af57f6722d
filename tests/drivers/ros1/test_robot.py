#!/usr/bin/env python3
"""A differential-drive robot for ROS 1 tests: what seekd-ros1-driver talks to on a real robot.

On a map_server map (YAML + PGM) it serves a move_base action that drives straight to the goal
at a set speed (feedback on the way, preemptable), integrates cmd_vel, and publishes odom, tf
(map -> odom -> base_link -> camera), a LaserScan cast on the map and a small camera image with
its CameraInfo. Private parameters: ~map (YAML path), ~start "x,y,yaw", ~speed (m/s),
~fail_goals "1,3" (goal numbers, from 1, that move_base aborts), ~stall_goals (goals that never
arrive until preempted).
"""
import math
import os
import threading

import actionlib
import rospy
from geometry_msgs.msg import Quaternion, TransformStamped, Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseFeedback, MoveBaseResult
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from tf2_msgs.msg import TFMessage

RATE_HZ = 20


def quaternion(yaw, pitch=0.0):
    """Yaw about z, then pitch about the turned y axis (positive: nose down), as tf composes."""
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    return Quaternion(-sy * sp, cy * sp, sy * cp, cy * cp)


# The camera's mount on base_link: raised and pitched down, in a body frame (x forward, z up)
# named "camera", not an optical frame, as many robots' URDFs stamp their images.
CAMERA_MOUNT = {"x": 0.1, "z": 0.8, "pitch": 0.4}


def read_map(yaml_path):
    """The occupancy grid as rows of booleans (True: occupied), row 0 at the bottom."""
    fields = {}
    for line in open(yaml_path):
        if ":" in line:
            k, v = line.split(":", 1)
            fields[k.strip()] = v.strip()
    image = os.path.join(os.path.dirname(yaml_path), fields["image"])
    resolution = float(fields["resolution"])
    origin = [float(v) for v in fields["origin"].strip("[]").split(",")]
    data = open(image, "rb").read()
    parts, pos = [], 0
    while len(parts) < 4:  # P5 width height maxval, separated by whitespace and comments
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos)
            continue
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        parts.append(data[start:pos])
    width, height = int(parts[1]), int(parts[2])
    pixels = data[pos + 1:]
    rows = []
    for r in range(height):
        row = pixels[(height - 1 - r) * width:(height - r) * width]
        rows.append([(255 - p) / 255.0 > 0.65 for p in row])
    return rows, resolution, origin


class TestRobot:
    def __init__(self):
        self.grid, self.resolution, self.origin = read_map(rospy.get_param("~map"))
        x, y, yaw = [float(v) for v in rospy.get_param("~start", "0,0,0").split(",")]
        self.pose = [x, y, yaw]
        self.twist = (0.0, 0.0)
        self.speed = float(rospy.get_param("~speed", 1.0))
        self.fail = {int(v) for v in str(rospy.get_param("~fail_goals", "")).split(",") if v}
        self.stall = {int(v) for v in str(rospy.get_param("~stall_goals", "")).split(",") if v}
        self.goals = 0
        self.lock = threading.Lock()
        self.odom_pub = rospy.Publisher("odom", Odometry, queue_size=10)
        self.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        self.scan_pub = rospy.Publisher("scan", LaserScan, queue_size=1)
        self.image_pub = rospy.Publisher("camera/image_raw", Image, queue_size=1)
        self.info_pub = rospy.Publisher("camera/camera_info", CameraInfo, queue_size=1)
        rospy.Subscriber("cmd_vel", Twist, self.on_cmd_vel)
        self.server = actionlib.SimpleActionServer("move_base", MoveBaseAction, self.execute,
                                                   auto_start=False)
        self.server.start()

    def occupied(self, x, y):
        c = int((x - self.origin[0]) / self.resolution)
        r = int((y - self.origin[1]) / self.resolution)
        if r < 0 or r >= len(self.grid) or c < 0 or c >= len(self.grid[0]):
            return True
        return self.grid[r][c]

    def on_cmd_vel(self, msg):
        with self.lock:
            self.twist = (msg.linear.x, msg.angular.z)

    def execute(self, goal):
        self.goals += 1
        number = self.goals
        # Read at each goal, so that a test can stall the next one (rosparam set).
        self.stall = {int(v) for v in str(rospy.get_param("~stall_goals", "")).split(",") if v}
        print(f"goal {number} started", flush=True)
        gx, gy = goal.target_pose.pose.position.x, goal.target_pose.pose.position.y
        q = goal.target_pose.pose.orientation
        gyaw = 2 * math.atan2(q.z, q.w)
        rate = rospy.Rate(RATE_HZ)
        while not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                print(f"goal {number} preempted", flush=True)
                self.server.set_preempted(MoveBaseResult(), "preempted")
                return
            if number in self.fail:
                print(f"goal {number} aborted", flush=True)
                self.server.set_aborted(MoveBaseResult(), "no valid plan to the goal")
                return
            with self.lock:
                x, y, _ = self.pose
                d = math.hypot(gx - x, gy - y)
                step = self.speed / RATE_HZ
                if number not in self.stall:
                    if d <= step:
                        self.pose = [gx, gy, gyaw]
                    else:
                        heading = math.atan2(gy - y, gx - x)
                        self.pose = [x + step * math.cos(heading), y + step * math.sin(heading),
                                     heading]
            fb = MoveBaseFeedback()
            fb.base_position.header.frame_id = "map"
            fb.base_position.pose.position.x, fb.base_position.pose.position.y = self.pose[:2]
            self.server.publish_feedback(fb)
            if number not in self.stall and d <= step:
                print(f"goal {number} reached at ({gx:.2f}, {gy:.2f})", flush=True)
                self.server.set_succeeded(MoveBaseResult(), "goal reached")
                return
            rate.sleep()

    def integrate(self):
        with self.lock:
            v, w = self.twist
            x, y, yaw = self.pose
            yaw += w / RATE_HZ
            self.pose = [x + v / RATE_HZ * math.cos(yaw), y + v / RATE_HZ * math.sin(yaw), yaw]

    def transform(self, parent, child, x, y, z, yaw, stamp, pitch=0.0):
        t = TransformStamped()
        t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, parent, child
        t.transform.translation.x, t.transform.translation.y = x, y
        t.transform.translation.z = z
        t.transform.rotation = quaternion(yaw, pitch)
        return t

    def scan(self, stamp):
        s = LaserScan()
        s.header.stamp, s.header.frame_id = stamp, "base_link"
        s.angle_min, s.angle_max = -math.pi / 2, math.pi / 2
        s.angle_increment = math.pi / 90
        s.range_min, s.range_max = 0.05, 3.5
        x, y, yaw = self.pose
        for i in range(91):
            a = yaw + s.angle_min + i * s.angle_increment
            r = s.range_min
            while r < s.range_max and not self.occupied(x + r * math.cos(a), y + r * math.sin(a)):
                r += self.resolution
            s.ranges.append(r if r < s.range_max else float("inf"))
        return s

    def camera(self, stamp):
        image = Image(height=48, width=64, encoding="rgb8", step=64 * 3)
        image.header.stamp, image.header.frame_id = stamp, "camera"
        image.data = bytes([(i * 7) % 256 for i in range(48 * 64 * 3)])
        info = CameraInfo(height=48, width=64)
        info.header = image.header
        info.K = [50.0, 0, 32.0, 0, 50.0, 24.0, 0, 0, 1]
        return image, info

    def run(self):
        print("test robot ready", flush=True)
        rate = rospy.Rate(RATE_HZ)
        tick = 0
        while not rospy.is_shutdown():
            self.integrate()
            stamp = rospy.Time.now()
            x, y, yaw = self.pose
            odom = Odometry()
            odom.header.stamp, odom.header.frame_id, odom.child_frame_id = stamp, "odom", "base_link"
            odom.pose.pose.position.x, odom.pose.pose.position.y = x, y
            odom.pose.pose.orientation = quaternion(yaw)
            self.odom_pub.publish(odom)
            self.tf_pub.publish(TFMessage([
                self.transform("map", "odom", 0, 0, 0, 0, stamp),
                self.transform("odom", "base_link", x, y, 0, yaw, stamp),
                self.transform("base_link", "camera", CAMERA_MOUNT["x"], 0, CAMERA_MOUNT["z"], 0,
                               stamp, CAMERA_MOUNT["pitch"])]))
            if tick % 2 == 0:
                self.scan_pub.publish(self.scan(stamp))
                image, info = self.camera(stamp)
                self.image_pub.publish(image)
                self.info_pub.publish(info)
            tick += 1
            rate.sleep()


if __name__ == "__main__":
    rospy.init_node("test_robot")
    TestRobot().run()
