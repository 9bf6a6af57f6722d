#!/usr/bin/env python3
"""Robots behind driver processes, end to end with the real binaries.

Starts seekd-sim-driver (twice: once over TLS) and the Python example driver
(drivers/python/example_driver.py) on free loopback ports, and seekd configured with
`adapter: remote` robots for them (and one impostor whose driver serves another robot). Then, with seekctl: searches through both drivers; the
impostor refused with the reason; the sim driver killed (-9) mid-search and restarted on the
same port, the search ending with an explained outcome and the robot used again; and seekd
killed (-9) mid-search, after which the driver's session lapses and it stops the robot.
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from processes import check, fail  # noqa: E402


class Process:
    """A child whose combined output is collected, started once it prints `pattern`; `port` is
    the pattern's group (what it reported listening on), or 0 for a pattern without one."""

    def __init__(self, argv, env=None, pattern=r"\(port (\d+)\)"):
        self.proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True, env=env)
        self.lines, self.port = [], None
        for line in self.proc.stdout:
            self.lines.append(line)
            m = re.search(pattern, line)
            if m:
                self.port = int(m.group(1)) if m.groups() else 0
                break
        check(self.port is not None, f"{argv[0]} did not say it is ready: {''.join(self.lines)}")
        threading.Thread(target=self._drain, daemon=True).start()

    def _drain(self):
        for line in self.proc.stdout:
            self.lines.append(line)

    def output(self):
        return "".join(self.lines)

    def kill(self, sig=signal.SIGKILL):
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        self.proc.wait(timeout=10)


def wait_for(condition, what, timeout=15):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if condition():
            return
        time.sleep(0.1)
    fail(f"timed out waiting for {what}")


def main():
    parser = argparse.ArgumentParser()
    for flag in ["--seekd", "--seekctl", "--sim-driver", "--data", "--proto", "--example",
                 "--cert-script", "--models"]:
        parser.add_argument(flag, required=True)
    args = parser.parse_args()
    work = tempfile.mkdtemp(prefix="seekd-drivers-")
    children = []
    try:
        run(args, work, children)
    finally:
        for c in children:
            c.kill()
        shutil.rmtree(work, ignore_errors=True)
    print("1 passed, 0 failed")


def start_sim_driver(args, work, port=0, tls=None, robot_id=None, pictures=False):
    with open(os.path.join(work, "robot.yaml"), "w") as f:
        f.write("id: sim-remote\nstart: [8.5, 6.5, 3.14159]\ntime_scale: 100\n"
                "objects:\n  - {object: glasses, xy: [0.55, 3.65]}\n"
                "  - {object: keys, xy: [7.2, 3.3]}\n")
    argv = [args.sim_driver, "--listen", f"127.0.0.1:{port}",
            "--map", os.path.join(args.data, "arena.yaml"),
            "--furniture", os.path.join(args.data, "arena.geojson"),
            "--robot", os.path.join(work, "robot.yaml")]
    if tls:
        argv += ["--tls-cert", os.path.join(tls, "server.pem"),
                 "--tls-key", os.path.join(tls, "server.key")]
    if robot_id:
        argv += ["--id", robot_id]
    if pictures:
        argv += ["--pictures", os.path.join(args.data, "images", "objects")]
    return Process(argv)


def start_example_driver(args, work, robot_id="py-1", extra=()):
    stubs = os.path.join(work, "stubs")
    if not os.path.isdir(stubs):
        os.makedirs(stubs)
        subprocess.run(["protoc", f"-I{args.proto}", f"--python_out={stubs}",
                        f"--grpc_python_out={stubs}",
                        "--plugin=protoc-gen-grpc_python=/usr/bin/grpc_python_plugin",
                        os.path.join(args.proto, "seekd/driver/v1/driver.proto")], check=True)
    env = dict(os.environ, PYTHONPATH=stubs)
    return Process([sys.executable, args.example, "--listen", "127.0.0.1:0", "--robot-id",
                    robot_id, "--start", "8.5,6.5,3.14", "--object", "glasses=0.55,3.65",
                    *extra], env=env)


def start_camera_driver(args, work):
    """The example driver with real photographs for a camera: darknet's dog.jpg when it faces
    the bed, where the dog lies (its feet at pixel 220, 540, found by looking); a brick wall
    otherwise."""
    images = os.path.join(args.data, "images")
    scene = {"hfov_deg": 60, "height_m": 1.0,
             "nothing": {"photo": os.path.join(images, "study", "negatives", "skimage-brick.jpg"),
                         "size": [480, 480]},
             "views": [{"photo": os.path.join(images, "categories", "dog.jpg"), "size": [768, 576],
                        "at": [1.2, 6.9, 0.55], "foot_px": [220, 540]}]}
    path = os.path.join(work, "scene.json")
    with open(path, "w") as f:
        json.dump(scene, f)
    return start_example_driver(args, work, "py-cam", ["--camera", path, "--see-m", "3"])


