#!/usr/bin/env python3
"""A complete small robot driver for seekd, in Python (grpcio): start your own from here.

It serves the robot driver protocol (proto/seekd/driver/v1/driver.proto) for a pretend robot
that moves at a set speed and sees the objects it is told about within a few metres. Replace the
methods of `Robot` with calls to your robot's stack; `Driver` keeps the protocol's rules
(sessions and their lease, stop on cancel, status codes) and needs no change.

Stubs: generate them once from the proto, e.g.
    protoc -I proto --python_out=stubs --grpc_python_out=stubs \
        --plugin=protoc-gen-grpc_python=/usr/bin/grpc_python_plugin \
        proto/seekd/driver/v1/driver.proto
and run with PYTHONPATH=stubs. Then point seekd at it (seekd.yaml):
    robots:
      - {id: my-robot, adapter: remote, address: "127.0.0.1:50071"}

With --camera SCENE.json it also has a pretend camera (the CAPTURE capability) that shows real
photographs: each of the scene's views is a photo of an object standing at a place on the map,
shown when the robot is near it and facing it, aimed so that the object's foot in the photo
lies where the object stands; otherwise the scene's photo of nothing. Then seekd can find the
objects in its frames itself (`detector: category`, `opencv` or `combined`):
    {"hfov_deg": 60, "height_m": 1.0,
     "nothing": {"photo": "brick.jpg", "size": [512, 512]},
     "views": [{"photo": "coffee.jpg", "size": [600, 400], "at": [2.6, 1.9, 0.45],
                "foot_px": [300, 290]}]}
Paths are relative to the scene file; sizes are the photos' pixels; `at` is x, y and the
height of the surface the object stands on; `foot_px` where in the photo it stands.
"""
import argparse
import json
import math
import os
import secrets
import sys
import threading
import time
from concurrent import futures

import grpc

from seekd.driver.v1 import driver_pb2 as pb
from seekd.driver.v1 import driver_pb2_grpc as rpc

MAX_LEASE_S = 0.9  # with the 50 ms check, the robot stops within 1 s of the last heartbeat


class Stopped(Exception):
    """A motion ended by Stop (or by the session's lapse)."""


class Robot:
    """The robot itself. Everything here is pretend: a point that moves at a set speed on its own
    clock (virtual when time_scale is 0, else paced against the wall clock)."""

    def __init__(self, pose, speed, turn_speed, time_scale, objects, see_m):
        self.lock = threading.Lock()
        self.pose = list(pose)  # x, y, yaw in the map frame
        self.speed, self.turn_speed = speed, turn_speed
        self.time_scale = time_scale
        self.objects = objects  # name -> (x, y)
        self.see_m = see_m
        self.clock_s = 0.0
        self.stopped = threading.Event()

    def now(self):
        with self.lock:
            return self.clock_s

    def _spend(self, seconds):
        """Lets `seconds` of robot time pass; raises Stopped when stopped meanwhile."""
        self.stopped.clear()
        with self.lock:
            self.clock_s += seconds
        if self.time_scale > 0 and self.stopped.wait(seconds / self.time_scale):
            raise Stopped()

    def navigate(self, x, y, yaw):
        self._spend(math.hypot(x - self.pose[0], y - self.pose[1]) / self.speed)
        with self.lock:
            self.pose = [x, y, yaw]

    def rotate(self, angle):
        self._spend(abs(angle) / self.turn_speed)
        with self.lock:
            self.pose[2] = math.remainder(self.pose[2] + angle, 2 * math.pi)

    def drive(self, distance):
        self._spend(abs(distance) / self.speed)
        with self.lock:
            self.pose[0] += distance * math.cos(self.pose[2])
            self.pose[1] += distance * math.sin(self.pose[2])

    def approach(self, distance):
        self._spend(0.5)  # a real robot would close in on the surface its sensors see

    def obstructed(self, range_m):
        return False  # a real robot asks its laser scanner

    def place(self, x, y, yaw):
        with self.lock:
            self.pose = [x, y, yaw]

    def stop(self):
        self.stopped.set()

    def detect(self, targets, budget_s):
        self._spend(min(budget_s, 1.0))
        with self.lock:
            x, y = self.pose[0], self.pose[1]
        return [(name, xy) for name, xy in self.objects.items()
                if name in targets and math.hypot(xy[0] - x, xy[1] - y) <= self.see_m]


