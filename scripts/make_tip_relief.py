"""Writes data/pairs/tip_relief.csv: the paper's tooth (data/paper_pair.toml: m 2 mm, z 30,
20 deg, rack addendum 1 m, dedendum 1.25 m, tip fillet 0.25 m, no shift) with tip relief on both
flanks, as points for [gear] profile_csv.

The involute is the one of the paper's pair in closed form (base radius r_b = r cos 20 deg, half
the pitch-circle thickness pi m / 4); the fillets (the rack tip's trochoid) and the tooth's lower
profile end come from `gearquad geometry data/paper_pair.toml`, so the tooth is the paper's below
the relief start. Relief C(L), inward along the profile normal, over the roll length
L = sqrt(r^2 - r_b^2) (the distance along the line of action, ISO 21771's measure):
  linear     C = C_a (L - L_s) / (L_a - L_s)
  parabolic  C = C_a ((L - L_s) / (L_a - L_s))^2          for L_s < L <= L_a (tip), 0 below.
An involute turned by beta is the involute offset by r_b beta along its normal, so the relieved
point at radius r is the involute's point turned by C(L) / r_b towards the tooth axis.
Default start: the diameter of the highest point of single tooth contact (long relief), from the
pair's geometry (both gears alike, centre distance 60 mm): r_s = 30.365 mm, d_Ca = 60.73 mm.
Default C_a = 11 um: about the single pair's elastic approach at 120 N m (the unmodified pair's
FE cycle: 11.2 um in single contact without the 0.5 um initial overlap), so that the entering
pair takes its load from zero.
Usage: python3 scripts/make_tip_relief.py [--gearquad build/gearquad] [--ca 0.011]
       [--shape linear|parabolic] [--start-radius R] [--out data/pairs/tip_relief.csv]"""
import argparse
import math
import os
import subprocess
import tempfile

M, Z, ALPHA, CENTRE = 2.0, 30, math.radians(20.0), 60.0
R = M * Z / 2
RB = R * math.cos(ALPHA)
RA = R + M                     # tip radius (addendum 1 m)
INV = lambda a: math.tan(a) - a


def hpstc_radius():
    """Gear-1 radius of the highest point of single tooth contact for the identical pair."""
    la = math.sqrt(RA * RA - RB * RB)
    start = CENTRE * math.sin(ALPHA) - la     # contact begins at gear 2's tip (distance from T1)
    pb = math.pi * M * math.cos(ALPHA)        # base pitch
    return math.hypot(RB, start + pb)


def paper_tooth(gq, tmp):
    """The paper's tooth 0 from `gearquad geometry`: curves as lists of (x, y)."""
    job = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "paper_pair.toml")
    subprocess.run([gq, "geometry", job, "--gear", "1", "--teeth", "1", "--samples", "200", "-o", tmp],
                   check=True, capture_output=True)
    c = {}
    for line in open(os.path.join(tmp, "boundary.csv")).read().splitlines()[1:]:
        _tooth, name, _t, x, y = line.split(",")
        c.setdefault(name, []).append((float(x), float(y)))
    return c


def relieved_point(r, relief):
    """Right flank (x > 0) at radius r, tooth on +y, turned in by relief(L) / r_b."""
    a = math.acos(min(1.0, RB / r))
    th = math.pi / (2 * Z) + INV(ALPHA) - INV(a) - relief(math.sqrt(max(0.0, r * r - RB * RB))) / RB
    return (r * math.sin(th), r * math.cos(th))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gearquad", default="build/gearquad")
    ap.add_argument("--ca", type=float, default=0.011, help="relief at the tip, mm")
    ap.add_argument("--shape", choices=("linear", "parabolic"), default="linear")
    ap.add_argument("--start-radius", type=float, default=None, help="relief start radius, mm (default: HPSTC)")
    ap.add_argument("--points", type=int, default=400, help="profile points from the tip to the fillet")
    ap.add_argument("--out", default="data/pairs/tip_relief.csv")
    a = ap.parse_args()
    rs = a.start_radius if a.start_radius is not None else hpstc_radius()
    if not (RB < rs < RA):
        raise SystemExit("--start-radius %g must lie between the base radius %.4f and the tip radius %.4f mm" % (rs, RB, RA))
    if not (a.ca >= 0.0 and a.ca < 0.05 * M):
        raise SystemExit("--ca %g mm: give a relief between 0 and 0.05 m (%.3f mm)" % (a.ca, 0.05 * M))
    ls, la = math.sqrt(rs * rs - RB * RB), math.sqrt(RA * RA - RB * RB)
    power = 1 if a.shape == "linear" else 2
    relief = lambda L: a.ca * ((L - ls) / (la - ls)) ** power if L > ls else 0.0
    with tempfile.TemporaryDirectory() as tmp:
        c = paper_tooth(a.gearquad, tmp)
    # The profile's lower end (the form radius where the trochoid fillet begins) is the paper's.
    r_form = math.hypot(*c["right_profile"][-1])
    # Points uniform in the roll length (the relief's variable), one exactly at the relief start.
    lf = math.sqrt(max(0.0, r_form * r_form - RB * RB))
    n_top = max(2, round(a.points * (la - ls) / (la - lf)))
    Ls = [la - (la - ls) * k / n_top for k in range(n_top)] + [ls - (ls - lf) * k / (a.points - n_top) for k in range(a.points - n_top + 1)]
    rp = [relieved_point(math.hypot(RB, L), relief) for L in Ls]
    rp[-1] = c["right_profile"][-1]          # join the paper's fillet exactly
    # The closed form is gearquad's involute: every sample of its right profile lies on it.
    gap = max(math.dist(relieved_point(math.hypot(*p), lambda L: 0.0), p) for p in c["right_profile"])
    if gap > 1e-6:
        raise SystemExit("the closed-form involute misses gearquad's profile by %.2e mm" % gap)
    mirror = lambda pts: [(-x, y) for x, y in pts]
    tip_angle = math.atan2(rp[0][0], rp[0][1])
    n_land = 20
    top = [(RA * math.sin(tip_angle * (2 * k / n_land - 1)), RA * math.cos(tip_angle * (2 * k / n_land - 1))) for k in range(n_land + 1)]
    top[0], top[-1] = mirror([rp[0]])[0], rp[0]
    curves = {"top_land": top, "left_profile": mirror(rp), "left_fillet": mirror(c["right_fillet"]),
              "right_profile": rp, "right_fillet": c["right_fillet"]}
    # The paper's tooth is symmetric: gearquad's left fillet is the mirror of its right one.
    asym = max(math.dist(p, q) for p, q in zip(c["left_fillet"], mirror(c["right_fillet"])))
    if asym > 1e-9:
        raise SystemExit("the paper's fillets are not mirror images (%.2e mm)" % asym)
    note = ("the paper's tooth (m 2, z 30, 20 deg) with %s tip relief C_a = %.1f um from r = %.4f mm (d = %.3f mm, "
            "roll length %.4f of %.4f mm) to the tip; made by scripts/make_tip_relief.py" % (a.shape, 1000 * a.ca, rs, 2 * rs, ls, la))
    with open(a.out, "w") as f:
        f.write("# %s\ncurve,x,y\n" % note)
        for name in ("top_land", "left_profile", "left_fillet", "right_profile", "right_fillet"):
            for x, y in curves[name]:
                f.write("%s,%.12f,%.12f\n" % (name, x, y))
    print(note)


if __name__ == "__main__":
    main()
