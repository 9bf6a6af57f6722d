#!/usr/bin/env python3
"""Faults injected into a real seekd, each checked the way an operator would:

  crash      kill -9 at random moments of running searches (--rounds, default 20), restart, and
             check that every event a watcher received is stored, sequences have no gap, the
             search is INTERRUPTED with its found list, PRAGMA integrity_check is ok and the
             robot takes a new search.
  two        a second seekd on the same database file is refused, naming the first's pid.
  shutdown   `seekctl search watch` while seekd shuts down (SIGTERM) prints the summary from
             the FINISHED event and exits 4 (INTERRUPTED), not a connection error.
  disk-full  the database on a small tmpfs that fills during a search: the watcher ends with
             UNAVAILABLE "disk full", the robot stops, and once space is freed the final state
             is stored without a restart. Skipped (with the reason) where tmpfs cannot be
             mounted.

usage: fault_test.py --seekd BIN --seekctl BIN --data DIR --proto DIR
                     [--cases crash,two,shutdown,disk-full]
                     [--rounds N] [--seed S]
"""
import argparse
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

import grpc

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from processes import SKIPPED, check, fail, load_messages  # noqa: E402

CONFIG = """robots:
  - id: sim-1
    adapter: sim
    start: [8.5, 6.5, 3.14159]
    time_scale: {time_scale}
    noise: false
    objects:
      - {{object: glasses, xy: [0.55, 3.65]}}
      - {{object: keys, xy: [7.2, 3.3]}}
"""


class Seekd:
    """One seekd process on loopback with its own log."""

    def __init__(self, binary, db, work, time_scale=20):
        self.log_path = os.path.join(work, "seekd.log")
        config = os.path.join(work, "seekd.yaml")
        with open(config, "w") as f:
            f.write(CONFIG.format(time_scale=time_scale))
        self.log = open(self.log_path, "a")
        self.start_offset = self.log.tell()
        self.process = subprocess.Popen(
            [binary, "--listen", "127.0.0.1:0",
             "--http-listen", "127.0.0.1:0", "--db", db, "--config", config,
             "--anonymous", "admin"],
            stdout=self.log, stderr=subprocess.STDOUT)
        self.port = self._wait_for_port()
        self.channel = grpc.insecure_channel(f"127.0.0.1:{self.port}")

    def _wait_for_port(self):
        deadline = time.time() + 20
        while time.time() < deadline:
            if self.process.poll() is not None:
                return None
            with open(self.log_path) as f:
                f.seek(self.start_offset)
                m = re.search(r"\(port (\d+)\)", f.read())
            if m:
                return int(m.group(1))
            time.sleep(0.02)
        fail("seekd did not report its port within 20 s")

    def call(self, service, method, request, response_type, timeout=10):
        rpc = self.channel.unary_unary(f"/seekd.v1.{service}/{method}",
                                       request_serializer=request.SerializeToString,
                                       response_deserializer=response_type.FromString)
        return rpc(request, timeout=timeout)

    def watch(self, m, search_id, received, timeout=60):
        """Streams a search's events into `received`; returns the final status code."""
        rpc = self.channel.unary_stream("/seekd.v1.SearchService/WatchSearch",
                                        request_serializer=m["search"].WatchSearchRequest.SerializeToString,
                                        response_deserializer=m["search"].SearchEvent.FromString)
        try:
            for event in rpc(m["search"].WatchSearchRequest(id=search_id), timeout=timeout):
                received.append(event)
            return grpc.StatusCode.OK, ""
        except grpc.RpcError as e:
            return e.code(), e.details()

    def kill9(self):
        self.process.send_signal(signal.SIGKILL)
        self.process.wait()
        self.channel.close()

    def stop(self):
        self.channel.close()
        self.process.send_signal(signal.SIGTERM)
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            fail("seekd did not stop within 10 s of SIGTERM")


def import_arena(seekd, m, data):
    with open(os.path.join(data, "arena.yaml")) as f:
        yaml = f.read()
    with open(os.path.join(data, "arena.pgm"), "rb") as f:
        image = f.read()
    seekd.call("MapService", "ImportMap",
               m["maps"].ImportMapRequest(name="arena", yaml=yaml, image_data=image), m["maps"].Map)
    with open(os.path.join(data, "arena.geojson")) as f:
        geojson = f.read()
    seekd.call("LocationService", "ImportLocations",
               m["locations"].ImportLocationsRequest(map="arena", geojson=geojson),
               m["locations"].ImportLocationsResponse)


