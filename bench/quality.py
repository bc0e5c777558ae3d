#!/usr/bin/env python3
"""Mesh quality benchmark (issue 11): for the paper's example and each tooth family, Oddy's f_O
(max / average), the minimum scaled Jacobian and the element count of `gearquad mesh` (refined,
smoothed), beside gmsh meshing the same boundary (our `gearquad geometry` boundary.csv, one spline
per curve) at about the same element count with the best of several full-quad settings.
Writes out/quality/quality.md (the table), quality.json and one SVG per case with the worst
element of each mesh (ours left, gmsh right), drawn with its neighbourhood.

Usage: python3 bench/quality.py [--gearquad build/gearquad] [--out out/quality] [--no-gmsh]
                                [--only NAME,...] [--set SECTION.KEY=VALUE ...]
--set changes the jobs (e.g. --set smoothing.boundary='"slide"'), to measure a lever on the
whole set. Figures come from `gearquad quality --json` on the written .msh (ours and gmsh's)."""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CASES = [  # name, job, what[, job changes]
    ("paper", "data/paper_pair.toml", "the paper's example (3 teeth, Table 3), the paper's smoothing (fixed, power 1)"),
    ("paper_defaults", "data/paper_pair.toml", "the same, default smoothing (slide, power 2)",
     ['smoothing.boundary="slide"', "smoothing.power=2"]),
    ("asymmetric", "data/asymmetric.toml", "data/asymmetric.toml (20/30 deg)"),
    ("asym_20_35", "data/quality/asym_20_35.toml", "rack-generated asymmetric 20/35 deg"),
    ("undercut", "data/undercut.toml", "data/undercut.toml (z 10, x 0, one tooth)"),
    ("undercut_z8", "data/quality/undercut_z8.toml", "rack-generated z 8, x 0 (undercut)"),
    ("shifted_pinion", "data/quality/shifted_pinion.toml", "shifted pinion m 4.5, z 16, x +0.5"),
    ("high_addendum", "data/quality/high_addendum.toml", "high addendum 1.3 m, z 30"),
    ("unusual_profile", "data/unusual_profile.toml", "data/unusual_profile.toml (CSV, tip relief)"),
    ("cycloidal", "data/profiles/cycloidal.toml", "cycloidal CSV, m 2, z 24"),
    ("tip_relief", "data/profiles/tip_relief.toml", "CSV involute m 3, z 20, tip relief, arc fillet"),
    ("chamfered", "data/profiles/chamfered.toml", "CSV tooth with a tip chamfer"),
    ("asym_csv", "data/profiles/asymmetric.toml", "CSV asymmetric 20/32 deg"),
]

# gmsh's full-quad settings tried (the element size is searched for each to match our count).
# subdivide: the size is for the triangles before one quad subdivision (4 quads each).
GMSH_SETTINGS = [
    ("frontal+simple+subdiv", {"Mesh.Algorithm": 6, "Mesh.RecombineAll": 1, "Mesh.RecombinationAlgorithm": 2,
                               "Mesh.SubdivisionAlgorithm": 1}),
    ("frontal+blossom+subdiv", {"Mesh.Algorithm": 6, "Mesh.RecombineAll": 1, "Mesh.RecombinationAlgorithm": 3,
                                "Mesh.SubdivisionAlgorithm": 1}),
    ("delaunay+blossom+subdiv", {"Mesh.Algorithm": 5, "Mesh.RecombineAll": 1, "Mesh.RecombinationAlgorithm": 1,
                                 "Mesh.SubdivisionAlgorithm": 1}),
    ("frontal+blossom", {"Mesh.Algorithm": 6, "Mesh.RecombineAll": 1, "Mesh.RecombinationAlgorithm": 1}),
    ("frontal-quad+blossom", {"Mesh.Algorithm": 8, "Mesh.RecombineAll": 1, "Mesh.RecombinationAlgorithm": 1}),
    ("quasi-structured", {"Mesh.Algorithm": 11, "Mesh.RecombineAll": 1}),
]


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def edit_job(text, sets):
    """Sets SECTION.KEY = VALUE in a TOML job (replacing the key or adding it to the section)."""
    for s in sets:
        lhs, value = s.split("=", 1)
        section, key = lhs.rsplit(".", 1)
        head = "[%s]" % section
        lines = text.split("\n")
        start = next((i for i, l in enumerate(lines) if l.strip() == head), None)
        if start is None:
            lines += ["", head, "%s = %s" % (key, value)]
        else:
            end = next((i for i in range(start + 1, len(lines)) if lines[i].lstrip().startswith("[")), len(lines))
            for i in range(start + 1, end):
                if re.match(r"\s*%s\s*=" % re.escape(key), lines[i]):
                    lines[i] = "%s = %s" % (key, value)
                    break
            else:
                lines.insert(start + 1, "%s = %s" % (key, value))
        text = "\n".join(lines)
    return text


