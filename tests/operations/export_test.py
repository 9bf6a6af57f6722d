#!/usr/bin/env python3
"""seekd-export against a real seekd and a real PostgreSQL, each killed and restarted:

  config   what seekd-export says for an unreachable PostgreSQL, a wrong password, a database
           without the table and an unknown database; and that a running exporter waits for the
           table (logging why) and exports once it is made.
  crash    searches on two simulated robots while kill -9 hits seekd-export, seekd and
           PostgreSQL in turn (--rounds); then the rows equal the stored events, none twice, and
           the fleet's queries in docs/operations.md answer what the events say.

usage: export_test.py --seekd BIN --exporter BIN --data DIR --proto DIR --docs FILE
                      [--cases config,crash] [--rounds N] [--seed S]
"""
import argparse
import os
import random
import re
import statistics
import tempfile
import time

import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from processes import (FINAL_STATES, Exporter, Postgres, Seekd, check, free_port,  # noqa: E402
                       import_arena, load_messages, wait_for)

CONFIG = """robots:
  - id: sim-1
    adapter: sim
    start: [8.5, 6.5, 3.14159]
    time_scale: {time_scale}
    noise: false
    objects:
      - {{object: glasses, xy: [0.55, 3.65]}}
      - {{object: keys, xy: [7.2, 3.3]}}
  - id: sim-2
    adapter: sim
    start: [1.5, 1.5, 0]
    time_scale: {time_scale}
    noise: true
    seed: {seed}
    drift_per_m: 0.25
    correction_per_m: 0.05
    objects:
      - {{object: glasses, xy: [0.55, 3.65]}}
"""


def main():
    parser = argparse.ArgumentParser()
    for flag in ("--seekd", "--exporter", "--data", "--proto", "--docs"):
        parser.add_argument(flag, required=True)
    parser.add_argument("--cases", default="config,crash")
    parser.add_argument("--rounds", type=int, default=6)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="seekd-export-test-") as work:
        m = load_messages(args.proto, work)
        for case in args.cases.split(","):
            case_work = os.path.join(work, case)
            os.makedirs(case_work)
            {"config": case_config, "crash": case_crash}[case](args, m, case_work)
            print(f"{case}: ok")


def export_check(args, conninfo, server):
    out = subprocess.run([args.exporter, "--check", "--server", server, "--postgres", conninfo,
                          "--home", "home-1"],
                         capture_output=True, text=True, timeout=30)
    return out.returncode, out.stdout + out.stderr


def case_config(args, m, work):
    pg = Postgres(work)
    seekd = Seekd(args.seekd, work, CONFIG.format(time_scale=0, seed=1), ["--anonymous", "admin"])
    try:
        rc, out = export_check(args, pg.conninfo(port=free_port()), seekd.address)
        check(rc == 1 and "cannot reach PostgreSQL" in out, f"unreachable: rc {rc}: {out}")
        rc, out = export_check(args, pg.conninfo(password=False) + " password=wrong",
                               seekd.address)
        check(rc == 1 and "refused the login" in out and "password" in out,
              f"wrong password: rc {rc}: {out}")
        rc, out = export_check(args, pg.conninfo(database="nowhere"), seekd.address)
        check(rc == 1 and "nowhere" in out, f"unknown database: rc {rc}: {out}")
        rc, out = export_check(args, pg.conninfo(), seekd.address)
        check(rc == 1 and "no table seekd_events" in out and "--create-schema" in out,
              f"no table: rc {rc}: {out}")
        rc, out = export_check(args, pg.conninfo(), "127.0.0.1:1")
        check(rc == 3 and "does not answer" in out, f"seekd unreachable: rc {rc}: {out}")
        # A running exporter says what is wrong and tries again; once the table is there it
        # exports.
        exporter = Exporter(args.exporter, work, seekd.address, pg.conninfo())
        wait_for(lambda: "no table seekd_events" in exporter.log(), "the missing table logged")
        check(exporter.process.poll() is None, "the exporter gave up instead of retrying")
        made = subprocess.run([args.exporter, "--print-schema"], capture_output=True, text=True)
        pg.sql(made.stdout)
        import_arena(seekd, m, args.data)
        search = seekd.call("SearchService", "StartSearch",
                            m["search"].StartSearchRequest(map="arena", targets=["glasses"],
                                                           robot="sim-1"), m["search"].Search)
        last = wait_for(lambda: finished_last_sequence(seekd, m, search.id), "the search's end")
        wait_for(lambda: pg.sql("SELECT count(*) FROM seekd_events")[0][0] == str(last),
                 f"{last} rows in PostgreSQL")
        rc, out = export_check(args, pg.conninfo(), seekd.address)
        check(rc == 0 and "holds 1 searches of home 'home-1'" in out, f"check: rc {rc}: {out}")
        exporter.stop()
    finally:
        seekd.stop()
        pg.stop()