def start_search(seekd, m):
    request = m["search"].StartSearchRequest(map="arena", targets=["glasses", "keys"],
                                             robot="sim-1")
    return seekd.call("SearchService", "StartSearch", request, m["search"].Search).id


def integrity(db):
    out = subprocess.run(["sqlite3", db, "PRAGMA integrity_check"], capture_output=True,
                         text=True)
    return out.stdout.strip()


def stored_events(seekd, m, search_id):
    events = []
    code, details = seekd.watch(m, search_id, events, timeout=60)
    check(code == grpc.StatusCode.OK, f"replaying {search_id}: {code} {details}")
    return events


def check_after_crash(seekd, m, search_id, received):
    stored = stored_events(seekd, m, search_id)
    sequences = [e.sequence for e in stored]
    check(sequences == list(range(1, len(stored) + 1)), f"{search_id}: gap in {sequences}")
    check(len(received) <= len(stored), f"{search_id}: watcher saw {len(received)} events, "
          f"{len(stored)} stored")
    for got, kept in zip(received, stored):
        check(got.sequence == kept.sequence and got.kind == kept.kind,
              f"{search_id}: event {got.sequence} differs after the restart")
    final = stored[-1]
    check(final.kind == m["search"].SearchEvent.FINISHED, f"{search_id}: no FINISHED event")
    search = seekd.call("SearchService", "GetSearch", m["search"].GetSearchRequest(id=search_id),
                        m["search"].Search)
    finished_normally = any(e.kind == m["search"].SearchEvent.FINISHED for e in received)
    if not finished_normally:
        check(search.state == m["search"].INTERRUPTED,
              f"{search_id}: state {m['search'].SearchState.Name(search.state)}, not INTERRUPTED")
    seen_found = set()
    for e in received:
        seen_found.update(e.found)
    check(seen_found <= set(final.found), f"{search_id}: found {sorted(seen_found)} before the "
          f"crash, final event says {sorted(final.found)}")
    check(set(search.found) == set(final.found), f"{search_id}: search and event disagree")
    return finished_normally


def case_crash(args, m, work):
    db = os.path.join(work, "crash.db")
    rng = random.Random(args.seed)
    seekd = Seekd(args.seekd, db, work)
    import_arena(seekd, m, args.data)
    interrupted = 0
    for round_ in range(args.rounds):
        search_id = start_search(seekd, m)  # also shows the robot takes a new search
        received = []
        watcher = threading.Thread(target=seekd.watch, args=(m, search_id, received))
        watcher.start()
        time.sleep(rng.uniform(0.05, 2.5))
        seekd.kill9()
        watcher.join()
        result = integrity(db)
        check(result == "ok", f"round {round_}: integrity_check says {result!r}")
        seekd = Seekd(args.seekd, db, work)
        if not check_after_crash(seekd, m, search_id, received):
            interrupted += 1
    start_search(seekd, m)
    seekd.stop()
    print(f"crash: {args.rounds} kill -9 rounds ({interrupted} mid-search), nothing lost, "
          f"integrity ok")


def case_two(args, m, work):
    db = os.path.join(work, "two.db")
    first = Seekd(args.seekd, db, work)
    second = subprocess.run([args.seekd, "--listen", "127.0.0.1:0",
                             "--http-listen", "127.0.0.1:0", "--db", db],
                            capture_output=True, text=True, timeout=20)
    check(second.returncode != 0, "a second seekd on the same database started")
    message = second.stdout + second.stderr
    check(str(first.process.pid) in message,
          f"the refusal does not name the first seekd (pid {first.process.pid}): {message!r}")
    first.call("MapService", "ListMaps", m["maps"].ListMapsRequest(), m["maps"].ListMapsResponse)
    first.stop()
    print("two: the second seekd was refused, naming the first")