def read_msh(path):
    """Nodes and quads of a Gmsh 4.1 ASCII file."""
    L = open(path).read().split("\n")
    nodes, quads = {}, []
    i = 0
    while i < len(L):
        if L[i] == "$Nodes":
            nb = int(L[i + 1].split()[0])
            i += 2
            for _ in range(nb):
                _d, _t, _p, n = map(int, L[i].split())
                tags = [int(L[i + 1 + k]) for k in range(n)]
                for k in range(n):
                    x, y, _z = map(float, L[i + 1 + n + k].split())
                    nodes[tags[k]] = (x, y)
                i += 1 + 2 * n
        elif L[i] == "$Elements":
            nb = int(L[i + 1].split()[0])
            i += 2
            for _ in range(nb):
                _d, _t, typ, n = map(int, L[i].split())
                for k in range(n):
                    if typ == 3:
                        quads.append([nodes[int(v)] for v in L[i + 1 + k].split()[1:5]])
                i += 1 + n
        else:
            i += 1
    return quads


def oddy(q):
    m = 0.0
    for k in range(4):
        a = (q[(k + 1) % 4][0] - q[k][0], q[(k + 1) % 4][1] - q[k][1])
        b = (q[(k + 3) % 4][0] - q[k][0], q[(k + 3) % 4][1] - q[k][1])
        J = a[0] * b[1] - a[1] * b[0]
        if J <= 0:
            return math.inf
        g11, g22, g12 = a[0] ** 2 + a[1] ** 2, b[0] ** 2 + b[1] ** 2, a[0] * b[0] + a[1] * b[1]
        m = max(m, ((g11 - g22) ** 2 + 4 * g12 ** 2) / (2 * J * J))
    return m


def vtu_cells(path):
    """The Int32 and Float64 cell arrays of an ASCII .vtu (gearquad's), by name."""
    text = open(path).read()
    cells = text[text.index("<CellData"):]
    out = {}
    for m in re.finditer(r'<DataArray type="(Int32|Float64)" Name="([a-z_]+)" format="ascii">\n(.*?)</DataArray>', cells, re.S):
        conv = int if m.group(1) == "Int32" else float
        out[m.group(2)] = [conv(v) for v in m.group(3).split()]
    return out


def classes(path):
    """f_O by element class: template-1 pieces, template-2 pieces, untouched base elements
    (level 0), refined elements (level > 0, no template): count, average, maximum, and how much
    each class adds to the mesh's average (its f_O sum over all elements)."""
    c = vtu_cells(path)
    n = len(c["oddy"])
    groups = {}
    for f, t, lv in zip(c["oddy"], c["transition"], c["level"]):
        k = "template1" if t == 1 else "template2" if t == 2 else "base" if lv == 0 else "refined"
        groups.setdefault(k, []).append(f)
    return {k: dict(count=len(v), avg=sum(v) / len(v), max=max(v), share=sum(v) / n) for k, v in sorted(groups.items())}


