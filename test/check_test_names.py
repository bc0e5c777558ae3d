#!/usr/bin/env python3
"""Checks that ctest runs every Catch2 test exactly once and that no ctest name runs nothing.

Usage: check_test_names.py CTEST BUILD_DIR TEST_BINARY...

For each test binary: the Catch2 test names (`--list-test-names-only`, with the spec the
discovery uses); for each ctest test whose command runs that binary: the Catch2 tests its
arguments select. Fails when a ctest test selects no Catch2 test or more than one, when a
Catch2 test is selected by no ctest test or by several, or when a ctest test lacks the
`--warn NoTests` guard and the skip return code. A test name with ';' used to be split by CMake
into two names that matched nothing and "passed" in 0.05 s.
"""
import json
import subprocess
import sys


def listed(binary, args):
    r = subprocess.run([binary] + args + ["--list-test-names-only"], capture_output=True, text=True, timeout=120)
    return [l for l in r.stdout.splitlines() if l.strip()]


def main():
    ctest, build_dir, binaries = sys.argv[1], sys.argv[2], sys.argv[3:]
    shown = subprocess.run([ctest, "--show-only=json-v1"], cwd=build_dir, capture_output=True, text=True, timeout=120)
    if shown.returncode != 0:
        print("ctest --show-only failed:\n" + shown.stderr)
        return 1
    tests = json.loads(shown.stdout)["tests"]
    problems = []
    checked = 0
    for binary in binaries:
        names = listed(binary, ["~[sweep]"])
        if not names:
            problems.append(f"{binary}: lists no tests")
        selected_by = {n: [] for n in names}
        for t in tests:
            cmd = t.get("command") or []
            if not cmd or cmd[0] != binary:
                continue
            checked += 1
            args = [a for a in cmd[1:] if a]
            props = {p["name"]: p["value"] for p in t.get("properties", [])}
            if "--warn" not in args or "NoTests" not in args:
                problems.append(f"ctest test '{t['name']}': runs without --warn NoTests (a spec matching nothing would pass)")
            if str(props.get("SKIP_RETURN_CODE", "")) != "77":
                problems.append(f"ctest test '{t['name']}': no SKIP_RETURN_CODE 77 (a test without ccx would pass, not skip)")
            spec = [a for a in args if a not in ("--warn", "NoTests")]
            hit = listed(binary, spec)
            if len(hit) != 1:
                problems.append(f"ctest test '{t['name']}': its arguments {spec} select {len(hit)} Catch2 tests {hit}, not one")
            if t["name"] not in selected_by:
                problems.append(f"ctest test '{t['name']}': no Catch2 test of {binary} has this name")
            for h in hit:
                if h in selected_by:
                    selected_by[h].append(t["name"])
        for n, by in selected_by.items():
            if len(by) != 1:
                problems.append(f"{binary}: Catch2 test '{n}' is run by {len(by)} ctest tests {by}, not one")
    for p in problems:
        print("FAILED: " + p)
    print(f"{checked} ctest tests of {len(binaries)} binaries checked, {len(problems)} problems")
    return 1 if problems or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
