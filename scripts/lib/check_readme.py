#!/usr/bin/env python3
"""Checks that the README quotes RESULTS.md (scripts/report's document) faithfully: every row of
the document's seed-1 comparison table is in the README verbatim, and every "A vs B N" force
comparison of the README's robustness bullets that names 100 seeds has both numbers in the
document. Exit 0 when they agree, 1 with the differences listed.

  check_readme.py README.md RESULTS.md
"""
import re
import sys


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        readme = open(sys.argv[1], encoding="utf-8").read()
        results = open(sys.argv[2], encoding="utf-8").read()
    except OSError as e:
        print("check_readme: %s" % e, file=sys.stderr)
        return 1
    problems = []
    rows = [l for l in results.splitlines() if l.startswith("| **")]
    if not rows:
        problems.append("%s has no seed-1 comparison rows" % sys.argv[2])
    for row in rows:
        if row not in readme:
            problems.append("the README does not have this row of %s:\n  %s" % (sys.argv[2], row))
    # The robustness bullets: "X vs Y N" pairs between "**Over 100 seeds**" and the next heading.
    m = re.search(r"\*\*Over 100 seeds\*\*(.*?)\n#", readme, re.S)
    if not m:
        problems.append("the README has no '**Over 100 seeds**' section")
    else:
        numbers = set(re.findall(r"\d+\.\d+", results))
        for a, b in re.findall(r"(\d+\.\d+) vs (\d+\.\d+)", m.group(1)):
            for x in (a, b):
                if x not in numbers:
                    problems.append("the README's %s (in '%s vs %s') is not in %s" % (x, a, b, sys.argv[2]))
    for p in problems:
        print("check_readme: " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
