#!/usr/bin/env python3
"""Test suites are named after their files: in foo_bar_test.cpp every suite is FooBarTest or
FooBar<Aspect>Test, so that a failing test's name says which file to open.

Reads every tests/**/*_test.cpp; prints each suite that breaks the rule; exits 1 if any.
"""
import argparse
import pathlib
import re
import sys

SUITE = re.compile(r"^(?:TEST|TEST_F|TEST_P|TYPED_TEST)\((\w+),", re.M)


def stem_name(path):
    stem = path.name[: -len("_test.cpp")]
    return "".join(word.capitalize() for word in stem.split("_"))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--source", required=True, type=pathlib.Path)
    root = parser.parse_args().source
    problems = []
    files = sorted((root / "tests").rglob("*_test.cpp"))
    for path in files:
        want = stem_name(path)
        for suite in sorted(set(SUITE.findall(path.read_text(encoding="utf-8")))):
            if not (suite.lower().startswith(want.lower()) and suite.endswith("Test")):
                problems.append(f"{path.relative_to(root)}: suite {suite} is not {want}...Test")
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} suites are not named after their files", file=sys.stderr)
        return 1
    print(f"every suite of {len(files)} test files is named after its file")
    return 0


if __name__ == "__main__":
    sys.exit(main())