def finished_last_sequence(seekd, m, search_id):
    s = seekd.call("SearchService", "GetSearch", m["search"].GetSearchRequest(id=search_id),
                   m["search"].Search)
    return s.last_sequence if m["search"].SearchState.Name(s.state) in FINAL_STATES else None


def start_searches(seekd, m, robots):
    ids = []
    for robot, targets, recovery in robots:
        request = m["search"].StartSearchRequest(map="arena", targets=targets, robot=robot,
                                                 recovery=recovery)
        ids.append(seekd.call("SearchService", "StartSearch", request, m["search"].Search).id)
    return ids


def case_crash(args, m, work):
    rng = random.Random(args.seed)
    pg = Postgres(work)
    seekd = Seekd(args.seekd, work, CONFIG.format(time_scale=60, seed=args.seed),
                  ["--anonymous", "admin"])
    made = subprocess.run([args.exporter, "--print-schema"], capture_output=True, text=True)
    pg.sql(made.stdout)
    exporter = Exporter(args.exporter, work, seekd.address, pg.conninfo())
    victims = {"seekd-export": exporter, "seekd": seekd, "PostgreSQL": pg}
    try:
        import_arena(seekd, m, args.data)
        searches = []
        for round_ in range(args.rounds):
            # The noisy robot's navigations fail often: with recoveries (RECOVERY events), or in
            # odd rounds, for an object it cannot find, stuck at the first failure (INCOMPLETE).
            hard = m["search"].Recovery(disable_recoveries=round_ % 2 == 1,
                                        location_attempts=1 if round_ % 2 else 0,
                                        stuck_after=1 if round_ % 2 else 0)
            ids = start_searches(seekd, m, [("sim-1", ["glasses", "keys"], None),
                                            ("sim-2", ["phone"] if round_ % 2 else ["glasses"],
                                             hard)])
            searches += ids
            name = list(victims)[round_ % len(victims)]
            time.sleep(rng.uniform(0.2, 1.5))
            victims[name].kill9()
            time.sleep(rng.uniform(0.0, 0.5))
            victims[name].start()
            for search_id in ids:
                wait_for(lambda: finished_last_sequence(seekd, m, search_id) is not None,
                         f"round {round_} ({name} killed): {search_id} ending", timeout=120)
            print(f"round {round_}: {name} killed and restarted")
        check_rows(seekd, m, pg, searches)
        check_fleet_queries(args, seekd, m, pg, searches)
        exporter.stop()
    finally:
        for process in (exporter, seekd, pg):
            if process.process.poll() is None:
                process.kill9()


def check_rows(seekd, m, pg, searches):
    """PostgreSQL's rows are seekd's stored events: every one of them, once, field for field."""
    expected = {}
    for search_id in searches:
        for e in seekd.events(m, search_id):
            expected[(search_id, e.sequence)] = m["search"].SearchEvent.Kind.Name(e.kind)
    wait_for(lambda: int(pg.sql("SELECT count(*) FROM seekd_events")[0][0]) >= len(expected),
             f"{len(expected)} rows in PostgreSQL", timeout=60)
    time.sleep(0.5)  # anything written twice would now be there too
    rows = pg.sql("SELECT search_id, sequence, kind, event->>'sequence' FROM seekd_events "
                  "WHERE home = 'home-1'")
    got = {(r[0], int(r[1])): r[2] for r in rows}
    check(len(rows) == len(got), "a row is there twice")
    check(all(int(r[3]) == int(r[1]) for r in rows), "a row's event is not its sequence's")
    missing = sorted(set(expected) - set(got))[:5]
    extra = sorted(set(got) - set(expected))[:5]
    check(not missing and not extra, f"rows differ from the stored events: missing {missing}, "
          f"extra {extra}")
    check(got == expected, "a row's kind differs from its stored event's")
    print(f"rows: {len(got)} rows for {len(searches)} searches, equal to the stored events")


