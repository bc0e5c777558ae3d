"""Writes the profile CSVs of the quality benchmark (data/profiles/, bench/quality.py):
  cycloidal.csv      m 2, z 24: epicycloid addendum and hypocycloid dedendum (rolling circles of
                     radius 0.4 R, the pitch radius R = 24 mm), a circular fillet of 0.3 m to the
                     root circle (1.25 m below the pitch circle).
  tip_relief.csv     m 3, z 20, 20 deg involute with a 30 um parabolic tip relief over the upper
                     40 % of each flank and its own circular-arc fillet (0.3 m) to the root circle.
  chamfered.csv      m 2, z 30 (the paper's tooth) with a 45 deg tip chamfer of 0.1 m on both tips.
  asymmetric.csv     m 2, z 30, 20/32 deg involute flanks (from `gearquad geometry` of a rack job).
Usage: python3 scripts/make_profiles.py [--gearquad build/gearquad] [--out data/profiles]
Everything but asymmetric.csv is computed here in closed form or by bisection; asymmetric.csv and
chamfered.csv start from `gearquad geometry` (the rack-generated tooth)."""
import argparse
import math
import os
import subprocess
import tempfile


def rot(p, a):
    c, s = math.cos(a), math.sin(a)
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def bisect(f, a, b, n=200):
    fa = f(a)
    for _ in range(n):
        m = 0.5 * (a + b)
        fm = f(m)
        if (fm > 0) == (fa > 0):
            a, fa = m, fm
        else:
            b = m
    return 0.5 * (a + b)


def dist_to_polyline(p, pts):
    best = 1e300
    for a, b in zip(pts, pts[1:]):
        dx, dy = b[0] - a[0], b[1] - a[1]
        L2 = dx * dx + dy * dy
        t = max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / L2))
        q = (a[0] + t * dx, a[1] + t * dy)
        best = min(best, math.dist(p, q))
    return best


def fillet_arc(flank, rf, Rf, z, n=24):
    """A circle of radius rf tangent to the right flank polyline (tip to root, tooth centred on +x
    at angle 0, right flank at negative angles) and to the root circle Rf: its centre on the circle
    Rf + rf. Returns (profile part kept, fillet points from the flank to the rim side)."""
    Rc = Rf + rf
    rim = -math.pi / z
    # Centre angle where the distance to the flank is rf (angles between the flank and the rim side).
    def g(ang):
        c = (Rc * math.cos(ang), Rc * math.sin(ang))
        return dist_to_polyline(c, flank) - rf
    lo = rim
    hi = math.atan2(flank[-1][1], flank[-1][0])
    if g(lo) < 0:
        raise SystemExit("fillet radius too large for the tooth space")
    ang = bisect(g, lo, hi)
    c = (Rc * math.cos(ang), Rc * math.sin(ang))
    # Tangent point: nearest flank point to the centre; cut the flank there.
    best, bi, bt = 1e300, 0, 0.0
    for i, (a, b) in enumerate(zip(flank, flank[1:])):
        dx, dy = b[0] - a[0], b[1] - a[1]
        t = max(0.0, min(1.0, ((c[0] - a[0]) * dx + (c[1] - a[1]) * dy) / (dx * dx + dy * dy)))
        q = (a[0] + t * dx, a[1] + t * dy)
        d = math.dist(c, q)
        if d < best:
            best, bi, bt = d, i, t
    a, b = flank[bi], flank[bi + 1]
    tp = (a[0] + bt * (b[0] - a[0]), a[1] + bt * (b[1] - a[1]))
    kept = flank[:bi + 1] + [tp]
    # Arc from the tangent point to the root circle (angle of the centre), then the root circle.
    a0 = math.atan2(tp[1] - c[1], tp[0] - c[0])
    a1 = math.atan2(-c[1], -c[0])  # towards the gear centre
    while a1 > a0:
        a1 -= 2 * math.pi
    while a1 < a0 - 2 * math.pi:
        a1 += 2 * math.pi
    if a0 - a1 > math.pi:  # the short way round
        a1 += 2 * math.pi
    arc = [(c[0] + rf * math.cos(a0 + (a1 - a0) * k / n), c[1] + rf * math.sin(a0 + (a1 - a0) * k / n)) for k in range(n + 1)]
    arc[-1] = (Rf * math.cos(ang), Rf * math.sin(ang))
    m = max(2, int(abs(ang - rim) / 0.01))
    root = [(Rf * math.cos(ang + (rim - ang) * k / m), Rf * math.sin(ang + (rim - ang) * k / m)) for k in range(1, m + 1)]
    return kept, arc + root


