#!/usr/bin/env python3
"""Alternating before/after timing of whole commands on a shared machine.

    python3 bench/ab_time.py --reps 30 -- "OLD_BIN model data/paper_pair.toml --quiet -o /tmp/a" \
                                         "NEW_BIN model data/paper_pair.toml --quiet -o /tmp/b"

Runs the commands in turn (A B A B ...) so that both see the same load, and prints per command
the median and range of the wall time and of the CPU time (user + system of the process and
all its threads, from getrusage of the children), with the load average before and after.
A command may start with VAR=value words (environment).
"""
import argparse, os, resource, shlex, statistics, subprocess, time


def run(cmd):
    env = dict(os.environ)
    words = shlex.split(cmd)
    while words and "=" in words[0] and not words[0].startswith("/"):
        k, v = words.pop(0).split("=", 1)
        env[k] = v
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(words, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t1 = time.perf_counter()
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return t1 - t0, cpu


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=30)
    ap.add_argument("--warmup", type=int, default=2)
    ap.add_argument("cmds", nargs="+")
    a = ap.parse_args()
    print("load average before: %.2f %.2f %.2f" % os.getloadavg())
    for _ in range(a.warmup):
        for c in a.cmds:
            run(c)
    res = {c: ([], []) for c in a.cmds}
    for _ in range(a.reps):
        for c in a.cmds:
            w, u = run(c)
            res[c][0].append(w)
            res[c][1].append(u)
    print("load average after: %.2f %.2f %.2f" % os.getloadavg())
    for i, c in enumerate(a.cmds):
        w, u = res[c]
        print("[%d] %s\n    wall median %.1f ms (%.1f-%.1f), CPU median %.1f ms (%.1f-%.1f), %d runs" %
              (i, c, 1e3 * statistics.median(w), 1e3 * min(w), 1e3 * max(w),
               1e3 * statistics.median(u), 1e3 * min(u), 1e3 * max(u), len(w)))


if __name__ == "__main__":
    main()
