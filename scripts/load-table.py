#!/usr/bin/env python3
"""Writes the load study's results (seekd-loadgen's JSON lines) as a table into
docs/performance.md, between the load-study markers, with the machine and the date.

    load-table.py RESULTS.jsonl WAL_PEAK_MB docs/performance.md
"""
import datetime
import json
import os
import platform
import statistics
import sys

BEGIN = "<!-- load-study:begin -->"
END = "<!-- load-study:end -->"


def machine():
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{os.cpu_count()} cores ({model}), {platform.system()} {platform.release()}"


def row(r):
    lat = r["latency_ms"]
    extra = []
    for key in ("server_threads_during", "server_rss_mb_during", "server_cpu_s",
                "events_per_s", "streams_ended_early"):
        if key in r:
            value = r[key]
            extra.append(f"{key} {value:.1f}" if isinstance(value, float) else f"{key} {value}")
    return (f"| {r['label']} | {r['concurrency']} | {r['rate_per_s']:.0f} | {lat['p50']:.2f} | "
            f"{lat['p90']:.2f} | {lat['p99']:.2f} | {lat['max']:.2f} | {r['errors']} | "
            f"{', '.join(extra)} |")


def shares(results, method):
    """seekd's rate over the baseline's, round by round (labels "... METHOD, round K")."""
    out = []
    for r in results:
        if not r["label"].startswith(f"seekd {method}, round "):
            continue
        round_ = r["label"].rsplit(" ", 1)[1]
        base = next((b for b in results
                     if b["label"] == f"baseline {method}, round {round_}"), None)
        if base and base["rate_per_s"] > 0:
            out.append(r["rate_per_s"] / base["rate_per_s"])
    return out


def watchers_line(results):
    """seekd's watchers beside the baseline's (gRPC alone fanning out an event, nothing stored)."""
    watchers = [r for r in results
                if r["method"] == "WatchSearch" and r["label"].endswith(" watchers")]
    ours = next((r for r in watchers if not r["label"].startswith("baseline ")), None)
    base = next((r for r in watchers if r["label"].startswith("baseline ")), None)
    if not ours or not base:
        return []
    o, b = ours["latency_ms"], base["latency_ms"]
    seconds = lambda r: r.get("duration_s") or 1
    rate = lambda r: r["events_per_watcher"] / seconds(r)
    return [f"- {ours['label']}: delivery p99 {o['p99']:.1f} ms, max {o['max']:.1f} ms, "
            f"{rate(ours):.2f} events/s to each, each event stored first; the baseline's "
            f"(gRPC alone, nothing stored) at {rate(base):.2f} events/s to each: p99 "
            f"{b['p99']:.1f} ms, max {b['max']:.1f} ms; both with ListMaps beside them."]


def table(results, wal_peak):
    lines = [BEGIN,
             f"Measured {datetime.date.today().isoformat()} on {machine()} by "
             "`bash scripts/load-study.sh` (client and server on the same cores).", "",
             "| run | concurrency / streams | calls or deliveries /s | p50 ms | p90 ms | p99 ms | "
             "max ms | errors | server |",
             "|---|---|---|---|---|---|---|---|---|"]
    lines += [row(r) for r in results]
    lines.append("")
    for method in ("ListMaps", "GetMap"):
        each = shares(results, method)
        if each:
            median = statistics.median(each)
            rounds = ", ".join(f"{s:.0%}" for s in each)
            lines.append(f"- {method}: seekd serves {median:.0%} of the baseline's rate (median "
                         f"of {len(each)} interleaved rounds: {rounds}).")
    lines += watchers_line(results)
    lines.append(f"- WAL peak while the searches ran: {wal_peak} MB.")
    lines.append(END)
    return "\n".join(lines)


def main():
    results_path, wal_peak, doc = sys.argv[1:4]
    with open(results_path) as f:
        results = [json.loads(line) for line in f if line.strip().startswith("{")]
    with open(doc) as f:
        text = f.read()
    new = table(results, wal_peak)
    if BEGIN in text and END in text:
        text = text[:text.index(BEGIN)] + new + text[text.index(END) + len(END):]
    else:
        text = text.rstrip("\n") + "\n\n## Load\n\n" + new + "\n"
    with open(doc, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