def start_seekd(args, work, sim_port, py_port, tls_port, tls, cam_port):
    config = os.path.join(work, "seekd.yaml")
    with open(config, "w") as f:
        f.write("anonymous: admin\nrobots:\n"
                f"  - {{id: sim-remote, adapter: remote, address: '127.0.0.1:{sim_port}'}}\n"
                f"  - {{id: py-1, adapter: remote, address: '127.0.0.1:{py_port}'}}\n"
                f"  - {{id: impostor, adapter: remote, address: '127.0.0.1:{py_port}'}}\n"
                f"  - {{id: sim-tls, adapter: remote, address: '127.0.0.1:{tls_port}',"
                f" tls_ca: '{os.path.join(tls, 'ca.pem')}', detector: opencv}}\n"
                f"  - {{id: py-cam, adapter: remote, address: '127.0.0.1:{cam_port}',"
                f" detector: category}}\n"
                "  - {id: sim-local, adapter: sim, start: [2.5, 4.5, 0], noise: false,\n"
                "     objects: [{object: glasses, xy: [0.55, 3.65]}, {object: keys, xy: [7.2, 3.3]}]}\n")
    return Process([args.seekd, "--config", config, "--listen", "127.0.0.1:0",
                    "--http-listen", "127.0.0.1:0", "--models-dir", args.models,
                    "--db", os.path.join(work, "seekd.db")])


def search_together(seekctl):
    # One search on two robots behind drivers, then on a simulated robot and one behind a driver:
    # the locations are split between them, and each robot's events name it.
    for team in ("py-1,sim-remote", "sim-local,sim-remote"):
        r = seekctl("search", "start", "--objects", "glasses,keys", "--robot", team,
                    "--cost", "expected_time", "--watch", "-v", timeout=120)
        check(r.returncode == 0 and "SUCCEEDED" in r.stdout,
              f"the search on {team}: rc={r.returncode} {r.stdout[-800:]} {r.stderr}")
        for robot in team.split(","):
            check(re.search(rf"s {robot} arrived ", r.stdout) is not None,
                  f"{robot} searched a share of the search on {team}: {r.stdout[-1500:]}")


def check_photo(seekctl, search_id, work):
    # The keys were recognised in the driver's frames: the detection kept a photo.
    shown = seekctl("search", "show", search_id).stdout
    m = re.search(r"#(\d+) [0-9.]+ s detection \S.*\[keys", shown)
    check(m, f"no detection of the keys in {search_id}: {shown[-1500:]}")
    out = os.path.join(work, "keys.jpg")
    r = seekctl("search", "photo", search_id, "--event", m.group(1), "-o", out)
    check(r.returncode == 0, f"search photo: {r.stdout} {r.stderr}")
    with open(out, "rb") as f:
        check(f.read(3) == b"\xff\xd8\xff", "the photo is not a JPEG")


def find_by_category(args, seekctl, work):
    """The robot whose camera is real photographs finds the dog by its category, on the bed."""
    if not os.path.exists(os.path.join(args.models, "ssd_mobilenetv2_oidv4_fp16.tflite")):
        print(f"SKIP find_by_category: no model in {args.models} (scripts/install-models.sh)")
        return
    check(seekctl("object", "create", "rex").returncode == 0, "object create rex")
    for location, category in [("loc-5", "likely"), ("loc-3", "likely"), ("loc-1", "unlikely")]:
        r = seekctl("prior", "set", location, "rex", category)
        check(r.returncode == 0, f"prior set: {r.stdout} {r.stderr}")
    r = seekctl("search", "start", "--objects", "rex", "--robot", "py-cam", "--start", "8.5",
                "6.5")
    check(r.returncode == 1 and "FAILED_PRECONDITION" in r.stderr and "no category" in r.stderr,
          f"a search for an object without a category: {r.stdout} {r.stderr}")
    r = seekctl("object", "categories", "rex", "dog")
    check(r.returncode == 0, f"object categories: {r.stdout} {r.stderr}")
    r = seekctl("search", "start", "--objects", "rex", "--robot", "py-cam", "--start", "8.5",
                "6.5", "--watch")
    check(r.returncode == 0 and "SUCCEEDED" in r.stdout,
          f"search by category: rc={r.returncode} {r.stdout[-800:]} {r.stderr}")
    search_id = re.search(r"started (\S+)", r.stdout).group(1)
    shown = seekctl("search", "show", search_id).stdout
    m = re.search(r"#(\d+) [0-9.]+ s detection bed.*\[rex \(dog\)", shown)
    check(m, f"rex not found on the bed: {shown[-1500:]}")
    print("found by its category:", shown[m.start():shown.find("\n", m.start())])
    out = os.path.join(work, "rex.jpg")
    r = seekctl("search", "photo", search_id, "--event", m.group(1), "-o", out)
    check(r.returncode == 0, f"search photo: {r.stdout} {r.stderr}")
    with open(out, "rb") as f:
        check(f.read(3) == b"\xff\xd8\xff", "the photo is not a JPEG")


