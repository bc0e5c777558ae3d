"""Writes data/pairs/cycloidal.csv: a cycloidal spur gear tooth (z = 30, m = 2 mm, pitch radius
30 mm, both rolling circles of radius 7.5 mm = r/4), as points for [gear] profile_csv.
Addendum: epicycloid of the rolling circle outside the pitch circle (convex); dedendum:
hypocycloid of the same circle inside it (concave, as rolling radius < r/2); two such gears mesh
conjugately, the addendum of one against the dedendum of the other: convex-concave contacts.
Tip circle r + m, the dedendum's end at r - m, then a fillet (quadratic Bezier tangent to the
flank and to the root circle r - 1.25 m) that ends on the rim side at pi / z. Pitch-circle tooth
thickness pi m / 2 - 0.02 mm (backlash). Usage: python3 scripts/make_cycloidal_profile.py data/pairs/cycloidal.csv"""
import math
import sys

z, m = 30, 2.0
r, rho = m * z / 2, m * z / 8
ra, rd, rf = r + m, r - m, r - 1.25 * m
phi0 = (math.pi * m / 2 - 0.02) / 2 / r   # half the pitch-circle thickness angle

def epi(t):   # start at (r, 0), polar angle grows with t (towards the tooth axis)
    k = (r + rho) / rho
    return ((r + rho) * math.cos(t) - rho * math.cos(k * t), (r + rho) * math.sin(t) - rho * math.sin(k * t))

def hypo(t):  # t < 0: inwards and away from the tooth axis
    k = (r - rho) / rho
    return ((r - rho) * math.cos(t) + rho * math.cos(k * t), (r - rho) * math.sin(t) - rho * math.sin(k * t))

def to_tooth(p):  # standard frame (pitch point at polar angle 0) -> right flank of the tooth on +y
    R, th = math.hypot(*p), math.atan2(p[1], p[0])
    return (R * math.sin(phi0 - th), R * math.cos(phi0 - th))

def solve_t(f, R, lo, hi):  # parameter where |f(t)| = R, by bisection (|f| monotone on [lo, hi])
    g = lambda t: math.hypot(*f(t)) - R
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if (g(lo) < 0) == (g(mid) < 0): lo = mid
        else: hi = mid
    return 0.5 * (lo + hi)

n = 400  # points per cycloid, 5 um apart along the flank: finer than the contact elements (60 gave the same FE pressures)
ta = solve_t(epi, ra, 0.0, 1.0)
td = solve_t(hypo, rd, -1.0, 0.0)
# Right profile from the tip down: epicycloid tip -> pitch point, then hypocycloid -> r - m.
prof = [to_tooth(epi(ta * (1 - i / n))) for i in range(n)] + [to_tooth(hypo(td * i / n)) for i in range(n + 1)]
# Fillet: quadratic Bezier from the profile's end, tangent to the profile there, to the root
# circle at the rim side (pi / z), tangent to the root circle.
a, b = prof[-1], prof[-2]
da = (a[0] - b[0], a[1] - b[1])
phi_r = math.pi / z
e = (rf * math.sin(phi_r), rf * math.cos(phi_r))
de = (math.cos(phi_r), -math.sin(phi_r))  # along the root circle, towards larger angle
# control point: a + s da = e - u de
det = da[0] * (-de[1]) - da[1] * (-de[0])
s = ((e[0] - a[0]) * (-de[1]) - (e[1] - a[1]) * (-de[0])) / det
c = (a[0] + s * da[0], a[1] + s * da[1])
fil = [((1 - u) ** 2 * a[0] + 2 * u * (1 - u) * c[0] + u * u * e[0], (1 - u) ** 2 * a[1] + 2 * u * (1 - u) * c[1] + u * u * e[1])
       for u in (i / 40 for i in range(41))]
tip_phi = math.atan2(prof[0][0], prof[0][1])
top = [(-ra * math.sin(tip_phi * (1 - 2 * i / 20)), ra * math.cos(tip_phi * (1 - 2 * i / 20))) for i in range(21)]
mirror = lambda pts: [(-x, y) for x, y in pts]
with open(sys.argv[1], "w") as f:
    f.write("# Cycloidal tooth, z = 30, m = 2, rolling circles 7.5 mm: see scripts/make_cycloidal_profile.py\n")
    f.write("curve,x,y\n")
    for name, pts in (("top_land", top), ("left_profile", mirror(prof)), ("left_fillet", mirror(fil)),
                      ("right_profile", prof), ("right_fillet", fil)):
        for x, y in pts:
            f.write("%s,%.12f,%.12f\n" % (name, x, y))
print("tip half-land %.3f mm, tip angle %.3f deg, fillet control point (%.3f, %.3f)" % (ra * tip_phi, math.degrees(tip_phi), *c))
