#!/usr/bin/env python3
"""The libraries keep to their layer: what each may include and link.

The planner is pure (no hardware, storage or server); the search engine speaks domain types
(no gRPC, no SQLite, no server, no simulator; of storage only the records it plans on); the
hardware layer's interfaces know nothing of the simulator (hw_adapters/src/sim); maps, vision
and core know nothing of the service; seekd-export is a client of the API, with none of the
server's insides. Reads every source and header of each library and its
CMakeLists.txt; prints each include or link that breaks the rule; exits 1 if any.
"""
import argparse
import pathlib
import re
import sys

SERVICE = ["seekd/server/", "seekd/v1/", "grpc", "google/protobuf", "sqlite3"]
# folder -> include prefixes it may not use, and the ones allowed despite them
RULES = {
    "planner": (SERVICE + ["seekd/hw/", "seekd/storage/", "seekd/search/"], []),
    "search": (SERVICE + ["seekd/storage/", "seekd/hw/sim/"], ["seekd/storage/records.hpp"]),
    "maps": (SERVICE + ["seekd/storage/", "seekd/hw/", "seekd/search/"], []),
    "vision": (SERVICE + ["seekd/storage/", "seekd/search/"], []),
    "core": (SERVICE + ["seekd/storage/", "seekd/hw/", "seekd/search/", "seekd/planner/"], []),
    # A client of seekd's API, as seekctl is: none of the server's insides.
    "exporter": (["seekd/server/", "seekd/storage/", "seekd/search/", "seekd/hw/", "sqlite3"], []),
}
FORBIDDEN_LINKS = {
    "planner": ["seekd_hw", "seekd_storage", "seekd_server", "seekd_proto", "gRPC::", "SQLite::"],
    "search": ["seekd_storage", "seekd_server", "seekd_proto", "gRPC::", "SQLite::", "seekd_sim"],
}
# the hardware layer outside the simulator's folder: its interfaces, the guard, the adapters
HW_OUTSIDE_SIM = ["hw_adapters/include/seekd/hw", "hw_adapters/src"]
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)
LINK = re.compile(r"target_link_libraries\(([^)]*)\)", re.S)


def broken_includes(root, folder, forbidden, allowed):
    for path in sorted((root / folder).rglob("*")):
        if path.suffix not in (".cpp", ".hpp", ".h") or not path.is_file():
            continue
        for include in INCLUDE.findall(path.read_text(encoding="utf-8")):
            if include in allowed:
                continue
            if any(include.startswith(f) for f in forbidden):
                yield f"{path.relative_to(root)} includes {include}"


def includes_of_sim(root, folder):
    for path in sorted((root / folder).glob("*")):
        if path.suffix not in (".cpp", ".hpp") or not path.is_file():
            continue
        for include in INCLUDE.findall(path.read_text(encoding="utf-8")):
            if include.startswith("seekd/hw/sim/"):
                yield f"{path.relative_to(root)} includes {include}"


def broken_links(root, folder, forbidden):
    cmake = (root / folder / "CMakeLists.txt").read_text(encoding="utf-8")
    for libraries in LINK.findall(cmake):
        for word in libraries.split():
            if any(word.startswith(f) for f in forbidden):
                yield f"{folder}/CMakeLists.txt links {word}"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--source", required=True, type=pathlib.Path)
    root = parser.parse_args().source
    problems = []
    for folder, (forbidden, allowed) in RULES.items():
        problems += broken_includes(root, folder, forbidden, allowed)
    for folder, forbidden in FORBIDDEN_LINKS.items():
        problems += broken_links(root, folder, forbidden)
    for folder in HW_OUTSIDE_SIM:
        problems += includes_of_sim(root, folder)
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} break the layering", file=sys.stderr)
        return 1
    print("every library keeps to its layer")
    return 0


if __name__ == "__main__":
    sys.exit(main())