def quality(gq, msh):
    r = run([gq, "quality", msh, "--json"])
    if r.returncode == 3:  # measured, with inverted elements (q["inverted"] > 0): the caller rejects it
        return json.loads(r.stdout)
    if r.returncode:
        return None
    return json.loads(r.stdout)


def worst_panel(quads, x0, label):
    """SVG group: the worst element (red) and the elements around it, in a 300x300 box at x0."""
    i = max(range(len(quads)), key=lambda k: oddy(quads[k]))
    w = quads[i]
    cx, cy = sum(p[0] for p in w) / 4, sum(p[1] for p in w) / 4
    size = max(math.dist(a, b) for a in w for b in w)
    half = 3.0 * size
    sc = 150.0 / half
    tr = lambda p: (x0 + 150 + (p[0] - cx) * sc, 170 - (p[1] - cy) * sc)
    cid = "c%d" % x0
    out = ['<clipPath id="%s"><rect x="%g" y="20" width="300" height="300"/></clipPath>' % (cid, x0),
           '<rect x="%g" y="20" width="300" height="300" fill="white" stroke="#888"/>' % x0,
           '<g clip-path="url(#%s)">' % cid]
    clip = lambda q: any(abs(p[0] - cx) < 1.3 * half and abs(p[1] - cy) < 1.3 * half for p in q)
    for k, q in enumerate(quads):
        if not clip(q):
            continue
        pts = " ".join("%.2f,%.2f" % tr(p) for p in q)
        fill = "#e33" if k == i else "#dde8f5"
        out.append('<polygon points="%s" fill="%s" stroke="#234" stroke-width="0.6"/>' % (pts, fill))
    out.append("</g>")
    f = oddy(w)
    out.append('<text x="%g" y="14" font-size="9" font-family="sans-serif">%s: worst f_O %.3g at (%.2f, %.2f) mm</text>'
               % (x0, label, f, cx, cy))
    return out, (cx, cy, f)


def gmsh_geo(loop, size, settings, path):
    sys.path.insert(0, HERE)
    from cli_speed import loop_geo
    out = ['SetFactory("Built-in");'] + loop_geo(loop, size)
    out += ["%s = %r;" % kv for kv in settings.items()]
    out += ["Mesh.MeshSizeMin = %r;" % size, "Mesh.MeshSizeMax = %r;" % size, "General.NumThreads = 1;"]
    open(path, "w").write("\n".join(out) + "\n")


def gmsh_best(gq, loop, target, work):
    """Each setting at the size that gives about `target` quads (within 5 %, a few tries);
    the best all-quad result by f_O max, then average."""
    sys.path.insert(0, HERE)
    results = []
    for name, st in GMSH_SETTINGS:
        size, best = 1.0, None
        for _ in range(10):
            geo, msh = os.path.join(work, name + ".geo"), os.path.join(work, name + ".msh")
            gmsh_geo(loop, size, st, geo)
            r = run(["gmsh", geo, "-2", "-format", "msh41", "-o", msh, "-v", "1"], timeout=300)
            if r.returncode or not os.path.exists(msh):
                break
            q = quality(gq, msh)
            if not q or q["elements"] == 0:
                break
            cand = dict(setting=name, size=size, msh=msh, **{k: q[k] for k in ("elements", "triangles", "oddy_max", "oddy_avg",
                                                                               "scaled_jacobian_min", "inverted")})
            if best is None or abs(q["elements"] - target) < abs(best["elements"] - target):
                best = cand
                shutil.copy(msh, msh + ".best")
            if abs(q["elements"] - target) <= 0.05 * target:
                break
            size *= math.sqrt(q["elements"] / target)
        if best and best["triangles"] == 0 and best["inverted"] == 0:
            best["msh"] += ".best"
            results.append(best)
    # Within 15 % of our count first (the size search does not always get closer), then f_O max.
    results.sort(key=lambda b: (abs(b["elements"] - target) > 0.15 * target, b["oddy_max"], b["oddy_avg"]))
    return results