def optical_quaternion(yaw, pitch):
    """The optical frame (x right, y down, z forward) of a camera turned by yaw and pitched down
    by pitch, as a unit quaternion (qx, qy, qz, qw) in the map frame."""
    cp, sp, cy, sy = math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
    right = (sy, -cy, 0.0)
    down = (-sp * cy, -sp * sy, -cp)
    forward = (cp * cy, cp * sy, -sp)
    m = [[right[i], down[i], forward[i]] for i in range(3)]  # the axes as columns
    w = math.sqrt(max(0.0, 1 + m[0][0] + m[1][1] + m[2][2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + m[0][0] - m[1][1] - m[2][2])) / 2, m[2][1] - m[1][2])
    y = math.copysign(math.sqrt(max(0.0, 1 - m[0][0] + m[1][1] - m[2][2])) / 2, m[0][2] - m[2][0])
    z = math.copysign(math.sqrt(max(0.0, 1 - m[0][0] - m[1][1] + m[2][2])) / 2, m[1][0] - m[0][1])
    return x, y, z, w


def ray(yaw, pitch, a, b):
    """The map direction of the ray through a pixel at (a, b) = ((u - cx) / fx, (v - cy) / fy)."""
    cp, sp, cy, sy = math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
    return (sy * a - sp * cy * b + cp * cy, -cy * a - sp * sy * b + cp * sy, -cp * b - sp)


def aim(camera, target, a, b):
    """The yaw and pitch that put the pixel (a, b) on `target` (both x, y, z)."""
    dx, dy, dz = (target[i] - camera[i] for i in range(3))
    want_az, want_el = math.atan2(dy, dx), math.atan2(-dz, math.hypot(dx, dy))
    yaw, pitch = want_az, want_el
    for _ in range(50):
        r = ray(yaw, pitch, a, b)
        az, el = math.atan2(r[1], r[0]), math.atan2(-r[2], math.hypot(r[0], r[1]))
        yaw += math.remainder(want_az - az, 2 * math.pi)
        pitch += want_el - el
    return yaw, pitch


class Camera:
    """Real photographs in place of a camera (see the module's docstring)."""

    def __init__(self, scene_path, see_m):
        with open(scene_path) as f:
            scene = json.load(f)
        base = os.path.dirname(os.path.abspath(scene_path))

        def photo(entry):
            with open(os.path.join(base, entry["photo"]), "rb") as f:
                data = f.read()
            return dict(entry, data=data, media_type="image/jpeg" if data[:3] == b"\xff\xd8\xff"
                        else "image/png")

        self.height_m = scene.get("height_m", 1.0)
        self.hfov = math.radians(scene.get("hfov_deg", 60))
        self.nothing = photo(scene["nothing"])
        self.views = [photo(v) for v in scene.get("views", [])]
        self.see_m = see_m

    def frame(self, pose, now):
        x, y, yaw = pose
        view = next((v for v in self.views if self._sees(pose, v["at"])), None)
        shown = view or self.nothing
        width, height = shown["size"]
        f = width / 2 / math.tan(self.hfov / 2)
        position = (x, y, self.height_m)
        if view:
            u, v = view["foot_px"]
            yaw, pitch = aim(position, view["at"], (u - width / 2) / f, (v - height / 2) / f)
        else:
            pitch = 0.35
        qx, qy, qz, qw = optical_quaternion(yaw, pitch)
        return pb.Frame(data=shown["data"], media_type=shown["media_type"], width=width,
                        height=height, intrinsics=pb.Intrinsics(fx=f, fy=f, cx=width / 2,
                                                                cy=height / 2),
                        camera_pose=pb.Pose3D(x=x, y=y, z=self.height_m, qx=qx, qy=qy, qz=qz,
                                              qw=qw),
                        robot_time_s=now)

    def _sees(self, pose, at):
        x, y, yaw = pose
        bearing = math.remainder(math.atan2(at[1] - y, at[0] - x) - yaw, 2 * math.pi)
        return math.hypot(at[0] - x, at[1] - y) <= self.see_m and abs(bearing) <= self.hfov / 2


