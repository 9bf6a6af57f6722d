#!/usr/bin/env python3
"""The libraries keep to their layer: what each may include and link.

The planner is pure (no hardware, storage or server); the search engine speaks domain types
(no gRPC, no SQLite, no server; of storage only the records it plans on); maps, vision and core
know nothing of the service. Reads every source and header of each library and its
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
    "search": (SERVICE + ["seekd/storage/"], ["seekd/storage/records.hpp"]),
    "maps": (SERVICE + ["seekd/storage/", "seekd/hw/", "seekd/search/"], []),
    "vision": (SERVICE + ["seekd/storage/", "seekd/search/"], []),
    "core": (SERVICE + ["seekd/storage/", "seekd/hw/", "seekd/search/", "seekd/planner/"], []),
}
FORBIDDEN_LINKS = {
    "planner": ["seekd_hw", "seekd_storage", "seekd_server", "seekd_proto", "gRPC::", "SQLite::"],
    "search": ["seekd_storage", "seekd_server", "seekd_proto", "gRPC::", "SQLite::"],
}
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
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} break the layering", file=sys.stderr)
        return 1
    print("every library keeps to its layer")
    return 0


if __name__ == "__main__":
    sys.exit(main())
