#!/usr/bin/env python3
"""seekd on a ROS 1 robot, end to end: seekd → `remote` → seekd-ros1-driver → ROS → a robot.

Starts a real rosmaster on a free loopback port, the test robot (test_robot.py: move_base,
odom, tf, a laser scan, a camera) on the arena map, and seekd-ros1-driver. First the driver
protocol directly (Describe, a session, GetPose from tf, Rotate and DriveStraight closed on
odometry, ObstructionAhead from the scan, Capture from the camera); then seekd searches the
arena through it: move_base aborts its first goal (a recovery follows), every location is
driven to, and the search ends INCOMPLETE because this robot has no detector yet, naming that
reason; a cancelled search preempts the move_base goal. Exits 77 (skipped) without ROS 1.
"""
import argparse
import math
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import xmlrpc.client

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from driver_process_test import Process, check, fail, wait_for  # noqa: E402


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    parser = argparse.ArgumentParser()
    for flag in ["--seekd", "--seekctl", "--ros1-driver", "--data", "--proto"]:
        parser.add_argument(flag, required=True)
    args = parser.parse_args()
    rosmaster = shutil.which("rosmaster")
    if not rosmaster or not os.path.exists(args.ros1_driver):
        print("SKIP: ROS 1 is not installed (bash scripts/install-deps.sh ros1)")
        sys.exit(77)
    work = tempfile.mkdtemp(prefix="seekd-ros1-")
    children = []
    try:
        run(args, work, children, rosmaster)
    finally:
        for c in reversed(children):
            c.kill()
        shutil.rmtree(work, ignore_errors=True)
    print("1 passed, 0 failed")


def ros_env(work, port):
    return dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_HOSTNAME="127.0.0.1",
                ROS_HOME=os.path.join(work, "ros"), ROS_LOG_DIR=os.path.join(work, "ros", "log"))


