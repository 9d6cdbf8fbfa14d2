#!/usr/bin/env python3
"""Checks that the README quotes RESULTS.md (scripts/report's document) faithfully. Exit 0 when
they agree, 1 with the differences listed, 2 bad usage.

  check_readme.py README.md RESULTS.md

- Every row of the document's seed-1 comparison table is in the README verbatim, and every
  "A vs B N" force comparison of the README's robustness bullets that names 100 seeds has both
  numbers in the document.
- The document's parts start with a line <!-- part: NAME -->. In the README a line
  <!-- results: NAME [NAME...] --> says that the block after it (a table: the lines that start
  with '|'; otherwise a paragraph: the lines up to a blank one) is quoted from those parts: every
  row of such a table must be a line of the part's section verbatim, and every number of such a
  paragraph (5,371, 1.17e-5, 83.5, ...) must be one of the numbers of those sections. A part
  of the document that the README never quotes is reported too (besides sim, seeds and urdf,
  which the first check covers).
"""
import re
import sys

PART = re.compile(r"^<!-- part: (\S+) -->$", re.M)
QUOTE = re.compile(r"^<!-- results: ([\w -]+?) -->$")
# A number as the README prints it: with thousands separators, a decimal point or an exponent.
# Not part of a word or of a longer number (M4F, Q9.22, x86-64's 86).
NUMBER = re.compile(r"(?<![\w.,])(?<!\w-)(?:\d{1,3}(?:,\d{3})+(?:\.\d+)?|\d+(?:\.\d+)?(?:e[-−+]?\d+)?)(?![\w,]\d)")
OWN_CHECK = {"sim", "seeds", "urdf"}


def numbers(text):
    return set(NUMBER.findall(text.replace("−", "-")))


def sections(results):
    """{part: its text} of the document, by its <!-- part: NAME --> lines."""
    marks = list(PART.finditer(results))
    return {m.group(1): results[m.end():marks[i + 1].start() if i + 1 < len(marks) else len(results)]
            for i, m in enumerate(marks)}


def quoted_blocks(readme):
    """[(line number, [parts], [lines of the block])] for every <!-- results: ... --> of the README."""
    lines = readme.splitlines()
    out = []
    for i, line in enumerate(lines):
        m = QUOTE.match(line.strip())
        if not m:
            continue
        j = i + 1
        while j < len(lines) and not lines[j].strip():
            j += 1
        block = []
        table = j < len(lines) and lines[j].startswith("|")
        while j < len(lines) and lines[j].strip() and (lines[j].startswith("|") or not table):
            block.append(lines[j])
            j += 1
        out.append((i + 1, m.group(1).split(), block))
    return out


def check_quotes(readme, results, results_name="RESULTS.md"):
    """The problems of the README's <!-- results: ... --> blocks against the document."""
    problems = []
    secs = sections(results)
    quoted = set()
    for lineno, parts, block in quoted_blocks(readme):
        missing = [p for p in parts if p not in secs]
        if missing:
            problems.append("README line %d quotes part %s, which %s does not have" % (lineno, ", ".join(missing), results_name))
            continue
        if not block:
            problems.append("README line %d: nothing follows the marker" % lineno)
            continue
        quoted.update(parts)
        text = "\n".join(secs[p] for p in parts)
        if block[0].startswith("|"):
            have = set(text.splitlines())
            for row in block:
                if row not in have:
                    problems.append("README line %d: this row is not in %s's part %s:\n  %s"
                                    % (lineno, results_name, "/".join(parts), row))
        else:
            have = numbers(text)
            for x in sorted(numbers("\n".join(block)) - have):
                problems.append("README line %d: %s is not a figure of %s's part %s" % (lineno, x, results_name, "/".join(parts)))
    for p in sorted(set(secs) - quoted - OWN_CHECK):
        problems.append("the README quotes nothing of %s's part %s (mark the copy with <!-- results: %s -->)"
                        % (results_name, p, p))
    return problems


def check_comparison(readme, results, results_name="RESULTS.md"):
    """The seed-1 comparison rows and the 100-seed force comparisons (sim and seeds parts)."""
    problems = []
    rows = [l for l in results.splitlines() if l.startswith("| **") and " (cond(H) " in l]
    if not rows:
        problems.append("%s has no seed-1 comparison rows" % results_name)
    for row in rows:
        if row not in readme:
            problems.append("the README does not have this row of %s:\n  %s" % (results_name, row))
    # The robustness bullets: "X vs Y N" pairs between "**Over 100 seeds**" and the next heading.
    m = re.search(r"\*\*Over 100 seeds\*\*(.*?)\n#", readme, re.S)
    if not m:
        problems.append("the README has no '**Over 100 seeds**' section")
    else:
        have = set(re.findall(r"\d+\.\d+", results))
        for a, b in re.findall(r"(\d+\.\d+) vs (\d+\.\d+)", m.group(1)):
            for x in (a, b):
                if x not in have:
                    problems.append("the README's %s (in '%s vs %s') is not in %s" % (x, a, b, results_name))
    return problems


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
    problems = check_comparison(readme, results, sys.argv[2]) + check_quotes(readme, results, sys.argv[2])
    for p in problems:
        print("check_readme: " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