def fleet_queries(docs):
    """The SQL blocks of docs/operations.md, by their first line's comment."""
    with open(docs) as f:
        text = f.read()
    blocks = re.findall(r"```sql\n-- (.+?)\n(.*?)```", text, re.S)
    check(len(blocks) >= 3, f"{docs}: {len(blocks)} SQL blocks, expected the fleet's three")
    return {title: sql for title, sql in blocks}


def query(queries, starts):
    matches = [sql for title, sql in queries.items() if title.startswith(starts)]
    check(len(matches) == 1, f"docs: no query titled '{starts}...'")
    return matches[0]


def check_fleet_queries(args, seekd, m, pg, searches):
    queries = fleet_queries(args.docs)
    name = m["search"].SearchEvent.Kind.Name
    first_found = {}            # object -> time to find in each search that found it
    incomplete = {}             # search -> the locations left, as GetSearch says
    recoveries = {}             # (robot, UTC day) -> count
    for search_id in searches:
        search = seekd.call("SearchService", "GetSearch",
                            m["search"].GetSearchRequest(id=search_id), m["search"].Search)
        found = {}
        for e in seekd.events(m, search_id):
            for d in e.detections:
                if d.accepted and d.object not in found:
                    found[d.object] = e.elapsed_s
            if name(e.kind) == "RECOVERY":
                day = time.strftime("%Y-%m-%d", time.gmtime(e.time.seconds))
                recoveries[(search.robot_id, day)] = recoveries.get((search.robot_id, day), 0) + 1
        for obj, t in found.items():
            first_found.setdefault(obj, []).append(t)
        if m["search"].SearchState.Name(search.state) == "INCOMPLETE":
            incomplete[search_id] = {u.location_name for u in search.unsearched}

    rows = pg.sql(query(queries, "Median time to find"))
    got = {(r[0], r[1]): (float(r[2]), int(r[3])) for r in rows}
    want = {("home-1", obj): (statistics.median(ts), len(ts)) for obj, ts in first_found.items()}
    check(got.keys() == want.keys() and all(
        abs(got[k][0] - want[k][0]) < 1e-6 and got[k][1] == want[k][1] for k in want),
        f"median time to find: {got}, the events say {want}")

    rows = pg.sql(query(queries, "Searches that ended INCOMPLETE"))
    got = {r[1]: r[5] for r in rows}
    check(got.keys() == incomplete.keys(), f"INCOMPLETE: {sorted(got)}, seekd says "
          f"{sorted(incomplete)}")
    for search_id, left in incomplete.items():
        check(all(location in got[search_id] for location in left),
              f"INCOMPLETE {search_id}: '{got[search_id]}' does not name {sorted(left)}")

    sql = query(queries, "Robots that needed more than")
    threshold = int(re.search(r"HAVING count\(\*\) > (\d+)", sql).group(1))
    for n in (threshold, 0):
        rows = pg.sql(sql.replace(f"> {threshold}", f"> {n}"))  # days in UTC
        got = {(r[1], r[2][:10]): int(r[3]) for r in rows}
        want = {k: c for k, c in recoveries.items() if c > n}
        check(got == want, f"recoveries over {n} a day: {got}, the events say {want}")
    check(sum(recoveries.values()) > 0, "no recovery in any search: the noisy robot never "
          "needed one, so the recoveries query was not put to the test")
    check(incomplete, "no search ended INCOMPLETE: the noisy robot never got stuck, so the "
          "INCOMPLETE query was not put to the test")
    print(f"fleet queries: {len(first_found)} objects found, {len(incomplete)} INCOMPLETE, "
          f"{sum(recoveries.values())} recoveries")


if __name__ == "__main__":
    main()
