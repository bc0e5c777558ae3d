"""Two mesh cycles side by side (scripts/cycle.sh): the unmodified pair and the tip-relieved one.
Prints a markdown table (loaded TE, load transfer, pressures, root stresses, balances) and
writes DIR/cycle_compare_te.svg and DIR/cycle_compare_load_share.svg (both cycles on one chart,
the geometric single-contact limits marked).
Load transfer is read off the torque share F_i lever1_i / T of each tooth pair: its largest change
between neighbouring positions (per degree of roll) says how abruptly a pair takes up or gives
off its load.
Usage: python3 scripts/cycle_compare.py A/cycle.json B/cycle.json [--names A,B] [--out DIR]"""
import argparse
import json
import math
import os


def load(path):
    c = json.load(open(path))
    pos = sorted((p for p in c["positions"] if p["ok"]), key=lambda p: p["roll_deg"])
    return c, pos


def shares(pos):
    """torque share per tooth pair against roll (0 where the pair has no contact pair)."""
    keys = sorted({(q["tooth1"], q["tooth2"]) for p in pos for q in p["pairs"]})
    out = {}
    for k in keys:
        pts = []
        for p in pos:
            v = [q["torque_share"] for q in p["pairs"] if (q["tooth1"], q["tooth2"]) == k]
            pts.append((p["roll_deg"], v[0] if v else 0.0))
        out[k] = pts
    return out


def max_rate(series):
    best = 0.0
    for pts in series.values():
        for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
            if x1 > x0:
                best = max(best, abs(y1 - y0) / (x1 - x0))
    return best


def figures(c, pos):
    te = [p["te_loaded_um"] for p in pos]
    te0 = [p["te_unloaded_um"] for p in pos]
    sh = shares(pos)
    pmax = max(q["p_max_MPa"] for p in pos for q in p["pairs"])
    root = max(max(q["fillet_max_principal1_MPa"] or 0, q["fillet_max_principal2_MPa"] or 0) for p in pos for q in p["pairs"])
    tb = max(abs(p["torque_balance_error"] or 0) for p in pos)
    ss = max(abs(sum(q["torque_share"] for q in p["pairs"]) - 1) for p in pos)
    jumps = [abs(b - a) for a, b in zip(te, te[1:])]
    return {
        "positions": f"{len(pos)} of {c['setup']['positions']}",
        "loaded TE min / max um": f"{min(te):.3f} / {max(te):.3f}",
        "loaded TE peak-to-peak um": f"{max(te) - min(te):.3f}",
        "largest TE change between positions um": f"{max(jumps):.3f}",
        "unloaded TE peak-to-peak um": f"{max(te0) - min(te0):.3f}",
        "largest torque-share change per deg of roll": f"{max_rate(sh):.3f}",
        "pairs with a contact pair per position": f"{min(len(p['pairs']) for p in pos)}-{max(len(p['pairs']) for p in pos)}",
        "max p_max MPa": f"{pmax:.0f}",
        "max loaded-fillet max principal MPa": f"{root:.0f}",
        "max mesh stiffness N/(mm um)": f"{max(p['mesh_stiffness_N_per_mm_um'] for p in pos):.2f}",
        "largest torque balance error %": f"{100 * tb:.3f}",
        "largest |sum of torque shares - 1| %": f"{100 * ss:.3f}",
        "ccx s (sum over positions)": f"{sum(p['seconds_ccx'] for p in pos):.0f}",
    }