class Driver(rpc.RobotDriverServicer):
    """The protocol's rules around a Robot."""

    def __init__(self, robot, robot_id, camera=None):
        self.robot, self.robot_id, self.camera = robot, robot_id, camera
        self.lock = threading.Lock()
        self.session, self.lease_s, self.last_beat = "", 0.0, 0.0
        threading.Thread(target=self._watch, daemon=True).start()

    def _watch(self):
        """Stops the robot when the session's heartbeats stop (seekd gone, network cut)."""
        while True:
            time.sleep(0.05)
            with self.lock:
                if self.session and time.monotonic() - self.last_beat > self.lease_s:
                    print(f"session {self.session} lapsed; stopping the robot", flush=True)
                    self.session = ""
                    self.robot.stop()

    def _check(self, session, context):
        with self.lock:
            live = self.session
        if not live or session != live:
            context.abort(grpc.StatusCode.UNAVAILABLE, "no live session: start one")

    def _motion(self, request, context, act):
        self._check(request.session, context)
        finished = threading.Event()
        # seekd cancelled the call (or its deadline passed): stop the robot.
        context.add_callback(lambda: None if finished.is_set() else self.robot.stop())
        try:
            act()
        except Stopped:
            context.abort(grpc.StatusCode.CANCELLED, "stopped")
        finally:
            finished.set()
        x, y, yaw = self.robot.pose
        return pb.MotionReply(pose=pb.Pose2D(x=x, y=y, yaw=yaw), robot_time_s=self.robot.now())

    def Describe(self, request, context):
        capabilities = [pb.PLACE_AT, pb.DETECT] + ([pb.CAPTURE] if self.camera else [])
        return pb.DriverInfo(robot_id=self.robot_id, driver="example_driver.py 0.1",
                             capabilities=capabilities, footprint_radius_m=0.25,
                             time_scale=self.robot.time_scale, robot_time_s=self.robot.now())

    def StartSession(self, request, context):
        if request.lease_ms < 50:
            context.abort(grpc.StatusCode.INVALID_ARGUMENT, "lease_ms must be at least 50")
        with self.lock:
            if self.session and request.resume != self.session:
                context.abort(grpc.StatusCode.FAILED_PRECONDITION,
                              "the robot is driven by another session")
            if not self.session:
                self.session = secrets.token_hex(12)
                self.lease_s = min(request.lease_ms / 1000, MAX_LEASE_S)
            self.last_beat = time.monotonic()
            return pb.SessionReply(session=self.session, lease_ms=int(self.lease_s * 1000),
                                   robot_time_s=self.robot.now())

    def Heartbeat(self, request, context):
        self._check(request.session, context)
        with self.lock:
            self.last_beat = time.monotonic()
        return pb.HeartbeatReply(robot_time_s=self.robot.now())

    def GetPose(self, request, context):
        x, y, yaw = self.robot.pose
        return pb.PoseReply(pose=pb.Pose2D(x=x, y=y, yaw=yaw), robot_time_s=self.robot.now())

    def NavigateTo(self, request, context):
        g = request.goal
        return self._motion(request, context, lambda: self.robot.navigate(g.x, g.y, g.yaw))

    def Rotate(self, request, context):
        return self._motion(request, context, lambda: self.robot.rotate(request.angle_rad))

    def DriveStraight(self, request, context):
        return self._motion(request, context, lambda: self.robot.drive(request.distance_m))

    def ApproachSurface(self, request, context):
        return self._motion(request, context, lambda: self.robot.approach(request.distance_m))

    def PlaceAt(self, request, context):
        p = request.pose
        return self._motion(request, context, lambda: self.robot.place(p.x, p.y, p.yaw))

    def ObstructionAhead(self, request, context):
        return pb.ObstructionReply(obstructed=self.robot.obstructed(request.range_m),
                                   robot_time_s=self.robot.now())

    def Stop(self, request, context):
        self.robot.stop()
        return pb.MotionReply(robot_time_s=self.robot.now())

    def Detect(self, request, context):
        self._check(request.session, context)
        seen = self.robot.detect(set(request.targets), request.budget_s)
        return pb.DetectReply(
            detections=[pb.Detection(object=name, confidence=0.9, x=xy[0], y=xy[1])
                        for name, xy in seen],
            robot_time_s=self.robot.now())

    def Capture(self, request, context):
        if not self.camera:
            context.abort(grpc.StatusCode.UNIMPLEMENTED, "this robot has no camera (--camera)")
        return self.camera.frame(tuple(self.robot.pose), self.robot.now())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--listen", default="127.0.0.1:50071", help="host:port (port 0: any)")
    parser.add_argument("--robot-id", default="py-1")
    parser.add_argument("--start", default="0,0,0", help="x,y,yaw")
    parser.add_argument("--speed", type=float, default=0.3, help="m/s")
    parser.add_argument("--turn-speed", type=float, default=0.8, help="rad/s")
    parser.add_argument("--time-scale", type=float, default=0,
                        help="robot seconds per wall second; 0: virtual time, no waiting")
    parser.add_argument("--object", action="append", default=[], help="name=x,y (repeatable)")
    parser.add_argument("--see-m", type=float, default=2.0, help="how far it sees objects, m")
    parser.add_argument("--camera", help="a scene of real photographs to serve as its camera")
    args = parser.parse_args()
    objects = {}
    for spec in args.object:
        name, xy = spec.split("=")
        objects[name] = tuple(float(v) for v in xy.split(","))
    robot = Robot([float(v) for v in args.start.split(",")], args.speed, args.turn_speed,
                  args.time_scale, objects, args.see_m)
    server = grpc.server(futures.ThreadPoolExecutor(max_workers=8))
    camera = Camera(args.camera, args.see_m) if args.camera else None
    rpc.add_RobotDriverServicer_to_server(Driver(robot, args.robot_id, camera), server)
    port = server.add_insecure_port(args.listen)
    if port == 0:
        sys.exit(f"cannot listen on {args.listen}")
    server.start()
    print(f"example driver for {args.robot_id} listening on {args.listen} (port {port})",
          flush=True)
    server.wait_for_termination()


if __name__ == "__main__":
    main()