def case_shutdown(args, m, work):
    seekd = Seekd(args.seekd, os.path.join(work, "shutdown.db"), work, time_scale=2)
    import_arena(seekd, m, args.data)
    search_id = start_search(seekd, m)
    watch = subprocess.Popen([args.seekctl, "--server", f"127.0.0.1:{seekd.port}", "search",
                              "watch", search_id], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)
    seekd.stop()
    out, err = watch.communicate(timeout=20)
    check(watch.returncode == 4 and f"search {search_id} INTERRUPTED: found" in out,
          f"seekctl watch across a shutdown: exit {watch.returncode}, {out!r} {err!r}")
    print("shutdown: seekctl printed the summary and exited 4")


def case_disk_full(args, m, work):
    mount = os.path.join(work, "small")
    os.makedirs(mount)
    result = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4m", "tmpfs", mount],
                            capture_output=True, text=True)
    if result.returncode != 0:
        reason = f"cannot mount a tmpfs here ({result.stderr.strip()})"
        # CI runs as root, where the mount works: there a failed mount is a failure, never a skip.
        check(not os.environ.get("CI"), f"disk-full: {reason}, and CI may not skip this case")
        print(f"disk-full: SKIPPED: {reason}")
        sys.exit(SKIPPED)
    try:
        disk_full(args, m, work, mount)
    finally:
        subprocess.run(["umount", "-l", mount])


def fill(path):
    # Unbuffered: a buffered file would raise ENOSPC once more when it is closed.
    with open(path, "wb", buffering=0) as f:
        try:
            while True:
                f.write(b"\0" * 65536)
        except OSError:
            pass


def disk_full(args, m, work, mount):
    db = os.path.join(mount, "seekd.db")
    seekd = Seekd(args.seekd, db, work)
    import_arena(seekd, m, args.data)
    search_id = start_search(seekd, m)
    filler = os.path.join(mount, "filler")
    fill(filler)
    received = []
    code, details = seekd.watch(m, search_id, received, timeout=60)
    check(code == grpc.StatusCode.UNAVAILABLE and "disk full" in details,
          f"the watcher ended with {code} {details!r}, not UNAVAILABLE 'disk full'")
    robot = seekd.call("RobotService", "GetRobot", m["robots"].GetRobotRequest(id="sim-1"),
                       m["robots"].Robot)
    time.sleep(0.5)
    later = seekd.call("RobotService", "GetRobot", m["robots"].GetRobotRequest(id="sim-1"),
                       m["robots"].Robot)
    check((robot.pose.x, robot.pose.y) == (later.pose.x, later.pose.y),
          "the robot moved after its events could no longer be stored")
    os.remove(filler)
    deadline = time.time() + 10
    while time.time() < deadline:
        search = seekd.call("SearchService", "GetSearch",
                            m["search"].GetSearchRequest(id=search_id), m["search"].Search)
        if search.state == m["search"].FAILED:
            break
        time.sleep(0.1)
    check(search.state == m["search"].FAILED and "disk full" in search.message,
          f"after space was freed the search is {m['search'].SearchState.Name(search.state)} "
          f"({search.message!r})")
    stored = stored_events(seekd, m, search_id)
    check([e.sequence for e in stored] == list(range(1, len(stored) + 1)), "gap in the events")
    check(len(stored) == len(received) + 1, "events other than the final one were stored late")
    next_id = start_search(seekd, m)
    check(stored_events(seekd, m, next_id)[-1].state == m["search"].SUCCEEDED,
          "the robot's next search did not succeed")
    seekd.stop()
    check(integrity(db) == "ok", "integrity_check failed after the full disk")
    print(f"disk-full: watcher ended after {len(received)} events with 'disk full'; robot "
          f"stopped; final state stored once space was freed")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seekd", required=True)
    parser.add_argument("--seekctl", required=True)
    parser.add_argument("--data", required=True)
    parser.add_argument("--proto", required=True)
    parser.add_argument("--cases", default="crash,two,shutdown,disk-full")
    parser.add_argument("--rounds", type=int, default=20)
    parser.add_argument("--seed", type=int, default=int(time.time()))
    args = parser.parse_args()
    print(f"seed {args.seed}")
    work = tempfile.mkdtemp(prefix="seekd-faults-")
    try:
        m = load_messages(args.proto, work)
        cases = {"crash": case_crash, "two": case_two, "shutdown": case_shutdown,
                 "disk-full": case_disk_full}
        for name in args.cases.split(","):
            cases[name](args, m, work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("passed")


if __name__ == "__main__":
    main()
