#!/usr/bin/env python3
"""Measures how fast seekd stops a robot (docs/reliability.md): a real-time simulated search
(time_scale 1) is cancelled mid-search, another is interrupted by SIGTERM, and an idle seekd is
stopped by SIGTERM. Prints, for each run, the wall time from the request to seekd's 'telling
robot ... to stop' log line, to the search's end, and to the process's exit.

usage: scripts/measure-stop.py [--runs N] [--build build]
"""
import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from datetime import datetime

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = """robots:
  - id: sim-1
    adapter: sim
    start: [8.5, 6.5, 3.14159]
    time_scale: 1
    noise: false
    objects:
      - {object: glasses, xy: [0.55, 3.65]}
"""


def log_time(line):
    return datetime.strptime(line[:23], "%Y-%m-%dT%H:%M:%S.%f").timestamp()


class Seekd:
    def __init__(self, build, work):
        self.log_path = os.path.join(work, "seekd.log")
        config = os.path.join(work, "seekd.yaml")
        with open(config, "w") as f:
            f.write(CONFIG)
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen(
            [os.path.join(build, "server", "seekd"), "--config", config, "--listen",
             "127.0.0.1:0", "--http-listen", "127.0.0.1:0", "--db", os.path.join(work, "seekd.db")],
            stdout=self.log, stderr=subprocess.STDOUT)
        self.address = None
        for _ in range(100):
            m = re.search(r"\(port (\d+)\)", self.text())
            if m:
                self.address = f"127.0.0.1:{m.group(1)}"
                break
            time.sleep(0.05)
        self.ctl = [os.path.join(build, "client", "seekctl"), "--server", self.address]

    def text(self):
        with open(self.log_path) as f:
            return f.read()

    def run(self, *argv):
        return subprocess.run(self.ctl + list(argv), capture_output=True, text=True, check=True)

    def wait_for(self, pattern, timeout=20):
        end = time.time() + timeout
        while time.time() < end:
            for line in self.text().splitlines():
                if re.search(pattern, line):
                    return log_time(line)
            time.sleep(0.01)
        return None


def search(seekd):
    out = seekd.run("search", "start", "--map", "arena", "--objects", "glasses",
                    "--robot", "sim-1").stdout
    search_id = re.search(r"search-\d+", out).group(0)
    seekd.wait_for(rf"search {search_id}: started", 10)
    time.sleep(2.5)  # well into a paced motion
    return search_id


def one_run(build, work):
    seekd = Seekd(build, work)
    seekd.run("map", "import", "arena", os.path.join(ROOT, "data", "arena.yaml"))
    seekd.run("location", "import", "arena", os.path.join(ROOT, "data", "arena.geojson"))
    rows = []
    sid = search(seekd)
    t0 = time.time()
    seekd.run("search", "cancel", sid)
    stop = seekd.wait_for(rf"search {sid}: stop requested")
    end = seekd.wait_for(rf"search {sid}: CANCELLED")
    rows.append(("cancel", stop - t0, end - t0, None))
    sid = search(seekd)
    t0 = time.time()
    seekd.proc.send_signal(signal.SIGTERM)
    seekd.proc.wait(timeout=30)
    t_exit = time.time()
    stop = seekd.wait_for(rf"search {sid}: stop requested")
    end = seekd.wait_for(rf"search {sid}: INTERRUPTED")
    rows.append(("SIGTERM mid-search", stop - t0, end - t0, t_exit - t0))
    seekd = Seekd(build, work)  # the same database, idle now
    t0 = time.time()
    seekd.proc.send_signal(signal.SIGTERM)
    seekd.proc.wait(timeout=30)
    rows.append(("SIGTERM idle", None, None, time.time() - t0))
    return rows


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    args = parser.parse_args()
    fmt = lambda v: "-" if v is None else f"{v * 1000:.0f} ms"
    print(f"{'case':20} {'to stop()':>10} {'to end':>10} {'to exit':>10}")
    for _ in range(args.runs):
        with tempfile.TemporaryDirectory() as work:
            for name, stop, end, exit_ in one_run(args.build, work):
                print(f"{name:20} {fmt(stop):>10} {fmt(end):>10} {fmt(exit_):>10}")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