def chart(path, title, ylabel, setup, series, from_zero=False):
    """series: list of (name, colour, dashed, [(x, y)])."""
    W, H, x0, x1, y0, y1 = 780, 480, 80, 760, 50, 370
    xs = [x for _, _, _, pts in series for x, _ in pts]
    ys = [y for _, _, _, pts in series for _, y in pts]
    xa, xb = min(xs), max(xs)
    ya, yb = (0.0 if from_zero else min(ys)), max(ys)
    pad = 0.08 * max(yb - ya, 1e-9)
    yb += pad
    if not from_zero:
        ya -= pad
    X = lambda x: x0 + (x - xa) / (xb - xa) * (x1 - x0)
    Y = lambda y: y1 - (y - ya) / (yb - ya) * (y1 - y0)
    o = [f'<?xml version="1.0" encoding="UTF-8"?>\n<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
         f'viewBox="0 0 {W} {H}" font-family="sans-serif">', '<rect width="100%" height="100%" fill="white"/>',
         f'<text x="{(x0 + x1) / 2}" y="24" font-size="15" text-anchor="middle">{title}</text>']
    for b in setup["single_contact_begin_roll_deg"]:
        for e in setup["single_contact_end_roll_deg"]:
            if e > b and e - b < setup["pitch1_deg"]:
                o.append(f'<rect x="{X(max(b, xa)):.2f}" y="{y0}" width="{X(min(e, xb)) - X(max(b, xa)):.2f}" height="{y1 - y0}" fill="#f2f2f2"/>')
                o.append(f'<text x="{(X(b) + X(e)) / 2:.2f}" y="{y0 + 14}" font-size="11" text-anchor="middle" fill="#666">single contact (geometry)</text>')
    step = 10 ** math.floor(math.log10((yb - ya) / 5))
    for m in (1, 2, 5, 10):
        if (yb - ya) / (m * step) <= 6:
            step *= m
            break
    t = math.ceil(ya / step) * step
    while t <= yb:
        o.append(f'<line x1="{x0}" x2="{x1}" y1="{Y(t):.2f}" y2="{Y(t):.2f}" stroke="#ddd"/>')
        o.append(f'<text x="{x0 - 6}" y="{Y(t) + 4:.2f}" font-size="11" text-anchor="end">{t:g}</text>')
        t += step
    t = math.ceil(xa)
    while t <= xb:
        o.append(f'<text x="{X(t):.2f}" y="{y1 + 16}" font-size="11" text-anchor="middle">{t:g}</text>')
        t += 1
    o.append(f'<rect x="{x0}" y="{y0}" width="{x1 - x0}" height="{y1 - y0}" fill="none" stroke="black"/>')
    o.append(f'<text x="{(x0 + x1) / 2}" y="{y1 + 36}" font-size="12" text-anchor="middle">roll angle of gear 1, deg (0: pitch point)</text>')
    o.append(f'<text x="18" y="{(y0 + y1) / 2}" font-size="12" text-anchor="middle" transform="rotate(-90 18 {(y0 + y1) / 2})">{ylabel}</text>')
    for i, (name, colour, dashed, pts) in enumerate(series):
        d = " ".join(f"{X(x):.2f},{Y(y):.2f}" for x, y in pts)
        o.append(f'<polyline points="{d}" fill="none" stroke="{colour}" stroke-width="2"' + (' stroke-dasharray="6,4"' if dashed else "") + "/>")
        for x, y in pts:
            o.append(f'<circle cx="{X(x):.2f}" cy="{Y(y):.2f}" r="2.5" fill="{colour}"/>')
        ly = y1 + 60 + 18 * (i // 3)
        lx = x0 + 10 + 230 * (i % 3)
        o.append(f'<line x1="{lx}" x2="{lx + 24}" y1="{ly - 4}" y2="{ly - 4}" stroke="{colour}" stroke-width="2"' + (' stroke-dasharray="6,4"' if dashed else "") + "/>")
        o.append(f'<text x="{lx + 30}" y="{ly}" font-size="11">{name}</text>')
    o.append("</svg>\n")
    with open(path, "w") as f:
        f.write("\n".join(o))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--names", default="unmodified,tip relief")
    ap.add_argument("--out", default=".")
    a = ap.parse_args()
    names = a.names.split(",")
    (ca, pa), (cb, pb) = load(a.a), load(a.b)
    fa, fb = figures(ca, pa), figures(cb, pb)
    print(f"| figure | {names[0]} | {names[1]} |\n|---|---|---|")
    for k in fa:
        print(f"| {k} | {fa[k]} | {fb[k]} |")
    chart(os.path.join(a.out, "cycle_compare_te.svg"), "Loaded transmission error", "um along the line of action", ca["setup"],
          [(names[0] + " loaded", "#1f77b4", False, [(p["roll_deg"], p["te_loaded_um"]) for p in pa]),
           (names[1] + " loaded", "#d62728", False, [(p["roll_deg"], p["te_loaded_um"]) for p in pb]),
           (names[1] + " unloaded", "#d62728", True, [(p["roll_deg"], p["te_unloaded_um"]) for p in pb])], from_zero=True)
    sa, sb = shares(pa), shares(pb)
    series = []
    colours = ["#1f77b4", "#2ca02c", "#9467bd"]
    for i, k in enumerate(sorted(sa)):
        series.append((f"{names[0]} {k[0]}/{k[1]}", colours[i % 3], True, sa[k]))
    for i, k in enumerate(sorted(sb)):
        series.append((f"{names[1]} {k[0]}/{k[1]}", colours[i % 3], False, sb[k]))
    chart(os.path.join(a.out, "cycle_compare_load_share.svg"), "Load share (torque share F_i lever1_i / T) per tooth pair",
          "torque share", ca["setup"], series, from_zero=True)


if __name__ == "__main__":
    main()