def percentile(v, p):
    """Linear-interpolated percentile (as numpy's default), p in 0..100."""
    v = sorted(v)
    k = (len(v) - 1) * p / 100.0
    f = int(math.floor(k))
    c = min(f + 1, len(v) - 1)
    return v[f] + (v[c] - v[f]) * (k - f)


def element_class(transition, level):
    return "template1" if transition == 1 else "template2" if transition == 2 else "base" if level == 0 else "refined"


def random_runs(folder):
    """The valid `mesh` runs of a kept robustness sweep (scripts/robustness_sweep.py --keep --out
    FOLDER): per run its job's settings, report.json's figures and the worst element's class,
    patch and level (from the binary .vtu, read by the sweep's own reader)."""
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    from robustness_sweep import read_vtu
    work = os.path.join(folder, "work")
    rows = []
    for run_dir in sorted(os.listdir(work)):
        out = os.path.join(work, run_dir, "out")
        if not run_dir.endswith("_mesh") or not os.path.exists(os.path.join(out, "mesh.vtu")):
            continue
        job = open(os.path.join(work, run_dir, "job.toml")).read()
        rep = json.load(open(os.path.join(out, "report.json")))
        _n, cells, arr = read_vtu(os.path.join(out, "mesh.vtu"))
        w = max(range(cells), key=lambda k: arr["oddy"][k])
        design, gear = run_dir.split("_")[:2]
        rows.append(dict(design=int(design), gear=int(gear), auto="counts_per_nseg" not in job,
                         smoothed=isinstance(rep.get("smoothing"), dict), table="[smoothing]" in job, z=int(re.search(r"z = (\d+)", rep["tooth"]).group(1)) if re.search(r"z = (\d+)", str(rep.get("tooth"))) else 0,
                         nseg=rep["nseg"], elements=cells, oddy_max=rep["quality"]["oddy_max"],
                         oddy_avg=rep["quality"]["oddy_avg"], sj_min=rep["quality"]["scaled_jacobian_min"],
                         worst_class=element_class(arr["transition"][w], arr["level"][w]),
                         worst_patch="ABCDEFGH"[arr["patch"][w]], worst_level=arr["level"][w],
                         worst_sj=arr["scaled_jacobian"][w]))
    return rows


