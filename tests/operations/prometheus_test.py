#!/usr/bin/env python3
"""Debian's Prometheus scraping a real seekd with a viewer token, then asked through its own
HTTP API (PromQL) what happened: the scrape is up, a scrape with a wrong token is refused (401),
the watchers while a search is watched, and the searches started and succeeded. seekd logs
with --log-format json meanwhile: every line is one JSON object, and the lines of the search
name it, with the RPC for those written while answering one.

usage: prometheus_test.py --seekd BIN --data DIR --proto DIR
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import urllib.parse
import urllib.request

import grpc

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from processes import (Seekd, check, free_port, import_arena, load_messages, skip,  # noqa: E402
                       stop, wait_for)

CONFIG = """robots:
  - id: sim-1
    adapter: sim
    start: [8.5, 6.5, 3.14159]
    time_scale: 20
    noise: false
    objects:
      - {object: glasses, xy: [0.55, 3.65]}
"""
SCRAPE = """global: {{scrape_interval: 1s, evaluation_interval: 1s}}
scrape_configs:
  - job_name: seekd
    authorization: {{credentials_file: {token_file}}}
    static_configs: [{{targets: ["127.0.0.1:{http_port}"]}}]
  - job_name: seekd-wrong-token
    authorization: {{credentials: not-a-token}}
    static_configs: [{{targets: ["127.0.0.1:{http_port}"]}}]
