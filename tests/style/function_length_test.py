#!/usr/bin/env python3
"""No function over 60 lines in the libraries that hold seekd's logic, the experiments and the
benchmarks.

Functions are found as clang-format lays them out: a definition starts at column 0 and its body
ends with a "}" alone at column 0 (namespaces are not indented). A `main` is wiring and is left
out. Prints each function over the limit with its file, line and length; exits 1 if any.
"""
import argparse
import pathlib
import re
import sys

LIMIT = 60
DIRS = ["server", "search", "planner", "hw_adapters", "storage", "maps", "vision", "core", "client",
        "drivers", "experiments", "bench", "exporter"]
NOT_A_FUNCTION = re.compile(r"^(namespace|class|struct|enum|union|using|template|typedef|extern|"
                            r"static_assert|#|//)")
SIGNATURE_LINES = 8


def long_functions(path):
    lines = path.read_text(encoding="utf-8").split("\n")
    i = 0
    while i < len(lines):
        line = lines[i]
        if not re.match(r"[A-Za-z~]", line) or NOT_A_FUNCTION.match(line) or "(" not in line:
            i += 1
            continue
        body = None
        for j in range(i, min(i + SIGNATURE_LINES, len(lines))):
            text = lines[j].rstrip()
            if not text or text.endswith(";") or text.endswith("}"):
                break
            if text.endswith("{"):
                body = j
                break
        if body is None:
            i += 1
            continue
        end = next((k for k in range(body + 1, len(lines)) if lines[k] == "}"), None)
        if end is None:
            break
        name = re.search(r"([A-Za-z_~][\w:~]*)\s*\(", line)
        if (end - i + 1) > LIMIT and not (name and name.group(1) == "main"):
            yield i + 1, end - i + 1, line.strip()
        i = end + 1


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--source", required=True)
    args = parser.parse_args()
    root = pathlib.Path(args.source)
    found = []
    for d in DIRS:
        for path in sorted((root / d).rglob("*")):
            if path.suffix in (".cpp", ".hpp"):
                for line, length, head in long_functions(path):
                    found.append(f"{path.relative_to(root)}:{line}: {length} lines: {head}")
    for f in found:
        print(f)
    if found:
        print(f"FAIL: {len(found)} function(s) over {LIMIT} lines in {', '.join(DIRS)}")
        return 1
    print(f"ok: no function over {LIMIT} lines in {', '.join(DIRS)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