def write_csv(path, note, top, right_profile, right_fillet):
    """Writes a symmetric tooth (mirror of the right half) centred on +y."""
    to_y = lambda p: rot(p, math.pi / 2)
    mirror = lambda p: (-p[0], p[1])
    rp = [to_y(p) for p in right_profile]
    rf = [to_y(p) for p in right_fillet]
    lp = [mirror(p) for p in rp]
    lf = [mirror(p) for p in rf]
    tl = [to_y(p) for p in top]
    top_land = [mirror(p) for p in tl[::-1]] + tl[1:]
    write_curves(path, note, {"top_land": top_land, "left_profile": lp, "left_fillet": lf,
                              "right_profile": rp, "right_fillet": rf})


def write_curves(path, note, c):
    with open(path, "w") as f:
        f.write("# %s; made by scripts/make_profiles.py\ncurve,x,y\n" % note)
        for name in ("top_land", "left_profile", "left_fillet", "right_profile", "right_fillet"):
            for x, y in c[name]:
                f.write("%s,%.12f,%.12f\n" % (name, x, y))


def tip_arc(Ra, a_from, n=12):
    """Top land of the right half: from the tooth axis (angle 0) to the right tip corner."""
    return [(Ra * math.cos(a_from * k / n), Ra * math.sin(a_from * k / n)) for k in range(n + 1)]


def cycloidal(out):
    m, z = 2.0, 24
    R = m * z / 2
    rho = 0.4 * R  # rolling circle radius (9.6 mm, below R / 2: flanks a little wider than radial at the root)
    Ra, Rf = R + m, R - 1.25 * m
    beta = math.pi / (2 * z)  # half the tooth angle at the pitch circle
    epi = lambda p: rot(((R + rho) * math.cos(p) - rho * math.cos((R + rho) / rho * p),
                         (R + rho) * math.sin(p) - rho * math.sin((R + rho) / rho * p)), -beta)
    hypo = lambda p: rot(((R - rho) * math.cos(p) + rho * math.cos((R - rho) / rho * p),
                          -((R - rho) * math.sin(p) - rho * math.sin((R - rho) / rho * p))), -beta)
    pa = bisect(lambda p: math.hypot(*epi(p)) - Ra, 1e-9, 1.0)
    add = [epi(pa * (1 - k / 40)) for k in range(41)]  # tip to pitch point
    ph = bisect(lambda p: math.hypot(*hypo(p)) - (Rf + 0.05 * m), 1e-9, 1.0)
    ded = [hypo(ph * k / 40) for k in range(1, 41)]
    prof, fil = fillet_arc(add + ded, 0.3 * m, Rf, z)
    tip_angle = math.atan2(add[0][1], add[0][0])
    write_csv(os.path.join(out, "cycloidal.csv"), "cycloidal tooth, m 2, z 24, rolling circles 9.6 mm, fillet 0.6 mm",
              tip_arc(Ra, tip_angle), prof, fil)


def involute_right(m, z, alpha, Ra, r_stop, n=60):
    """Right flank of an involute tooth (no shift), tip to r_stop, tooth centred on +x."""
    R = m * z / 2
    rb = R * math.cos(alpha)
    inv = lambda a: math.tan(a) - a
    half = math.pi / (2 * z) + inv(alpha)  # half tooth angle at the base circle
    pts = []
    r0 = max(r_stop, rb)
    for k in range(n + 1):
        r = Ra + (r0 - Ra) * k / n
        a = math.acos(rb / r)
        th = half - inv(a)
        pts.append((r * math.cos(-th), r * math.sin(-th)))
    return pts


