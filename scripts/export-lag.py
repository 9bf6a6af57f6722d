#!/usr/bin/env python3
"""The export lag: how long from an event stored by seekd to its row committed in PostgreSQL,
while simulated robots search back to back, each starting a new search as its last one ends.

Starts on loopback a temporary PostgreSQL 15 cluster (with track_commit_timestamp, so that
PostgreSQL itself says when each row's transaction committed), seekd with --robots simulated
robots on the arena, and seekd-export; runs for --seconds; then reads the lag of every row,
pg_xact_commit_timestamp(xmin) - stored_at, and prints its percentiles.

  python3 scripts/export-lag.py                         # 20 robots, 60 s, time_scale 20
  python3 scripts/export-lag.py --time-scale 0          # robots as fast as the CPU allows
  python3 scripts/export-lag.py --smoke                 # 4 robots for 5 s (a test)
"""
import argparse
import os
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tests", "support"))

from processes import (FINAL_STATES, Exporter, Postgres, Seekd, check,  # noqa: E402
                       import_arena, load_messages, wait_for)

ROBOT = """  - id: sim-{i}
    adapter: sim
    start: [{x}, 6.5, 3.14159]
    time_scale: {time_scale}
    noise: false
    objects:
      - {{object: glasses, xy: [0.55, 3.65]}}
      - {{object: keys, xy: [7.2, 3.3]}}
"""


def robot_loop(seekd, m, robot, until, searches):
    """Searches on one robot, one after another, until `until`."""
    while time.time() < until:
        request = m["search"].StartSearchRequest(map="arena", targets=["glasses", "keys"],
                                                 robot=robot)
        search = seekd.call("SearchService", "StartSearch", request, m["search"].Search)
        searches.append(search.id)
        get = m["search"].GetSearchRequest(id=search.id)
        while m["search"].SearchState.Name(
                seekd.call("SearchService", "GetSearch", get, m["search"].Search).state) not in FINAL_STATES:
            time.sleep(0.05)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--robots", type=int, default=20)
    parser.add_argument("--seconds", type=float, default=60)
    parser.add_argument("--time-scale", type=float, default=20)
    parser.add_argument("--smoke", action="store_true")
    args = parser.parse_args()
    if args.smoke:
        args.robots, args.seconds = 4, 5
    with tempfile.TemporaryDirectory(prefix="seekd-export-lag-") as work:
        run(args, work)


def run(args, work):
    m = load_messages(os.path.join(ROOT, "proto"), work)
    pg = Postgres(work, settings=["track_commit_timestamp=on"])
    config = "robots:\n" + "".join(
        ROBOT.format(i=i + 1, x=8.5 - 0.05 * i, time_scale=args.time_scale)
        for i in range(args.robots))
    seekd = Seekd(os.path.join(args.build, "server", "seekd"), work, config,
                  ["--anonymous", "admin", "--log-level", "warn"])
    exporter = None
    try:
        import_arena(seekd, m, os.path.join(ROOT, "data"))
        exporter = Exporter(os.path.join(args.build, "exporter", "seekd-export"), work,
                            seekd.address, pg.conninfo(), extra=["--create-schema"])
        wait_for(lambda: "searches of this home" in exporter.log(), "seekd-export ready")
        searches = []
        until = time.time() + args.seconds
        threads = [threading.Thread(target=robot_loop, args=(seekd, m, f"sim-{i + 1}", until,
                                                              searches))
                   for i in range(args.robots)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        stored = sum(seekd.call("SearchService", "GetSearch", m["search"].GetSearchRequest(id=s),
                                m["search"].Search).last_sequence for s in searches)
        wait_for(lambda: int(pg.sql("SELECT count(*) FROM seekd_events")[0][0]) >= stored,
                 f"{stored} rows", timeout=60)
        report(args, pg, len(searches), stored)
    finally:
        for p in (exporter, seekd):
            if p:
                p.stop()
        pg.stop()


def report(args, pg, searches, stored):
    rows = pg.sql("""
        SELECT count(*),
               percentile_cont(ARRAY[0.5, 0.9, 0.99]) WITHIN GROUP (ORDER BY lag_ms),
               max(lag_ms),
               extract(epoch FROM max(stored_at) - min(stored_at))
        FROM (SELECT 1000 * extract(epoch FROM pg_xact_commit_timestamp(xmin) - stored_at)
                     AS lag_ms, stored_at
              FROM seekd_events) AS lags""")
    count, quantiles, worst, span = rows[0]
    p50, p90, p99 = (float(q) for q in quantiles.strip("{}").split(","))
    check(int(count) == stored, f"{count} rows for {stored} stored events")
    print(f"robots {args.robots}, time_scale {args.time_scale:g}, {args.seconds:g} s: "
          f"{searches} searches, {stored} events ({stored / max(float(span), 1e-9):.0f}/s)")
    print(f"export lag, event stored to row committed: p50 {p50:.1f} ms, p90 {p90:.1f} ms, "
          f"p99 {p99:.1f} ms, max {float(worst):.1f} ms")
    # A new search is found by the exporter's poll (--poll-s), so its first events wait for it;
    # the rest stream on the search's open watch.
    for name, where in (("a search's first 3 events", "sequence <= 3"),
                        ("its later events", "sequence > 3")):
        n, q = pg.sql(f"""
            SELECT count(*), percentile_cont(ARRAY[0.5, 0.99]) WITHIN GROUP (ORDER BY
                   1000 * extract(epoch FROM pg_xact_commit_timestamp(xmin) - stored_at))
            FROM seekd_events WHERE {where}""")[0]
        q50, q99 = (float(v) for v in q.strip("{}").split(","))
        print(f"  {name} ({n}): p50 {q50:.1f} ms, p99 {q99:.1f} ms")


if __name__ == "__main__":
    main()