def start_master(rosmaster, env, port):
    master = subprocess.Popen([rosmaster, "--core", "-p", str(port)], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    proxy = xmlrpc.client.ServerProxy(f"http://127.0.0.1:{port}")

    def up():
        try:
            return proxy.getSystemState("/test")[0] == 1
        except OSError:
            return False
    wait_for(up, "rosmaster to answer")
    return master


def stubs(args, work):
    out = os.path.join(work, "stubs")
    os.makedirs(out, exist_ok=True)
    subprocess.run(["protoc", f"-I{args.proto}", f"--python_out={out}", f"--grpc_python_out={out}",
                    "--plugin=protoc-gen-grpc_python=/usr/bin/grpc_python_plugin",
                    os.path.join(args.proto, "seekd/driver/v1/driver.proto")], check=True)
    sys.path.insert(0, out)
    import grpc
    from seekd.driver.v1 import driver_pb2, driver_pb2_grpc
    return grpc, driver_pb2, driver_pb2_grpc


def check_protocol(args, work, port):
    grpc, pb, rpc = stubs(args, work)
    stub = rpc.RobotDriverStub(grpc.insecure_channel(f"127.0.0.1:{port}"))
    info = stub.Describe(pb.DescribeRequest(), timeout=5)
    check(info.robot_id == "ros-1" and pb.CAPTURE in info.capabilities, f"Describe: {info}")
    # Its fixed camera in 3D, from its parameters (pitch 25 degrees), for furniture with levels.
    camera = info.camera
    check(abs(camera.mount_height_m - 1.2) < 1e-9 and
          abs(camera.pitch_min_rad - math.radians(25)) < 1e-9 and
          camera.pitch_max_rad == camera.pitch_min_rad and pb.TILT_CAMERA not in info.capabilities,
          f"Describe's camera: {camera}")
    session = stub.StartSession(pb.StartSessionRequest(lease_ms=1000, client="test"), timeout=5)
    beating = threading.Event()

    def keep_alive():  # as seekd's remote adapter does, from a thread of its own
        while not beating.wait(0.2):
            stub.Heartbeat(pb.HeartbeatRequest(session=session.session), timeout=2)
    threading.Thread(target=keep_alive, daemon=True).start()

    def pose():
        return stub.GetPose(pb.GetPoseRequest(), timeout=5).pose

    wait_for(lambda: abs(pose().x - 8.5) < 0.05, "the pose from tf")
    start = pose()
    stub.Rotate(pb.RotateRequest(session=session.session, angle_rad=math.pi / 2), timeout=10)
    turned = math.remainder(pose().yaw - start.yaw, 2 * math.pi)
    check(abs(turned - math.pi / 2) < 0.25, f"Rotate(pi/2) turned {turned:.3f} rad")
    before = pose()
    stub.DriveStraight(pb.DriveStraightRequest(session=session.session, distance_m=0.3), timeout=10)
    moved = math.hypot(pose().x - before.x, pose().y - before.y)
    check(abs(moved - 0.3) < 0.1, f"DriveStraight(0.3) moved {moved:.3f} m")
    # Facing +y from (8.5, ~6.8) the arena's wall is about a metre away.
    near = stub.ObstructionAhead(pb.ObstructionAheadRequest(range_m=2.0), timeout=5).obstructed
    far = stub.ObstructionAhead(pb.ObstructionAheadRequest(range_m=0.05), timeout=5).obstructed
    check(near and not far, f"ObstructionAhead: 2 m {near}, 0.05 m {far}")
    frame = stub.Capture(pb.CaptureRequest(), timeout=5)
    check(frame.data[:8] == b"\x89PNG\r\n\x1a\n" and frame.width == 64 and
          frame.intrinsics.fx == 50 and abs(frame.camera_pose.z - 0.8) < 1e-6,
          f"Capture: {frame.media_type} {frame.width}x{frame.height} {frame.intrinsics}")
    check_optical_pose(frame, pose())
    # Back to where the search starts; the session then lapses, as when seekd takes over.
    stub.Rotate(pb.RotateRequest(session=session.session, angle_rad=-math.pi / 2), timeout=10)
    stub.DriveStraight(pb.DriveStraightRequest(session=session.session, distance_m=-0.3),
                       timeout=10)
    beating.set()


def rotate(q, v):
    """v turned by the unit quaternion q (x, y, z, w)."""
    x, y, z, w = q
    vx, vy, vz = v
    # t = 2 q_vec x v; v' = v + w t + q_vec x t
    tx, ty, tz = 2 * (y * vz - z * vy), 2 * (z * vx - x * vz), 2 * (x * vy - y * vx)
    return (vx + w * tx + y * tz - z * ty, vy + w * ty + z * tx - x * tz,
            vz + w * tz + x * ty - y * tx)


def check_optical_pose(frame, robot):
    """The frame's pose is the optical frame's (z forward, x right): the principal ray of the
    test robot's camera, 0.8 m up and pitched down 0.4 rad, meets the floor 0.8 / tan(0.4) m
    ahead of the mount, and the image's x axis points to the robot's right."""
    p = frame.camera_pose
    q = (p.qx, p.qy, p.qz, p.qw)
    forward = rotate(q, (0, 0, 1))
    check(forward[2] < 0, f"the camera's z axis {forward} does not point down to the floor")
    t = -p.z / forward[2]
    hit = (p.x + t * forward[0], p.y + t * forward[1])
    ahead = 0.1 + 0.8 / math.tan(0.4)
    expected = (robot.x + ahead * math.cos(robot.yaw), robot.y + ahead * math.sin(robot.yaw))
    error = math.hypot(hit[0] - expected[0], hit[1] - expected[1])
    check(error < 0.10, f"the image centre meets the floor at ({hit[0]:.2f}, {hit[1]:.2f}), "
                        f"{error:.2f} m from ({expected[0]:.2f}, {expected[1]:.2f})")
    right = rotate(q, (1, 0, 0))
    check(abs(right[0] - math.sin(robot.yaw)) < 0.05 and abs(right[1] + math.cos(robot.yaw)) < 0.05,
          f"the image's x axis {right} is not the robot's right")
    print(f"Capture: the optical pose places the image centre {error * 100:.1f} cm from the truth")


def run(args, work, children, rosmaster):
    port = free_port()
    env = ros_env(work, port)
    master = start_master(rosmaster, env, port)
    try:
        run_with_master(args, work, children, env)
    finally:
        master.kill()
        master.wait()


def run_with_master(args, work, children, env):
    here = os.path.dirname(os.path.abspath(__file__))
    robot = Process([sys.executable, os.path.join(here, "test_robot.py"),
                     f"_map:={os.path.join(args.data, 'arena.yaml')}", "_start:=8.5,6.5,3.14159",
                     "_speed:=4.0", "_fail_goals:=1"], env=env, pattern=r"test robot ready")
    children.append(robot)
    driver = Process([args.ros1_driver, "_listen:=127.0.0.1:0", "_robot_id:=ros-1",
                      "_linear_mps:=0.3", "_angular_rps:=0.8", "_camera_height_m:=1.2",
                      "_camera_pitch_deg:=25"], env=env)
    children.append(driver)
    check_protocol(args, work, driver.port)

    config = os.path.join(work, "seekd.yaml")
    with open(config, "w") as f:
        f.write("anonymous: admin\nrobots:\n"
                f"  - {{id: ros-1, adapter: remote, address: '127.0.0.1:{driver.port}'}}\n")
    seekd = Process([args.seekd, "--config", config, "--listen", "127.0.0.1:0",
                     "--http-listen", "127.0.0.1:0",
                     "--db", os.path.join(work, "seekd.db")])
    children.append(seekd)

    def seekctl(*argv, timeout=120):
        return subprocess.run([args.seekctl, "--server", f"127.0.0.1:{seekd.port}", *argv],
                              capture_output=True, text=True, timeout=timeout)

    seekctl("map", "import", "arena", os.path.join(args.data, "arena.yaml"))
    seekctl("location", "import", "arena", os.path.join(args.data, "arena.geojson"))
    wait_for(lambda: re.search(r"ros-1\s+remote\s+IDLE", seekctl("robot", "list").stdout),
             "seekd to reach the driver (the test's session lapses first)")
    r = seekctl("search", "start", "--objects", "glasses", "--robot", "ros-1", "--watch", "-v")
    shown = r.stdout + r.stderr
    check(r.returncode == 4 and "INCOMPLETE" in shown and "has no detector" in shown,
          f"search through ROS: rc={r.returncode} {shown[-2000:]}")
    check("move_base aborted the goal: no valid plan" in shown,
          f"the aborted goal is not named: {shown[-2000:]}")
    reached = re.findall(r"goal \d+ reached", robot.output())
    check(len(reached) >= 5, f"move_base reached {len(reached)} goals: {robot.output()[-1500:]}")

    # The next goal never arrives (the robot is told so through the parameter server); the
    # search is cancelled while move_base drives to it.
    following = len(re.findall(r"goal \d+ started", robot.output())) + 1
    master = xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"])
    master.setParam("/test", "/test_robot/stall_goals", str(following))
    r = seekctl("search", "start", "--objects", "glasses", "--robot", "ros-1")
    search_id = re.search(r"started (\S+)", r.stdout).group(1)
    wait_for(lambda: f"goal {following} started" in robot.output(), "the stalled goal")
    check(seekctl("search", "cancel", search_id).returncode == 0, "cancel")
    wait_for(lambda: f"goal {following} preempted" in robot.output(),
             "the move_base goal to be preempted")


if __name__ == "__main__":
    main()