def run(args, work, children):
    sim = start_sim_driver(args, work)
    children.append(sim)
    py = start_example_driver(args, work)
    children.append(py)
    tls = os.path.join(work, "tls")
    subprocess.run(["bash", args.cert_script, tls], check=True, capture_output=True)
    # Behind TLS, and with a camera: seekd recognises the keys in the frames it sends.
    sim_tls = start_sim_driver(args, work, tls=tls, robot_id="sim-tls", pictures=True)
    children.append(sim_tls)
    cam = start_camera_driver(args, work)
    children.append(cam)
    seekd = start_seekd(args, work, sim.port, py.port, sim_tls.port, tls, cam.port)
    children.append(seekd)

    def seekctl(*argv, timeout=60):
        return subprocess.run([args.seekctl, "--server", f"127.0.0.1:{seekd.port}", *argv],
                              capture_output=True, text=True, timeout=timeout)

    def robots():
        return seekctl("robot", "list").stdout

    check(seekctl("map", "import", "arena", os.path.join(args.data, "arena.yaml")).returncode == 0,
          "map import")
    check(seekctl("location", "import", "arena",
                  os.path.join(args.data, "arena.geojson")).returncode == 0, "location import")
    wait_for(lambda: all(re.search(rf"{r}\s+remote\s+IDLE", robots())
                         for r in ["sim-remote", "py-1", "sim-tls", "py-cam"]),
             "the drivers to connect")
    listed = robots()
    check(re.search(r"impostor\s+remote\s+UNAVAILABLE", listed) and
          "serves robot 'py-1', not 'impostor'" in listed, f"impostor not refused: {listed}")

    r = seekctl("object", "image", "add", "keys",
                os.path.join(args.data, "images", "objects", "keys.jpg"))
    check(r.returncode == 0, f"image add: {r.stdout} {r.stderr}")

    # A search through each driver.
    for robot, objects in [("py-1", "glasses"), ("sim-remote", "glasses,keys"),
                           ("sim-tls", "keys")]:
        r = seekctl("search", "start", "--objects", objects, "--robot", robot, "--start", "8.5",
                    "6.5", "--watch")
        check(r.returncode == 0 and "SUCCEEDED" in r.stdout,
              f"search on {robot}: rc={r.returncode} {r.stdout[-600:]} {r.stderr}")
    check_photo(seekctl, re.search(r"started (\S+)", r.stdout).group(1), work)
    find_by_category(args, seekctl, work)
    search_together(seekctl)

    # The sim driver dies mid-search and is restarted on its port.
    r = seekctl("search", "start", "--objects", "glasses,keys", "--robot", "sim-remote")
    check(r.returncode == 0, f"start: {r.stderr}")
    search_id = re.search(r"started (\S+)", r.stdout).group(1)
    time.sleep(1.0)
    sim.kill()
    time.sleep(0.5)
    sim = start_sim_driver(args, work, sim.port)
    children.append(sim)
    r = seekctl("search", "watch", search_id, timeout=120)
    check("finished" in r.stdout, f"the search did not end: {r.stdout[-800:]} {r.stderr}")
    shown = seekctl("search", "show", search_id).stdout
    check("not reachable" in shown or "driver at" in shown,
          f"no event names the lost driver: {shown[-1500:]}")
    print("after the driver's restart:", shown)
    wait_for(lambda: re.search(r"sim-remote\s+remote\s+IDLE", robots()), "the driver to be back")
    r = seekctl("search", "start", "--objects", "keys", "--robot", "sim-remote", "--start", "8.5",
                "6.5", "--watch")
    check(r.returncode == 0 and "SUCCEEDED" in r.stdout, f"after the restart: {r.stdout[-600:]}")

    # seekd dies mid-search: the driver's session lapses and it stops the robot on its own.
    r = seekctl("search", "start", "--objects", "glasses,keys", "--robot", "sim-remote")
    check(r.returncode == 0, f"start: {r.stderr}")
    time.sleep(1.0)
    seekd.kill()
    wait_for(lambda: "ended (no heartbeat" in sim.output() and "stopping the robot" in
             sim.output(), "the driver to stop the robot after seekd died", timeout=5)


if __name__ == "__main__":
    main()