def tip_relief(out):
    m, z, alpha = 3.0, 20, math.radians(20)
    R = m * z / 2
    Ra, Rf = R + m, R - 1.25 * m
    flank = involute_right(m, z, alpha, Ra, R * math.cos(alpha))
    # Relief: inward along the normal, parabolic over the upper 40 % of the flank's length.
    s = [0.0]
    for a, b in zip(flank, flank[1:]):
        s.append(s[-1] + math.dist(a, b))
    L = s[-1]
    rel = []
    for i, p in enumerate(flank):
        d = 0.030 * max(0.0, (0.4 - s[i] / L) / 0.4) ** 2
        a, b = flank[max(i - 1, 0)], flank[min(i + 1, len(flank) - 1)]
        tx, ty = b[0] - a[0], b[1] - a[1]
        n = math.hypot(tx, ty)
        rel.append((p[0] - ty / n * d, p[1] + tx / n * d))  # left of travel (tip to root) is into the tooth
    # Below the base circle the flank goes on radially to meet the fillet.
    last = rel[-1]
    ang = math.atan2(last[1], last[0])
    rad = [((R * math.cos(alpha) - k * 0.02 * m) * math.cos(ang), (R * math.cos(alpha) - k * 0.02 * m) * math.sin(ang))
           for k in range(1, 30) if R * math.cos(alpha) - k * 0.02 * m > Rf + 0.01]
    prof, fil = fillet_arc(rel + rad, 0.3 * m, Rf, z)
    top = tip_arc(Ra, math.atan2(rel[0][1], rel[0][0]))
    top[-1] = rel[0]  # the relieved tip corner (30 um inside the tip circle)
    write_csv(os.path.join(out, "tip_relief.csv"), "involute m 3, z 20, 20 deg, 30 um tip relief, arc fillet 0.9 mm",
              top, prof, fil)


def from_geometry(gq, job_text, tmp):
    job = os.path.join(tmp, "job.toml")
    open(job, "w").write(job_text)
    subprocess.run([gq, "geometry", job, "--teeth", "1", "--samples", "80", "-o", tmp], check=True, capture_output=True)
    c = {}
    for line in open(os.path.join(tmp, "boundary.csv")).read().splitlines()[1:]:
        _tooth, name, _t, x, y = line.split(",")
        c.setdefault(name, []).append((float(x), float(y)))
    return c


RACK = """[gear1]
module = 2.0
teeth = 30
pressure_angle = %s
addendum_coef = 1.0
dedendum_coef = 1.25
fillet_radius_coef = 0.25
facewidth = 20.0
"""


def chamfered(gq, out, tmp):
    c = from_geometry(gq, RACK % "20.0", tmp)
    m = 2.0
    ch = 0.1 * m
    def cut(profile):  # profile from the tip: drop the first ch of its length
        s = 0.0
        for i, (a, b) in enumerate(zip(profile, profile[1:])):
            d = math.dist(a, b)
            if s + d >= ch:
                t = (ch - s) / d
                return [(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))] + profile[i + 1:]
            s += d
    lp, rp = cut(c["left_profile"]), cut(c["right_profile"])
    top = c["top_land"]
    def along(pts, L):  # the point at length L along pts
        s = 0.0
        for a, b in zip(pts, pts[1:]):
            d = math.dist(a, b)
            if s + d >= L:
                t = (L - s) / d
                return (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])), pts.index(b)
            s += d
    p0, i0 = along(top, ch)
    p1, i1 = along(top[::-1], ch)
    inner = [p for p in top[i0:len(top) - i1]]
    c["top_land"] = [lp[0], p0] + inner + [p1, rp[0]]
    c["left_profile"], c["right_profile"] = lp, rp
    write_curves(os.path.join(out, "chamfered.csv"), "the paper's tooth (m 2, z 30) with a 0.2 mm tip chamfer", c)


def asymmetric(gq, out, tmp):
    c = from_geometry(gq, RACK % "[20.0, 32.0]", tmp)
    # The rack-generated asymmetric tooth's rim sides are not symmetric about +y: turn the tooth
    # so that they lie at -+180/z, as a profile CSV has them.
    ang = lambda p: math.atan2(p[0], p[1])
    turn = 0.5 * (ang(c["left_fillet"][-1]) + ang(c["right_fillet"][-1]))
    c = {k: [rot(p, turn) for p in v] for k, v in c.items()}
    write_curves(os.path.join(out, "asymmetric.csv"), "m 2, z 30, 20/32 deg rack-generated involute flanks", c)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gearquad", default="build/gearquad")
    ap.add_argument("--out", default="data/profiles")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    cycloidal(a.out)
    tip_relief(a.out)
    with tempfile.TemporaryDirectory() as tmp:
        chamfered(a.gearquad, a.out, tmp)
    with tempfile.TemporaryDirectory() as tmp:
        asymmetric(a.gearquad, a.out, tmp)


if __name__ == "__main__":
    main()
