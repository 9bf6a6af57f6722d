#!/usr/bin/env python3
"""Plans the three arena configurations of data/arena-scenarios.json with each cost
function, through seekctl against a running seekd that holds the map 'arena' (scripts/run.sh).
Each configuration starts from the annotation file's priors and applies its overrides.

usage: scripts/plan-arena-configurations.py [--server ADDR] [--distance euclidean|path]
"""
import argparse
import json
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", default="localhost:50051")
    parser.add_argument("--distance", default="euclidean", choices=["euclidean", "path"])
    parser.add_argument("--scenarios", default=os.path.join(ROOT, "data", "arena-scenarios.json"))
    args = parser.parse_args()
    seekctl = [os.path.join(ROOT, "build", "client", "seekctl"), "--server", args.server]

    def run(*argv):
        return subprocess.run(seekctl + list(argv), check=True, capture_output=True,
                              text=True).stdout

    with open(args.scenarios) as f:
        scenarios = json.load(f)
    start = scenarios["start_pose"]
    for config in scenarios["configurations"]:
        run("location", "import", "arena", os.path.join(ROOT, "data", "arena.geojson"), "--replace")
        ids = {}
        for line in run("location", "list", "arena").splitlines()[1:]:
            cells = [c for c in line.split("  ") if c.strip()]
            ids[cells[1].strip()] = cells[0].strip()
        for location, priors in config["priors_override"].items():
            for obj, category in priors.items():
                run("prior", "set", ids[location], obj, category)
        for cost in scenarios["cost_functions"]:
            out = run("plan", "--map", "arena", "--objects", ",".join(config["targets"]),
                      "--start", f"{start['x']},{start['y']},{start['yaw']}", "--cost", cost,
                      "--distance", args.distance, "--speed", str(scenarios["speed_mps"]))
            order = [line[6:25].strip() for line in out.splitlines()[2:] if line[:1].isdigit()]
            print(f"{config['name']:9} {cost:9} {', '.join(order)}")
    run("location", "import", "arena", os.path.join(ROOT, "data", "arena.geojson"), "--replace")


if __name__ == "__main__":
    main()