"""


class Prometheus:
    def __init__(self, binary, work, config):
        path = os.path.join(work, "prometheus.yml")
        with open(path, "w") as f:
            f.write(config)
        self.port = free_port()
        self.log = open(os.path.join(work, "prometheus.log"), "w")
        self.process = subprocess.Popen(
            [binary, f"--config.file={path}", f"--storage.tsdb.path={work}/tsdb",
             f"--web.listen-address=127.0.0.1:{self.port}"],
            stdout=self.log, stderr=subprocess.STDOUT)
        wait_for(self.ready, "Prometheus ready", timeout=60, every=0.2)

    def get(self, path):
        with urllib.request.urlopen(f"http://127.0.0.1:{self.port}{path}", timeout=5) as r:
            return r.read()

    def ready(self):
        try:
            return self.get("/-/ready")
        except OSError:
            return None

    def query(self, promql):
        """An instant vector as {frozenset of labels: value}."""
        body = json.loads(self.get("/api/v1/query?" + urllib.parse.urlencode({"query": promql})))
        check(body["status"] == "success", f"PromQL {promql}: {body}")
        return {frozenset(r["metric"].items()): float(r["value"][1])
                for r in body["data"]["result"]}

    def value(self, promql):
        """The single value of a query, or None while it has none."""
        result = self.query(promql)
        return next(iter(result.values())) if len(result) == 1 else None

    def targets(self):
        body = json.loads(self.get("/api/v1/targets"))
        return {t["labels"]["job"]: t for t in body["data"]["activeTargets"]}


def main():
    parser = argparse.ArgumentParser()
    for flag in ("--seekd", "--data", "--proto"):
        parser.add_argument(flag, required=True)
    args = parser.parse_args()
    binary = shutil.which("prometheus")
    if not binary:
        skip("prometheus is not installed (apt install prometheus)")
    with tempfile.TemporaryDirectory(prefix="seekd-prometheus-test-") as work:
        run(args, binary, work)
    print("prometheus: ok")


def token(args, db, name, role):
    made = subprocess.run([args.seekd, "token", "create", "--db", db, "--name", name, "--role",
                           role], capture_output=True, text=True, timeout=30)
    check(made.returncode == 0, f"seekd token create: {made.stderr}")
    return made.stdout.strip()


def run(args, binary, work):
    m = load_messages(args.proto, work)
    db = os.path.join(work, "seekd.db")
    admin = [("authorization", "Bearer " + token(args, db, "test", "admin"))]
    token_file = os.path.join(work, "prometheus.token")
    with open(token_file, "w") as f:
        f.write(token(args, db, "prometheus", "viewer"))
    seekd = Seekd(args.seekd, work, CONFIG, ["--log-format", "json"])
    prometheus = None
    try:
        prometheus = Prometheus(binary, work, SCRAPE.format(token_file=token_file,
                                                            http_port=seekd.http_port))
        check_scrapes(prometheus)
        import_arena(seekd, m, args.data, metadata=admin)
        search_id = check_search(seekd, m, prometheus, admin)
    finally:
        if prometheus:
            stop(prometheus.process, "prometheus")
        seekd.stop()
    check_json_log(seekd.log_path, search_id)


def check_scrapes(prometheus):
    targets = wait_for(lambda: (lambda t: t if len(t) == 2 and all(
        x["health"] != "unknown" for x in t.values()) else None)(prometheus.targets()),
        "both targets scraped", timeout=30, every=0.2)
    check(targets["seekd"]["health"] == "up", f"seekd's scrape: {targets['seekd']}")
    wrong = targets["seekd-wrong-token"]
    check(wrong["health"] == "down" and "401" in wrong["lastError"],
          f"the scrape with a wrong token: {wrong}")
    wait_for(lambda: prometheus.value('up{job="seekd"}') == 1, "up == 1 through PromQL")
    check(prometheus.value('seekd_build_info{job="seekd"}') == 1, "seekd_build_info")


def check_search(seekd, m, prometheus, admin):
    search = seekd.call("SearchService", "StartSearch",
                        m["search"].StartSearchRequest(map="arena", targets=["glasses"],
                                                       robot="sim-1"),
                        m["search"].Search, metadata=admin)
    events = []
    watcher = threading.Thread(target=lambda: events.extend(seekd.events(m, search.id, admin)))
    watcher.start()
    watching = wait_for(lambda: prometheus.value('seekd_watchers{job="seekd"}') or None,
                        "the watcher in seekd_watchers", timeout=20, every=0.2)
    check(not events, "the search ended before Prometheus saw its watcher; slow it down")
    check(watching == 1, f"seekd_watchers during one watch: {watching}")
    watcher.join(timeout=120)
    check(events and m["search"].SearchEvent.Kind.Name(events[-1].kind) == "FINISHED",
          "the watch did not end with FINISHED")
    ended = 'sum(seekd_searches_ended_total{job="seekd",state="SUCCEEDED"})'
    wait_for(lambda: prometheus.value(ended) == 1, "one SUCCEEDED search through PromQL",
             timeout=20, every=0.2)
    wait_for(lambda: prometheus.value('seekd_watchers{job="seekd"}') == 0, "no watcher after it")
    started = prometheus.value('sum(seekd_searches_started_total{job="seekd"})')
    check(started == 1, f"searches started: {started}")
    stored = prometheus.value('seekd_events_stored_total{job="seekd"}')
    check(stored == events[-1].sequence, f"events stored {stored}, the search has "
          f"{events[-1].sequence}")
    took = prometheus.value('sum(seekd_search_duration_seconds_count{job="seekd"})')
    check(took == 1, f"search durations observed: {took}")
    print(f"search {search.id}: {int(stored)} events; Prometheus saw 1 watcher, 1 SUCCEEDED")
    return search.id


def check_json_log(path, search_id):
    lines = []
    with open(path) as f:
        for n, text in enumerate(f, 1):
            try:
                lines.append(json.loads(text))
            except ValueError:
                check(False, f"{path}:{n} is not one JSON object: {text!r}")
    for line in lines:
        check({"time", "level", "message"} <= line.keys(), f"a log line without its fields: {line}")
    started = [x for x in lines if "started on robot sim-1" in x["message"]]
    check(len(started) == 1, f"{len(started)} 'started' lines in {path}")
    want = {"search": search_id, "method": "/seekd.v1.SearchService/StartSearch"}
    check(started[0].items() >= want.items() and
          started[0].get("caller", "").startswith("server/src/executor.cpp:"),
          f"the start's log line: {started[0]}, expected {want} and its caller")
    own = [x for x in lines if x.get("caller", "").startswith("search/src/")]
    check(own and all(x.get("search") == search_id and "method" not in x for x in own),
          f"the search thread's lines name the search and no RPC: {own[:3]}")
    print(f"json log: {len(lines)} lines, {len(own)} from the search's own thread")


if __name__ == "__main__":
    main()