def random_report(folder, worst):
    """Issue 11's random goal on a kept sweep: percentiles per group, the worst runs of the
    automatic counts, and the class of the worst element of every run above f_O max 10."""
    rows = random_runs(folder)
    groups = [("automatic counts", lambda r: r["auto"]), ("  with [smoothing]", lambda r: r["auto"] and r["table"]),
              ("  without [smoothing]", lambda r: r["auto"] and not r["table"]),
              ("  unsmoothed", lambda r: r["auto"] and not r["smoothed"]),
              ("the paper's counts", lambda r: not r["auto"])]
    md = ["| runs | count | f_O max median / 90th / 99th / largest | f_O avg median / 90th / 99th | smallest SJ |",
          "|---|---|---|---|---|"]
    for name, sel in groups:
        s = [r for r in rows if sel(r)]
        if not s:
            continue
        mx, av = [r["oddy_max"] for r in s], [r["oddy_avg"] for r in s]
        md.append("| %s | %d | %.2f / %.2f / %.2f / %.2f | %.3f / %.3f / %.3f | %.3f |" % (
            name.strip(), len(s), percentile(mx, 50), percentile(mx, 90), percentile(mx, 99), max(mx),
            percentile(av, 50), percentile(av, 90), percentile(av, 99), min(r["sj_min"] for r in s)))
    md += ["", "| design | gear | z | nseg | smoothed | elements | f_O max | f_O avg | worst element (class, patch, level, SJ) |",
           "|---|---|---|---|---|---|---|---|---|"]
    auto = sorted((r for r in rows if r["auto"]), key=lambda r: -r["oddy_max"])
    for r in auto[:worst]:
        md.append("| %d | %d | %d | %d | %s | %d | %.2f | %.3f | %s, %s, %d, %.2f |" % (
            r["design"], r["gear"], r["z"], r["nseg"], "yes" if r["smoothed"] else "no", r["elements"], r["oddy_max"],
            r["oddy_avg"], r["worst_class"], r["worst_patch"], r["worst_level"], r["worst_sj"]))
    tally = {}
    for r in auto:
        if r["oddy_max"] > 10:
            k = (r["worst_class"], "smoothed" if r["smoothed"] else "unsmoothed")
            tally[k] = tally.get(k, 0) + 1
    md += ["", "automatic-count runs above f_O max 10 by the worst element's class: " +
           (", ".join("%s %s %d" % (c, s, n) for (c, s), n in sorted(tally.items(), key=lambda kv: -kv[1])) or "none")]
    return rows, "\n".join(md) + "\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gearquad", default=os.path.join(ROOT, "build", "gearquad"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "quality"))
    ap.add_argument("--no-gmsh", action="store_true")
    ap.add_argument("--only", default="")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--random", metavar="SWEEP_OUT",
                    help="instead of the families: issue 11's random goal on a kept sweep "
                         "(scripts/robustness_sweep.py --keep --out SWEEP_OUT)")
    ap.add_argument("--worst", type=int, default=5, help="with --random: how many of the worst runs to list")
    a = ap.parse_args()
    if a.random:
        rows, md = random_report(a.random, a.worst)
        os.makedirs(a.out, exist_ok=True)
        json.dump(rows, open(os.path.join(a.out, "random.json"), "w"), indent=1)
        open(os.path.join(a.out, "random.md"), "w").write(md)
        print(md, end="")
        return
    gq = os.path.abspath(a.gearquad)
    os.makedirs(a.out, exist_ok=True)
    only = set(a.only.split(",")) if a.only else None
    rows = []
    for name, job, what, *case_sets in CASES:
        if only and name not in only:
            continue
        src = os.path.join(ROOT, job)
        d = os.path.join(a.out, name)
        os.makedirs(d, exist_ok=True)
        # The job (with --set) beside a copy of its profile CSV, if any.
        text = edit_job(open(src).read(), (case_sets[0] if case_sets else []) + a.set)
        m = re.search(r'profile_csv\s*=\s*"([^"]+)"', text)
        if m:
            shutil.copy(os.path.join(os.path.dirname(src), m.group(1)), os.path.join(d, os.path.basename(m.group(1))))
            text = text.replace(m.group(0), 'profile_csv = "%s"' % os.path.basename(m.group(1)))
        jp = os.path.join(d, "job.toml")
        open(jp, "w").write(text)
        r = run([gq, "mesh", jp, "-o", d, "--quiet", "--ascii", "--formats", "msh,vtu"])
        row = dict(name=name, what=what)
        if r.returncode:
            row["error"] = r.stderr.strip().splitlines()[-1]
            rows.append(row)
            print(name, "ERROR", row["error"])
            continue
        rep = json.load(open(os.path.join(d, "report.json")))
        q = quality(gq, os.path.join(d, "mesh.msh"))
        row.update(elements=q["elements"], oddy_max=q["oddy_max"], oddy_avg=q["oddy_avg"], sj_min=q["scaled_jacobian_min"],
                   smoothing_s=rep.get("timing_s", {}).get("smoothing"), classes=classes(os.path.join(d, "mesh.vtu")))
        ours = read_msh(os.path.join(d, "mesh.msh"))
        svg = ['<svg xmlns="http://www.w3.org/2000/svg" width="640" height="330" viewBox="0 0 640 330">']
        part, row["worst"] = worst_panel(ours, 10, "gearquad")
        svg += part
        if not a.no_gmsh and shutil.which("gmsh"):
            gd = os.path.join(d, "gmsh")
            os.makedirs(gd, exist_ok=True)
            run([gq, "geometry", jp, "-o", gd, "--samples", "64"])
            sys.path.insert(0, HERE)
            from cli_speed import boundary_loop
            loop = boundary_loop(os.path.join(gd, "boundary.csv"))
            # gmsh's meshes depend on the boundary and the target count only: kept between runs
            # (delete out/quality/NAME/gmsh to redo them).
            cache = os.path.join(gd, "gmsh_best.json")
            key = dict(target=q["elements"], boundary=open(os.path.join(gd, "boundary.csv")).read())
            old = json.load(open(cache)) if os.path.exists(cache) else None
            if old and old["key"] == key and all(os.path.exists(b["msh"]) for b in old["results"]):
                res = sorted(old["results"], key=lambda b: (abs(b["elements"] - q["elements"]) > 0.15 * q["elements"],
                                                            b["oddy_max"], b["oddy_avg"]))
            else:
                res = gmsh_best(gq, loop, q["elements"], gd)
                json.dump(dict(key=key, results=res), open(cache, "w"))
            row["gmsh_all"] = [{k: v for k, v in b.items() if k != "msh"} for b in res]
            if res:
                g = res[0]
                row["gmsh"] = {k: v for k, v in g.items() if k != "msh"}
                part, row["gmsh"]["worst"] = worst_panel(read_msh(g["msh"]), 330, "gmsh " + g["setting"])
                svg += part
        svg.append("</svg>")
        open(os.path.join(a.out, name + "_worst.svg"), "w").write("\n".join(svg) + "\n")
        rows.append(row)
        g = row.get("gmsh", {})
        print("%-16s %6d  f_O max %7.3f avg %6.3f  SJ min %5.3f | gmsh %s %s %s %s %s" % (
            name, row["elements"], row["oddy_max"], row["oddy_avg"], row["sj_min"], g.get("setting", "-"),
            g.get("elements", "-"), "%.3f" % g["oddy_max"] if g else "-", "%.3f" % g["oddy_avg"] if g else "-",
            "%.3f" % g["scaled_jacobian_min"] if g else "-"), flush=True)
    md = ["| tooth | elements | f_O max | f_O avg | min SJ | worst at (mm) | gmsh best (setting) | gmsh elements | gmsh f_O max | gmsh f_O avg | gmsh min SJ |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "error" in r:
            md.append("| %s | error: %s |" % (r["what"], r["error"]))
            continue
        g = r.get("gmsh")
        w = r["worst"]
        gs = ("%s | %d | %.2f | %.3f | %.3f" % (g["setting"], g["elements"], g["oddy_max"], g["oddy_avg"], g["scaled_jacobian_min"])
              if g else "– | – | – | – | –")
        md.append("| %s | %d | %.2f | %.3f | %.3f | (%.2f, %.2f) | %s |" % (r["what"], r["elements"], r["oddy_max"], r["oddy_avg"],
                                                                        r["sj_min"], w[0], w[1], gs))
    md += ["", "f_O by element class (count / average / max / share of the mesh average):", "",
           "| tooth | template 1 pieces | template 2 pieces | refined (no template) | base (level 0) |", "|---|---|---|---|---|"]
    for r in rows:
        if "error" in r:
            continue
        cl = r["classes"]
        cell = lambda k: ("%d / %.3f / %.2f / %.3f" % (cl[k]["count"], cl[k]["avg"], cl[k]["max"], cl[k]["share"])
                          if k in cl else "–")
        md.append("| %s | %s | %s | %s | %s |" % (r["name"], cell("template1"), cell("template2"), cell("refined"), cell("base")))
    open(os.path.join(a.out, "quality.md"), "w").write("\n".join(md) + "\n")
    json.dump(dict(sets=a.set, rows=rows), open(os.path.join(a.out, "quality.json"), "w"), indent=1)
    print("\n".join(md))


if __name__ == "__main__":
    main()
