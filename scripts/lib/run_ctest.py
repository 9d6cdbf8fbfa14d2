#!/usr/bin/env python3
"""Runs named tests of a build the way its ctest does (the test's own command, in its working
directory, from `ctest --show-only=json-v1`) and keeps each one's output, for scripts/report:
OUT/NAME.txt (stdout and stderr) and OUT/NAME.cmd (the command, shell-quoted).

  run_ctest.py --build DIR --out OUT NAME...

Exit status: 0 every test ran and passed, 1 a test is not in the build (not configured: e.g. the
self-tests without WAM_GOLDEN_HEADER) or failed (its output is printed), 2 bad usage.
"""
import argparse
import json
import os
import shlex
import subprocess
import sys


def fail(msg):
    print("scripts/report: " + msg, file=sys.stderr)
    sys.exit(1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("names", nargs="+")
    a = ap.parse_args()
    try:
        listing = subprocess.run(["ctest", "--test-dir", a.build, "--show-only=json-v1"], capture_output=True,
                                 text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        fail("cannot list the tests of %s: %s" % (a.build, e))
    tests = {}
    for t in json.loads(listing).get("tests", []):
        wd = next((p["value"] for p in t.get("properties", []) if p.get("name") == "WORKING_DIRECTORY"), None)
        tests[t["name"]] = (t.get("command"), wd)
    missing = [n for n in a.names if n not in tests or not tests[n][0]]
    if missing:
        fail("%s has no test %s (not configured there: is it the right preset, with the golden vectors?)"
             % (a.build, ", ".join(missing)))
    os.makedirs(a.out, exist_ok=True)
    for n in a.names:
        cmd, wd = tests[n]
        line = " ".join(shlex.quote(c) for c in cmd)
        with open(os.path.join(a.out, n + ".cmd"), "w", encoding="utf-8") as f:
            f.write(line + "\n")
        r = subprocess.run(cmd, cwd=wd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        with open(os.path.join(a.out, n + ".txt"), "w", encoding="utf-8") as f:
            f.write(r.stdout)
        if r.returncode != 0:
            sys.stderr.write(r.stdout)
            fail("%s (%s) failed with status %d: %s" % (n, a.build, r.returncode, line))
    return 0


if __name__ == "__main__":
    sys.exit(main())
