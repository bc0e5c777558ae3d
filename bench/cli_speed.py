#!/usr/bin/env python3
"""Whole-process speed and memory of the gearquad command line, beside gmsh.

Runs each command several times with /usr/bin/time (wall time, peak resident memory) and prints
a Markdown table (also written to OUT/cli_speed.md):

  - gearquad mesh data/paper_pair.toml --nseg 32 / 100 --no-refine --no-smooth (about 10^5 and
    10^6 elements), default outputs (binary .vtu and .msh; the SVG is skipped above 50,000 elements)
  - gearquad mesh bench/refine_1e6.toml --no-smooth (the paper's section refined to about 10^6)
  - gearquad mesh / model data/paper_pair.toml (the paper's example)
  - gmsh on the same three-tooth section (our `gearquad geometry` boundary.csv as splines), full
    quads (RecombineAll, Frontal-Delaunay, simple full-quad recombination, subdivision),
    the element size chosen for about the same element count, writing a binary .msh.

Usage: bench/cli_speed.py [--gearquad build/gearquad] [--reps 3] [--gmsh-reps 1] [--no-gmsh]
                          [--out out/cli_speed] [--only NAME[,NAME...]] [--gmsh-size 5=S5,6=S6]
                          [--one-thread]
"""
import argparse
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def timed(cmd, cwd=None, env=None):
    """Runs cmd under /usr/bin/time; returns (wall s, peak RSS bytes, stdout)."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as tf:
        p = subprocess.run(["/usr/bin/time", "-f", "%e %M", "-o", tf.name] + cmd, cwd=cwd, env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if p.returncode != 0:
            sys.exit("failed: %s\n%s" % (" ".join(cmd), p.stderr[-2000:]))
        wall, kb = tf.read().split()[-2:]
    return float(wall), int(kb) * 1024, p.stdout


def boundary_loop(csv_path):
    """The section's outer boundary as a list of curves (lists of (x, y)), chained end to end.
    Curves present twice (the rim sides shared by neighbouring teeth) are interior: dropped."""
    curves = {}
    for line in open(csv_path).read().splitlines()[1:]:
        tooth, name, _t, x, y = line.split(",")
        curves.setdefault((int(tooth), name), []).append((float(x), float(y)))
    key = lambda p: (round(p[0], 6), round(p[1], 6))
    ends = {}
    for k, pts in curves.items():
        ends.setdefault(frozenset((key(pts[0]), key(pts[-1]))), []).append(k)
    live = [k for k in curves if len(ends[frozenset((key(curves[k][0]), key(curves[k][-1])))]) == 1]
    loop = [curves[live.pop(0)]]
    while live:
        end = key(loop[-1][-1])
        for i, k in enumerate(live):
            pts = curves[k]
            if key(pts[0]) == end:
                loop.append(pts)
                break
            if key(pts[-1]) == end:
                loop.append(pts[::-1])
                break
        else:
            sys.exit("boundary.csv: the curves do not form one loop")
        live.pop(i)
    if key(loop[-1][-1]) != key(loop[0][0]):
        sys.exit("boundary.csv: the loop does not close")
    return loop


def loop_geo(loop, size):
    """The .geo lines of the loop: one spline per curve, shared end points once, the closing
    point the first; then its curve loop and plane surface."""
    out = []
    pid = 0
    first = None
    spl = []
    prev_last = None
    for ci, pts in enumerate(loop):
        ids = []
        for j, (x, y) in enumerate(pts):
            if j == 0 and prev_last is not None:
                ids.append(prev_last)
                continue
            if ci == len(loop) - 1 and j == len(pts) - 1:
                ids.append(first)
                continue
            pid += 1
            out.append("Point(%d) = {%r, %r, 0, %r};" % (pid, x, y, size))
            ids.append(pid)
            if first is None:
                first = pid
        prev_last = ids[-1]
        spl.append(ids)
    for i, ids in enumerate(spl):
        out.append("Spline(%d) = {%s};" % (i + 1, ", ".join(map(str, ids))))
    out.append("Curve Loop(1) = {%s};" % ", ".join(str(i + 1) for i in range(len(spl))))
    out.append("Plane Surface(1) = {1};")
    return out


def write_geo(loop, size, path):
    """A .geo of the loop (one spline per curve) with gmsh's full-quad settings."""
    out = ["// the gearquad section, for gmsh's full-quad mesher", "SetFactory(\"Built-in\");"]
    out += loop_geo(loop, size)
    # Mesh.Algorithm = 8 (Frontal-Delaunay for quads) crashes (SIGSEGV) in Debian 12's gmsh 4.8.4
    # on this section with subdivision on; 6 (Frontal-Delaunay) then recombination and one
    # subdivision gives all quads.
    out += ["Mesh.RecombineAll = 1;", "Mesh.Algorithm = 6;", "Mesh.RecombinationAlgorithm = 2;",
            "Mesh.SubdivisionAlgorithm = 1;", "Mesh.MeshSizeMin = %r;" % size, "Mesh.MeshSizeMax = %r;" % size,
            "Mesh.MeshSizeExtendFromBoundary = 1;", "General.NumThreads = 1;", "Mesh.Binary = 1;"]
    open(path, "w").write("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gearquad", default=os.path.join(ROOT, "build", "gearquad"))
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--gmsh-reps", type=int, default=1)
    ap.add_argument("--no-gmsh", action="store_true")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "cli_speed"))
    ap.add_argument("--no-quiet", action="store_true", help="do not pass --quiet (for gearquad builds before it existed)")
    ap.add_argument("--gmsh-size", default="",
                    help="known gmsh element sizes per order of magnitude, e.g. 5=0.07638,6=0.02407 (skips the calibration)")
    ap.add_argument("--only", default="", help="comma-separated case names (e5, e6, refined, paper_mesh, paper_model)")
    ap.add_argument("--one-thread", action="store_true",
                    help="run gearquad with GEARQUAD_THREADS=1 (no second thread), to compare with the default")
    a = ap.parse_args()
    gq = os.path.abspath(a.gearquad)
    os.makedirs(a.out, exist_ok=True)
    job = os.path.join(ROOT, "data", "paper_pair.toml")
    cases = [
        ("e5", "mesh, base, nseg 32", ["mesh", job, "--nseg", "32", "--no-refine", "--no-smooth"]),
        ("e6", "mesh, base, nseg 100", ["mesh", job, "--nseg", "100", "--no-refine", "--no-smooth"]),
        ("refined", "mesh, nseg 32 refined (bench/refine_1e6.toml)", ["mesh", os.path.join(ROOT, "bench", "refine_1e6.toml"), "--no-smooth"]),
        ("paper_mesh", "mesh, the paper's example (refined, smoothed)", ["mesh", job]),
        ("paper_model", "model, the paper's pair (both gears, deck)", ["model", job]),
    ]
    only = set(filter(None, a.only.split(",")))
    rows = []
    for name, label, args in cases:
        if only and name not in only:
            continue
        d = os.path.join(a.out, name)
        walls, rss = [], []
        for _ in range(a.reps):
            shutil.rmtree(d, ignore_errors=True)
            w, m, _ = timed([gq] + args + ["-o", d] + ([] if a.no_quiet else ["--quiet"]),
                            env=dict(os.environ, GEARQUAD_THREADS="1") if a.one_thread else None)
            walls.append(w)
            rss.append(m)
        rep = json.load(open(os.path.join(d, "report.json")))
        if "mesh" in rep:
            elements = rep["mesh"]["elements"]
            nodes = rep["mesh"]["nodes"]
        else:
            bodies = [v for v in rep["model"].values() if isinstance(v, dict) and "elements" in v]
            elements = sum(b["elements"] for b in bodies)
            nodes = sum(b["nodes"] for b in bodies)
        sizes = {f: os.path.getsize(os.path.join(d, f)) for f in sorted(os.listdir(d)) if f != "report.json"}
        rows.append(dict(name=name, label=label, elements=elements, nodes=nodes, wall=statistics.median(walls),
                         walls=walls, rss=statistics.median(rss), sizes=sizes,
                         timing=rep.get("timing_s", {})))
        print("%-12s %9d elements  wall %s s  peak %.0f MB" % (name, elements, " ".join("%.2f" % w for w in walls),
                                                              statistics.median(rss) / 1e6), file=sys.stderr)

    gm = {}
    if not a.no_gmsh and shutil.which("gmsh"):
        geo_dir = os.path.join(a.out, "gmsh")
        os.makedirs(geo_dir, exist_ok=True)
        timed([gq, "geometry", job, "-o", os.path.join(geo_dir, "geometry"), "--samples", "64"])
        loop = boundary_loop(os.path.join(geo_dir, "geometry", "boundary.csv"))
        # Calibrate: quads ~ area / size^2; one coarse run measures the constant.
        def run_gmsh(size, reps):
            geo = os.path.join(geo_dir, "section_%g.geo" % size)
            msh = os.path.join(geo_dir, "section_%g.msh" % size)
            write_geo(loop, size, geo)
            walls, rss = [], []
            for _ in range(reps):
                if os.path.exists(msh):
                    os.remove(msh)
                w, m, _ = timed(["gmsh", geo, "-2", "-format", "msh41", "-bin", "-o", msh, "-v", "2"])
                walls.append(w)
                rss.append(m)
            q = json.loads(subprocess.run([gq, "quality", msh, "--json"], stdout=subprocess.PIPE, check=True,
                                          text=True).stdout)
            return dict(size=size, walls=walls, wall=statistics.median(walls), rss=statistics.median(rss),
                        elements=q["elements"], triangles=q["triangles"], msh_bytes=os.path.getsize(msh),
                        oddy_max=q["oddy_max"], oddy_avg=q["oddy_avg"])
        known = {int(k): float(v) for k, v in (kv.split("=") for kv in filter(None, a.gmsh_size.split(",")))}
        if not known or any(r["name"] in ("e5", "e6", "refined") and round(math.log10(r["elements"])) not in known
                            for r in rows if r["elements"] > 50000):
            coarse = run_gmsh(0.1, 1)
            k = coarse["elements"] * coarse["size"] ** 2
        for r in rows:
            if r["name"] in ("e5", "e6", "refined") and r["elements"] > 50000:
                target = r["elements"]
                key = round(math.log10(target))  # one gmsh mesh per order of magnitude
                if key not in gm and key in known:
                    gm[key] = run_gmsh(known[key], a.gmsh_reps)
                    print("gmsh size %g: %d quads, wall %s s, peak %.0f MB" % (
                        known[key], gm[key]["elements"], " ".join("%.1f" % w for w in gm[key]["walls"]),
                        gm[key]["rss"] / 1e6), file=sys.stderr)
                if key not in gm:
                    # Quads ~ k / size^2, with k drifting with the size: correct until within 5 %.
                    size = float("%.4g" % math.sqrt(k / target))
                    for _ in range(3):
                        trial = run_gmsh(size, 1)
                        if abs(trial["elements"] / target - 1) <= 0.05:
                            break
                        size = float("%.4g" % (size * math.sqrt(trial["elements"] / target)))
                    gm[key] = run_gmsh(size, a.gmsh_reps)
                    print("gmsh size %g: %d quads, wall %s s, peak %.0f MB" % (
                        size, gm[key]["elements"], " ".join("%.1f" % w for w in gm[key]["walls"]),
                        gm[key]["rss"] / 1e6), file=sys.stderr)
                r["gmsh"] = gm[key]

    def mb(b):
        return "%.1f" % (b / 1e6)
    lines = ["| case | elements | wall s, median (runs) | peak RSS MB | bytes/element | outputs MB | gmsh: quads, wall s, peak MB | gmsh / gearquad wall |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        g = r.get("gmsh")
        lines.append("| %s | %s | %.2f (%s) | %s | %.0f | %s | %s | %s |" % (
            r["label"], format(r["elements"], ","), r["wall"], ", ".join("%.2f" % w for w in r["walls"]), mb(r["rss"]),
            r["rss"] / r["elements"], ", ".join("%s %s" % (f, mb(s)) for f, s in r["sizes"].items()),
            ("%s, %.1f, %s" % (format(g["elements"], ","), g["wall"], mb(g["rss"]))) if g else "–",
            ("%.0f×" % (g["wall"] / r["wall"])) if g else "–"))
    table = "\n".join(lines)
    print(table)
    with open(os.path.join(a.out, "cli_speed.md"), "w") as f:
        f.write(table + "\n")
    with open(os.path.join(a.out, "cli_speed.json"), "w") as f:
        json.dump(dict(rows=rows, gmsh=list(gm.values())), f, indent=1)


if __name__ == "__main__":
    main()
