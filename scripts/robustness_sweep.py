#!/usr/bin/env python3
"""Random-design robustness sweep of gearquad (issue 15): random gear pairs through the whole
`gearquad mesh` (refinement and smoothing on) and, for a share of them, `gearquad model`; every
outcome classified

  valid        exit 0, and the written mesh passes an independent check (this script reads the
               binary .vtu itself: all quads, every node used, each edge in at most two faces with
               opposite directions, the expected number of boundary loops, no inverted element,
               smallest scaled Jacobian at or above the floor, counts equal to report.json)
  legitimate   a clean error of a known kind (pointed tooth, oversized fillet, tip below the
               mate's root, ...) that the independent formulas below confirm for the gear it names
  defect       crash, hang (timeout), std::bad_alloc, exit 0 with a mesh that fails the check, an
               error on a design the formulas call feasible, an error naming the wrong gear, an
               error the formulas do not confirm, or a message of no known kind

The independent formulas (rack tip land, tooth tip thickness, form radius from the rack's
straight flank or, when undercut, from this script's own trochoid, default rim, zero-backlash
centre distance, tip/root clearance, operating pitch circle, path of contact) are written here
from gear theory, not taken from gearquad. Designs closer than a margin to a limit are
"borderline": there either outcome counts as legitimate.

Only the standard library. Design i of seed s is drawn from random.Random(f"{s}:{i}") and is
reproducible alone (--only I). Defects are written under OUT/defects/KIND/ as job files with the
command and the expected outcome in their header; copied into test/robustness/ they become
regression tests (--replay DIR runs every saved job and checks its expected outcome).

  python3 scripts/robustness_sweep.py --gearquad build/gearquad --designs 10000 --jobs 2 --out /tmp/rs
  python3 scripts/robustness_sweep.py --gearquad build/gearquad --designs 250 --seed 1 --check   # ctest's sample
  python3 scripts/robustness_sweep.py --gearquad build/gearquad --replay test/robustness           # regressions
"""
import argparse
import collections
import concurrent.futures
import json
import math
import os
import random
import re
import resource
import shutil
import struct
import subprocess
import sys
import time
from fractions import Fraction

# The scaled-Jacobian floor gearquad states for exit 0 (README, "Robustness"); kept in step with
# Seeding_options::min_scaled_jacobian.
SJ_FLOOR = 0.05
# An element whose shortest edge is below this fraction of its longest is degenerate, whatever its
# angles (a sliver of two nearly coincident node pairs has right angles).
DEGENERATE = 1e-3
# Designs within this margin (x module) of a formula's limit are borderline.
MARGIN = 0.01

# ----------------------------------------------------------------------------------------------
# Designs


def draw_design(seed, i, small_pinion=False):
    """One random pair: both gears cut by racks of the same module and pressure angles (so that
    their base pitches match), centre distance at zero backlash from the shifts. small_pinion
    (--small-pinions): one gear of the pair is a strongly undercut small pinion, z 6-10 with a
    shift of -0.6..0, at least half of them with asymmetric pressure angles (the patch layout's hard cases);
    the rest of the design is drawn as usual, so design i differs from the plain sweep's."""
    r = random.Random(f"{seed}:{i}" + (":small" if small_pinion else ""))
    m = round(math.exp(r.uniform(math.log(0.5), math.log(10.0))), 3)
    if r.random() < 0.3:
        al, ar = round(r.uniform(12, 35), 2), round(r.uniform(12, 35), 2)
    else:
        al = ar = round(r.uniform(12, 35), 2)
    shared_rack = r.random() < 0.6
    rack = None
    gears = []
    for g in range(2):
        if r.random() < 0.4:
            z = r.randint(6, 30)
        else:
            z = int(round(math.exp(r.uniform(math.log(6), math.log(200)))))
        if rack is None or not shared_rack:
            rho_l = round(r.uniform(0.05, 0.45), 3)
            rho_r = rho_l if r.random() < 0.7 else round(r.uniform(0.05, 0.45), 3)
            rack = {"dedendum": round(r.uniform(1.1, 1.6), 3), "rho": [rho_l, rho_r]}
        gears.append({
            "m": m, "z": z, "alpha": [al, ar], "rho": list(rack["rho"]), "ha": round(r.uniform(0.8, 1.4), 3),
            "hf": rack["dedendum"], "x": round(r.uniform(-0.6, 1.0), 3),
            "thinning": 0.0 if r.random() < 0.5 else round(r.uniform(0.0, 0.04) * m, 4),
        })
    if small_pinion:
        P = gears[r.randrange(2)]
        P["z"], P["x"] = r.randint(6, 10), round(r.uniform(-0.6, 0.0), 3)
        if r.random() < 0.5:
            a = [round(r.uniform(12, 35), 2), round(r.uniform(12, 35), 2)]
            for G in gears:
                G["alpha"] = list(a)
    teeth_choice = r.random()
    nseg = r.randint(1, 6)
    d = {
        "seed": seed, "index": i, "gears": gears, "nseg": nseg,
        "section_teeth": r.randint(1, 5),
        "full": [teeth_choice < 0.12 and (gears[g]["z"] * nseg * nseg <= 200 * 9) for g in range(2)],
        "paper_counts": r.random() < 0.4,
        "refine": r.random() < 0.85,
        "smooth": r.random() < 0.85,
        "slide": r.random() < 0.3,
        "model": r.random() < 0.12,
    }
    if small_pinion:
        d["small_pinion"] = True
    d["centre_distance"] = zero_backlash_centre_distance(gears[0], gears[1])
    return d


def fmt(v):
    return repr(float(v)) if isinstance(v, float) else str(v)


def job_toml(d):
    """The design as a gearquad job file."""
    out = []
    for g, G in enumerate(d["gears"]):
        a = G["alpha"]
        rho = G["rho"]
        out += [f"[gear{g + 1}]", f"module = {fmt(G['m'])}", f"teeth = {G['z']}",
                f"pressure_angle = {fmt(a[0])}" if a[0] == a[1] else f"pressure_angle = [{fmt(a[0])}, {fmt(a[1])}]",
                f"addendum_coef = {fmt(G['ha'])}", f"dedendum_coef = {fmt(G['hf'])}",
                f"fillet_radius_coef = {fmt(rho[0])}" if rho[0] == rho[1] else f"fillet_radius_coef = [{fmt(rho[0])}, {fmt(rho[1])}]",
                f"profile_shift = {fmt(G['x'])}", f"thinning = {fmt(G['thinning'])}", "facewidth = 20.0", ""]
    m = d["gears"][0]["m"]
    out += ["[section]", f"teeth = {d['section_teeth']}", "",
            "[pair]", f"centre_distance = {d['centre_distance']!r}", "torque = " + fmt(round(20.0 * m * m, 3)), "",
            "[material]", "youngs_modulus = 210000.0", "poisson_ratio = 0.3", "",
            "[mesh]", f"nseg = {d['nseg']}"]
    if d["paper_counts"]:
        out.append("counts_per_nseg = { II = 2, III = 2, IV = 6, V = 1 }")
    out.append("")
    if d["refine"]:
        # Table 3 of the paper (m = 2 mm), scaled with the module.
        s = m / 2.0
        out += ["[refinement]", 'contact = "pitch_point"', ""]
        for name, base, off, rad, lev in (("RA1", "Q", 0.0, 0.5, 3), ("RA2", "Q", 0.0, 0.9, 2), ("RA3", "T", 0.2, 0.5, 3),
                                          ("RA4", "T", 0.2, 1.0, 2), ("RA5", "C", 0.2, 0.5, 3), ("RA6", "C", 0.2, 1.0, 2)):
            out += ["[[refinement.area]]", f'name = "{name}"', f'base = "{base}"', f"offset = {off * s!r}",
                    f"radius = {rad * s!r}", f"level = {lev}", ""]
    if d["smooth"]:
        out += ["[smoothing]", "sweeps = 10", 'boundary = "slide"' if d["slide"] else 'boundary = "fixed"', ""]
    out += ["[model]", "penalty = 1e8", "overlap = 5e-4", ""]
    return "\n".join(out)


# ----------------------------------------------------------------------------------------------
# Independent formulas (gear theory, not gearquad's code)


def inv(a):
    return math.tan(a) - a


def flank_half_angle(G, f, r):
    """Half tooth angle of flank f (0 left, 1 right) at radius r >= base radius, from the tooth
    axis: the rack-generated involute with shift x and thinning."""
    m, z = G["m"], G["z"]
    al = math.radians(G["alpha"][f])
    rp = m * z / 2.0
    rb = rp * math.cos(al)
    x_pitch = math.pi * m / 4.0 + G["x"] * m * math.tan(al) - G["thinning"] / 2.0
    return x_pitch / rp + inv(al) - inv(math.acos(min(1.0, rb / r)))


def radii(G):
    m, z = G["m"], G["z"]
    rp = m * z / 2.0
    return rp, rp + (G["ha"] + G["x"]) * m, rp + (G["x"] - G["hf"]) * m


def trochoid_walk(G, f):
    """Flank f's fillet generated by the rack's tip circle (this script's own envelope), from
    the root up: yields (radius, angle from the tooth axis, base radius) of its points below the
    tip circle."""
    m = G["m"]
    al = math.radians(G["alpha"][f])
    rho = G["rho"][f] * m
    hf = G["hf"] * m
    rp, ra, rf = radii(G)
    rb = rp * math.cos(al)
    cx = math.pi * m / 4.0 - G["thinning"] / 2.0 + (hf - rho) * math.tan(al) + rho / math.cos(al)
    cy = rf + rho
    phi0 = cx / rp
    n = 30000
    for k in range(n + 1):
        phi = phi0 + k * 3.0 / n
        # Rack translated by rp (phi0 - phi) from where it cuts the root; gear turned by phi.
        Cx, Cy = cx - rp * phi, cy
        dx, dy = Cx, Cy - rp
        L = math.hypot(dx, dy)
        if L == 0:
            continue
        Px, Py = Cx + rho * dx / L, Cy + rho * dy / L
        c, s = math.cos(-phi), math.sin(-phi)
        gx, gy = c * Px - s * Py, s * Px + c * Py
        rr = math.hypot(gx, gy)
        if rr > ra:
            return
        yield rr, math.atan2(gx, gy), rb


def trochoid_form_radius(G, f):
    """Radius where the fillet generated by the rack's tip circle (this script's own envelope)
    meets flank f's involute, for undercut teeth; None when it never does below the tip."""
    prev = None
    for rr, beta, rb in trochoid_walk(G, f):
        if rr > rb:
            # The tooth's boundary leaves the trochoid where the trochoid comes out of the
            # involute (inside: diff < 0) onto the space's side.
            diff = beta - flank_half_angle(G, f, rr)
            if prev is None and diff > 0:
                return rb  # the trochoid crosses the base circle outside the involute, which starts there
            if prev is not None and prev[1] <= 0 < diff:
                r0, d0 = prev
                return r0 + (rr - r0) * d0 / (d0 - diff)
            prev = (rr, diff)
    return None


# A tooth whose undercut fillets leave a neck narrower than this (x module) may be refused as
# pinched (the decomposition's patches below the fillets need room); meshing it is valid too.
PINCH = 0.15


def trochoid_neck(G, f):
    """Smallest half-width from the tooth axis of flank f's fillet (this script's own envelope of
    the rack's tip circle, from the root up to where it meets the involute; negative where the
    fillet passes beyond the axis)."""
    prev = None
    best = math.inf
    for rr, beta, rb in trochoid_walk(G, f):
        if rr > rb:
            diff = beta - flank_half_angle(G, f, rr)
            if (prev is None and diff > 0) or (prev is not None and prev <= 0 < diff):
                break
            prev = diff
        best = min(best, rr * math.sin(beta))
    return best


def pinched(G):
    """A neck below PINCH, or a fillet reaching the tooth axis (gearquad refuses a half-width <= 0:
    its inner curves lie on the axis); within MARGIN of the axis either outcome is legitimate."""
    left, right = trochoid_neck(G, 0), trochoid_neck(G, 1)
    return left + right < PINCH * G["m"] or min(left, right) < MARGIN * G["m"]


def gear_limits(G):
    """The gear's limits as (kind, margin in modules): a negative margin means the gear cannot be
    made. Also the form radii of both flanks."""
    m, z = G["m"], G["z"]
    rp, ra, rf = radii(G)
    hf = G["hf"] * m
    lim = [("root_radius", rf / m)]
    sharp = math.pi * m / 2.0 + G["thinning"]
    k = []
    for f in range(2):
        al = math.radians(G["alpha"][f])
        sharp -= hf * math.tan(al)
        k.append(G["rho"][f] * m * (1 - math.sin(al)) / math.cos(al))
    lim.append(("rack_pointed", sharp / m))
    lim.append(("oversized_fillet", min(sharp - k[0] - k[1], sharp) / m if sharp > 0 else 1.0))
    if rf <= 0:
        return lim, [0.0, 0.0]
    form = []
    for f in range(2):
        al = math.radians(G["alpha"][f])
        rho = G["rho"][f] * m
        rb = rp * math.cos(al)
        hs = hf - G["x"] * m - rho * (1 - math.sin(al))  # straight flank's lowest point below the rolling line
        u = rp * math.sin(al) - hs / math.sin(al)
        if u >= 0:
            form.append(math.sqrt(rb * rb + u * u))
        else:
            rF = trochoid_form_radius(G, f)
            form.append(rF if rF is not None else ra * 2)
    lim.append(("no_involute", min(ra - form[0], ra - form[1]) / m))
    s_a = ra * (flank_half_angle(G, 0, ra) + flank_half_angle(G, 1, ra)) if ra > rp * math.cos(math.radians(max(G["alpha"]))) else 1.0
    lim.append(("pointed_tooth", s_a / m))
    # The rim must be at least 0.5 m thick (min_rim_thickness_coef's default).
    lim.append(("rim", (rf - default_rim_radius(G) - 0.5 * m) / m))
    return lim, form


def default_rim_radius(G):
    """gearquad's documented default rim radius (README, Job files): the root radius minus the
    tooth height, at least a quarter of the root radius."""
    rp, ra, rf = radii(G)
    return max(rf - (ra - rf), 0.25 * rf)


def thickness(G, r):
    return r * (flank_half_angle(G, 0, r) + flank_half_angle(G, 1, r))


def zero_backlash_centre_distance(G1, G2):
    """Centre distance at which the teeth (without their thinning) fit with zero backlash: the
    thicknesses on the operating pitch circles add up to the operating pitch."""
    z1, z2 = G1["z"], G2["z"]
    g1 = dict(G1, thinning=0.0)
    g2 = dict(G2, thinning=0.0)
    rb = max((G1["m"] * z1 / 2 + G2["m"] * z2 / 2) * math.cos(math.radians(a)) for a in G1["alpha"])

    def gap(a):
        r1, r2 = a * z1 / (z1 + z2), a * z2 / (z1 + z2)
        return thickness(g1, r1) + thickness(g2, r2) - 2 * math.pi * r1 / z1

    lo, hi = rb * (1 + 1e-9), rb * 3.0
    if gap(lo) <= 0:
        return round(G1["m"] * (z1 + z2) / 2.0, 9)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        (lo, hi) = (mid, hi) if gap(mid) > 0 else (lo, mid)
    return float(f"{hi * (1 + 1e-9):.12g}")


def pair_limits(d, forms):
    """The pair's limits (kind, margin in modules, gear at fault) at the design's centre distance."""
    G1, G2 = d["gears"]
    a = d["centre_distance"]
    m = G1["m"]
    out = []
    _, ra1, rf1 = radii(G1)
    _, ra2, rf2 = radii(G2)
    out.append(("tip_below_mate_root", (a - ra1 - rf2) / m, 1))
    out.append(("tip_below_mate_root", (a - ra2 - rf1) / m, 2))
    z1, z2 = G1["z"], G2["z"]
    r1w, r2w = a * z1 / (z1 + z2), a * z2 / (z1 + z2)
    # The refinement's contact is at the pitch point: it must lie on both right profiles.
    out.append(("pitch_off_profile", min(r1w - forms[0][1], ra1 - r1w) / m, 1))
    # (On gear 2 the pitch point may lie off the profile: the contact is then elsewhere.)
    return out


# ----------------------------------------------------------------------------------------------
# Independent validity check of a written .vtu (binary appended raw or ASCII)


def read_vtu(path):
    data = open(path, "rb").read()
    head_end = data.find(b"<AppendedData")
    head = data[: head_end if head_end >= 0 else len(data)].decode("latin-1")
    arrays = {}
    npts = int(re.search(r'NumberOfPoints="(\d+)"', head).group(1))
    ncells = int(re.search(r'NumberOfCells="(\d+)"', head).group(1))
    base = None
    if head_end >= 0:
        base = data.index(b"_", head_end) + 1
    codes = {"Float64": "d", "Int64": "q", "UInt8": "B", "Int32": "i", "UInt64": "Q"}
    for m in re.finditer(r"<DataArray([^>]*?)(/?)>", head):
        attrs = dict(re.findall(r'(\w+)="([^"]*)"', m.group(1)))
        name = attrs.get("Name", "Points")
        if attrs.get("format") == "appended":
            off = base + int(attrs["offset"])
            nbytes = struct.unpack_from("<Q", data, off)[0]
            code = codes[attrs["type"]]
            count = nbytes // struct.calcsize(code)
            arrays[name] = struct.unpack_from("<%d%s" % (count, code), data, off + 8)
        else:
            body = head[m.end(): head.index("</DataArray>", m.end())]
            conv = float if attrs["type"].startswith("Float") else int
            arrays[name] = tuple(conv(t) for t in body.split())
    return npts, ncells, arrays


def corner_cross(q, c):
    (x0, y0), (x1, y1), (x3, y3) = q[c], q[(c + 1) % 4], q[(c + 3) % 4]
    ax, ay, bx, by = x1 - x0, y1 - y0, x3 - x0, y3 - y0
    cr = ax * by - ay * bx
    scale = (abs(ax) + abs(ay)) * (abs(bx) + abs(by))
    if abs(cr) <= 1e-12 * scale:  # decide the sign exactly
        X0, Y0 = Fraction(x0), Fraction(y0)
        ex = (Fraction(x1) - X0) * (Fraction(y3) - Y0) - (Fraction(y1) - Y0) * (Fraction(x3) - X0)
        return float(ex), (math.hypot(ax, ay) * math.hypot(bx, by))
    return cr, math.hypot(ax, ay) * math.hypot(bx, by)


def check_vtu(path, loops_expected, report=None):
    """Returns (problem or None, facts)."""
    try:
        npts, ncells, A = read_vtu(path)
    except Exception as e:  # noqa: BLE001 - any failure to read is a finding
        return f"unreadable .vtu ({type(e).__name__}: {e})", {}
    P, conn, offs, types = A.get("Points"), A.get("connectivity"), A.get("offsets"), A.get("types")
    if P is None or conn is None or offs is None or types is None:
        return "a .vtu array is missing", {}
    if len(P) != 3 * npts or len(types) != ncells or len(offs) != ncells:
        return "array sizes do not match NumberOfPoints/NumberOfCells", {}
    if any(t != 9 for t in types) or any(offs[k] != 4 * (k + 1) for k in range(ncells)) or len(conn) != 4 * ncells:
        return "not every cell is a quad", {}
    if not all(math.isfinite(v) for v in P):
        return "a point coordinate is not finite", {}
    used = bytearray(npts)
    edges = {}
    inverted = 0
    sj_min = math.inf
    worst = None
    for k in range(ncells):
        ids = conn[4 * k: 4 * k + 4]
        if min(ids) < 0 or max(ids) >= npts or len(set(ids)) != 4:
            return f"cell {k} has bad or repeated node ids", {}
        q = [(P[3 * v], P[3 * v + 1]) for v in ids]
        lens = [math.hypot(q[(c + 1) % 4][0] - q[c][0], q[(c + 1) % 4][1] - q[c][1]) for c in range(4)]
        if not min(lens) > DEGENERATE * max(lens):
            return f"cell {k} is degenerate (edges {min(lens):.3g} and {max(lens):.3g} mm)", {}
        for c in range(4):
            used[ids[c]] = 1
            cr, ll = corner_cross(q, c)
            if cr <= 0:
                inverted += 1
                break
            sj = cr / ll
            if sj < sj_min:
                sj_min, worst = sj, k
            a, b = ids[c], ids[(c + 1) % 4]
            key = (a, b) if a < b else (b, a)
            e = edges.get(key)
            if e is None:
                edges[key] = 1 if a < b else -1
            elif e in (1, -1) and e != (1 if a < b else -1):
                edges[key] = 0  # interior edge, the two faces run it in opposite directions
            else:
                return f"edge {key} is shared by faces of the same direction or by more than two faces", {}
    facts = {"elements": ncells, "nodes": npts, "sj_min": sj_min, "worst_cell": worst}
    if inverted:
        return f"{inverted} inverted elements", facts
    if not all(used):
        return "a node is used by no element", facts
    # Boundary loops from the border edges (each border vertex: one in, one out).
    nxt = {}
    for (a, b), e in edges.items():
        if e == 0:
            continue
        s, t = (a, b) if e == 1 else (b, a)
        if s in nxt:
            return "a boundary vertex is pinched (two border edges leave it)", facts
        nxt[s] = t
    loops, seen = 0, set()
    for s in nxt:
        if s in seen:
            continue
        loops += 1
        v = s
        while v not in seen:
            seen.add(v)
            v = nxt.get(v)
            if v is None:
                return "the boundary is not closed", facts
    facts["boundary_loops"] = loops
    if loops != loops_expected:
        return f"{loops} boundary loops (expected {loops_expected}: a crack or hanging node)", facts
    if report is not None:
        rm = report.get("mesh", {})
        if rm.get("elements") != ncells or rm.get("nodes") != npts:
            return "report.json's counts differ from the .vtu's", facts
    if sj_min < SJ_FLOOR:
        return f"scaled Jacobian {sj_min:.3g} below the floor {SJ_FLOOR} (cell {worst})", facts
    return None, facts


def check_deck_surfaces(deck):
    """None, or what is wrong with the deck's contact pairs: each *CONTACT PAIR names two surfaces
    defined by *SURFACE with at least one face (a missing one fails in ccx, 'surface not defined')."""
    faces, name, pairs, lines = {}, None, [], deck.splitlines()
    for i, line in enumerate(lines):
        up = line.upper()
        if up.startswith("*SURFACE,"):
            m = re.search(r"NAME=([^,\s]+)", line, re.I)
            name = m.group(1).upper() if m else None
            if name:
                faces.setdefault(name, 0)
            continue
        if up.startswith("*CONTACT PAIR") and i + 1 < len(lines):
            pairs.append([x.strip().upper() for x in lines[i + 1].split(",")])
        if line.startswith("*"):
            name = None
        elif name and line.strip():
            faces[name] += 1
    if not pairs:
        return "model.inp has no *CONTACT PAIR"
    for p in pairs:
        for surf in p[:2]:
            if faces.get(surf, 0) == 0:
                return f"model.inp: *CONTACT PAIR {', '.join(p[:2])}: surface {surf} is " + ("empty" if surf in faces else "not defined")
    return None


# ----------------------------------------------------------------------------------------------
# Running and classifying

# Error kinds by message; the first that matches.
KINDS = [
    ("rack_pointed", r"the rack tooth is pointed"),
    ("oversized_fillet", r"fillet_radius_coef \(\w+ flank\) = \S+ is too large|fillet_radius_coef exceeds dedendum_coef"),
    ("rack_tip_narrow", r"rack tooth tip is too narrow"),
    ("pointed_tooth", r"pointed tooth"),
    ("no_involute", r"no involute is left|does not meet the involute below the tip"),
    ("root_radius", r"root radius .* is not positive"),
    ("rim", r"the default rim is .* thick|rim_inner_radius = \S+ mm leaves a rim"),
    ("tip_below_mate_root", r"reaches below the (other's )?root circle"),
    ("tips_do_not_reach", r"tip circles .*do not"),
    ("pitch_off_profile", r"operating pitch circle .*misses"),
    ("no_contact", r"never meet|no flank pair meshes|no contact|no tooth pair touches"),
    ("section_misses_contact", r"section of .* does not hold tooth"),
    ("coast_interference", r"coast \(left\) flanks interfere"),
    ("size_limit", r"more than the limit of"),
    ("self_intersection", r"tooth boundary intersects itself"),
    ("refinement_below_floor", r"below the shape floor.*the refinement or smoothing made it"),
    ("below_floor", r"below the shape floor"),
    ("pinched_tooth", r"the tooth is pinched"),
    ("decomposition", r"decomposition|patch \w folds|patch \w of tooth|rim is too thin"),
    ("refinement_inverts", r"the mesh is invalid: \d+ inverted|the mesh of gear \d is invalid \(\d+ inverted"),
    ("quality_floor", r"scaled Jacobian"),
]
CHECKED = {"rack_pointed", "oversized_fillet", "pointed_tooth", "no_involute", "root_radius", "rim",
           "tip_below_mate_root", "pitch_off_profile"}
# Kinds that name a real impossibility but that the formulas here do not decide (coast
# interference: the pair analysis' exact zero-backlash distance, which the message gives).
UNCHECKED_LEGIT = {"rack_tip_narrow", "size_limit", "no_contact", "self_intersection", "section_misses_contact",
                   "coast_interference"}


def kind_of(msg):
    for k, rx in KINDS:
        if re.search(rx, msg):
            return k
    return None


def limit_run(mem_gb):
    def f():
        b = int(mem_gb * 2 ** 30)
        resource.setrlimit(resource.RLIMIT_AS, (b, b))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    return f


def run(cmd, timeout, mem_gb):
    t0 = time.time()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, preexec_fn=limit_run(mem_gb),
                           env=dict(os.environ, GEARQUAD_NO_HUGEPAGES="1"))
        return p.returncode, p.stdout, p.stderr, time.time() - t0
    except subprocess.TimeoutExpired:
        return None, "", "", time.time() - t0


def error_text(stderr):
    for line in stderr.splitlines():
        if line.startswith("gearquad: error:"):
            return line[len("gearquad: error:"):].strip()
    return None


def expectations(d):
    """Per gear: (infeasible kinds with margin < -MARGIN, borderline kinds); computed once per design."""
    key = json.dumps(d, sort_keys=True)
    if key not in _EXPECTED:
        _EXPECTED[key] = _expectations(d)
    return _EXPECTED[key]


_EXPECTED = {}


def _expectations(d):
    bad, border, forms = [], [], []
    for G in d["gears"]:
        lim, form = gear_limits(G)
        forms.append(form)
        bad.append({k for k, v in lim if v < -MARGIN})
        border.append({k for k, v in lim if abs(v) <= MARGIN})
    pbad, pborder = [set(), set()], [set(), set()]
    if not bad[0] and not bad[1]:
        for k, v, g in pair_limits(d, forms):
            if v < -MARGIN:
                pbad[g - 1].add(k)
            elif abs(v) <= MARGIN:
                pborder[g - 1].add(k)
    return bad, border, pbad, pborder


def gear_named(msg, g):
    """Which gear an error message is about: 'gear N' or a description with the gear's z."""
    m = re.match(r"(?:.*?: )?gear ?(\d)[:.]", msg)
    if m:
        return int(m.group(1))
    m = re.search(r"\(gear m = [\d.e+-]+ mm, z = (\d+),", msg)
    return ("z", int(m.group(1))) if m else None


def classify_error(d, g, cmd_kind, msg):
    """(class, kind, note) for a clean error of gear g's run."""
    kind = kind_of(msg)
    if kind is None:
        return "defect", "unknown_message", msg
    bad, border, pbad, pborder = expectations(d)
    gear_kinds = {1: bad[0] | pbad[0], 2: bad[1] | pbad[1]}
    gear_border = {1: border[0] | pborder[0], 2: border[1] | pborder[1]}
    named = gear_named(msg, g)
    if kind in CHECKED:
        at_fault = [h for h in (1, 2) if kind in gear_kinds[h] or kind in gear_border[h]]
        if not at_fault:
            return "defect", "unconfirmed_" + kind, msg
        if kind in ("tip_below_mate_root", "pitch_off_profile"):
            return "legitimate", kind, ""
        # A geometry error must name the gear at fault.
        zs = {h: d["gears"][h - 1]["z"] for h in at_fault}
        ok = named in at_fault or (isinstance(named, tuple) and named[1] in zs.values())
        if not ok:
            return "defect", "wrong_gear", msg
        return "legitimate", kind, ""
    if kind == "pinched_tooth":
        # Confirmed by this script's own neck of the gear the run meshes (either gear for a pair).
        gears = [g] if g in (1, 2) else [1, 2]
        if any(pinched(d["gears"][h - 1]) for h in gears):
            return "legitimate", kind, ""
        return "defect", "unconfirmed_pinched_tooth", msg
    if kind in UNCHECKED_LEGIT:
        return "legitimate", kind, ""
    # Everything else (decomposition, refinement, quality) means the tool could not mesh a gear
    # it should: a defect unless the formulas say the design is infeasible anyway.
    if any(gear_kinds.values()) and kind not in ("refinement_inverts", "quality_floor", "decomposition"):
        return "legitimate", kind, ""
    if any(gear_kinds.values()):
        # Infeasible by the formulas but refused for another reason: the message is the wrong one.
        return "defect", "wrong_reason_" + kind, msg
    return "defect", kind, msg


def run_design(args, d, g, command, work, cli=None):
    """Runs one command for gear g (or the pair for 'model'), with the design's command line or
    `cli` (a saved reproducer's); returns an outcome dict."""
    os.makedirs(work, exist_ok=True)
    job = os.path.join(work, "job.toml")
    with open(job, "w") as f:
        f.write(job_toml(d))
    out = os.path.join(work, "out")
    shutil.rmtree(out, ignore_errors=True)
    cli = cli or cli_args(d, g, command)
    cmd = [args.gearquad] + cli[:1] + [job, "-o", out, "--quiet"] + cli[1:]
    rc, so, se, secs = run(cmd, args.timeout, args.mem_gb)
    res = {"design": d["index"], "seed": d["seed"], "gear": g, "command": command, "cli": cli, "seconds": round(secs, 2)}
    if rc is None:
        return dict(res, cls="defect", kind="hang", note=f"timeout {args.timeout} s")
    if "bad_alloc" in se or "out of memory" in se.lower():
        return dict(res, cls="defect", kind="bad_alloc", note=se.strip()[-300:])
    if rc < 0:
        return dict(res, cls="defect", kind="crash", note=f"signal {-rc}: {se.strip()[-300:]}")
    if rc != 0:
        msg = error_text(se)
        if rc != 1 or msg is None:
            return dict(res, cls="defect", kind="bad_exit", note=f"exit {rc}: {se.strip()[-300:]}")
        if "internal" in msg or "std::" in msg or re.search(r"\bsto[dli]\b", msg):
            return dict(res, cls="defect", kind="vague_message", note=msg)
        cls, kind, note = classify_error(d, g, command, msg)
        if kind == "refinement_inverts":
            # Confirm: the same run without refinement must be valid.
            rc2, _, se2, _ = run(cmd + ["--no-refine"], args.timeout, args.mem_gb)
            if rc2 != 0:
                kind = "inverted_without_refinement"
        return dict(res, cls=cls, kind=kind, note=note if cls == "defect" else msg)
    # Exit 0: the meshes must pass the independent check, and the formulas must not call the
    # design infeasible.
    files = ["mesh.vtu"] if command == "mesh" else ["mesh_gear1.vtu", "mesh_gear2.vtu"]
    gears = [g] if command == "mesh" else [1, 2]
    try:
        report = json.load(open(os.path.join(out, "report.json")))
    except Exception:  # noqa: BLE001
        return dict(res, cls="defect", kind="bad_mesh", note="report.json missing or unreadable")
    sj = math.inf
    elements = 0
    for name, h in zip(files, gears):
        full = d["full"][h - 1] if command == "mesh" else d["section_teeth"] >= d["gears"][h - 1]["z"]
        loops = 2 if full else 1
        prob, facts = check_vtu(os.path.join(out, name), loops, report if command == "mesh" else None)
        if prob:
            kind = "below_floor" if "below the floor" in prob else "bad_mesh"
            return dict(res, cls="defect", kind=kind, note=f"{name}: {prob}")
        sj = min(sj, facts["sj_min"])
        elements += facts["elements"]
    if command == "model":
        with open(os.path.join(out, "model.inp"), "rb") as f:
            deck = f.read()
        if re.search(rb"(?i)\b(nan|inf)\b", deck):
            return dict(res, cls="defect", kind="bad_mesh", note="model.inp holds nan/inf")
        prob = check_deck_surfaces(deck.decode("ascii", "replace"))
        if prob:
            return dict(res, cls="defect", kind="bad_deck", note=prob)
    # Both teeth and the pair's contact at the pitch point are made for every run of a pair job.
    bad, _, pbad, _ = expectations(d)
    relevant = bad[0] | bad[1] | pbad[0] | pbad[1]
    if relevant:
        return dict(res, cls="defect", kind="accepted_infeasible", note=",".join(sorted(relevant)),
                    sj_min=sj, elements=elements)
    extra = {}
    if command == "mesh":
        per_tooth = report["base_mesh"]["elements"] / report["teeth"]
        extra = {"base_per_tooth": per_tooth, "oddy_max": report["quality"]["oddy_max"],
                 "divisions": [report["divisions"][f"n{c}"] for c in range(1, 24)]}
    return dict(res, cls="valid", kind="valid", note="", sj_min=round(sj, 4), elements=elements, **extra)


def cli_args(d, g, command):
    if command == "model":
        return ["model"]
    a = ["mesh", "--gear", str(g), "--formats", "vtu"]
    if d["full"][g - 1]:
        a += ["--teeth", str(d["gears"][g - 1]["z"])]
    return a


def runs_of(d):
    r = [(1, "mesh"), (2, "mesh")]
    if d["model"]:
        r.append((0, "model"))
    return r


def one(args, d, g, command):
    work = os.path.join(args.out, "work", f"{d['index']}_{g}_{command}")
    res = run_design(args, d, g, command, work)
    if res["cls"] == "defect":
        save_defect(args, d, res)
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return res


def save_defect(args, d, res):
    folder = os.path.join(args.out, "defects", res["kind"])
    os.makedirs(folder, exist_ok=True)
    name = f"s{d['seed']}_d{d['index']}_{res['command']}{res['gear'] or ''}.toml"
    with open(os.path.join(folder, name), "w") as f:
        f.write(reproducer_header(d, res, "defect " + res["kind"]) + job_toml(d))


def reproducer_header(d, res, expect):
    small = " --small-pinions" if d.get("small_pinion") else ""
    return (f"# robustness reproducer: scripts/robustness_sweep.py --seed {d['seed']} --only {d['index']}{small}\n"
            f"# run: {' '.join(res['cli'])}\n# expect: {expect}\n# found: {res['kind']}: {res.get('note', '')[:300]}\n"
            f"# design: {json.dumps(d, sort_keys=True)}\n\n")


# ----------------------------------------------------------------------------------------------
# Replay of saved reproducers (the regression tests)


def replay(args):
    files = sorted(f for f in os.listdir(args.replay) if f.endswith(".toml"))
    failed = 0
    for name in files:
        path = os.path.join(args.replay, name)
        text = open(path).read()
        run_line = re.search(r"^# run: (.*)$", text, re.M).group(1).split()
        expect = re.search(r"^# expect: (.*)$", text, re.M).group(1).strip()
        design = json.loads(re.search(r"^# design: (.*)$", text, re.M).group(1))
        g = int(run_line[run_line.index("--gear") + 1]) if "--gear" in run_line else 0
        work = os.path.join(args.out, "replay", name[:-5])
        res = run_design(args, design, g, run_line[0], work, run_line)
        got = "valid" if res["cls"] == "valid" else f"{'error' if res['cls'] == 'legitimate' else 'defect'} {res['kind']}"
        ok = got == expect
        failed += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {name}: expected {expect}, got {got}" + ("" if ok else f" ({res.get('note', '')[:200]})"))
    print(f"{len(files) - failed} of {len(files)} reproducers as expected")
    return 1 if failed else 0


# ----------------------------------------------------------------------------------------------


def table(results, designs, seconds, jobs, seed=None, first=0):
    """The README's table: designs, runs, valid, legitimate errors and defects by kind, run time."""
    c = collections.Counter((r["cls"], r["kind"]) for r in results)
    runs = len(results)
    valid = sum(v for (cl, _), v in c.items() if cl == "valid")
    drawn = f" (seed {seed}, designs {first}-{first + designs - 1})" if seed is not None else ""
    lines = ["| | count |", "|---|---|", f"| designs{drawn} | {designs} |", f"| runs (both gears; `model` on a share) | {runs} |",
             f"| valid | {valid} |"]
    for cl, title in (("legitimate", "legitimate error"), ("defect", "defect")):
        kinds = sorted(((k, v) for (x, k), v in c.items() if x == cl), key=lambda kv: -kv[1])
        total = sum(v for _, v in kinds)
        lines.append(f"| {title}s | {total} |")
        for k, v in kinds:
            lines.append(f"| &nbsp;&nbsp;{title}: {k} | {v} |")
    lines.append(f"| run time | {seconds:.0f} s wall on {jobs} job{'s' if jobs != 1 else ''} |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gearquad", required=True)
    ap.add_argument("--designs", type=int, default=250)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--first", type=int, default=0, help="index of the first design")
    ap.add_argument("--only", type=int, help="run design I alone and keep its files")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--mem-gb", type=float, default=3.0)
    ap.add_argument("--out", default="/tmp/robustness_sweep")
    ap.add_argument("--keep", action="store_true", help="keep every run's files")
    ap.add_argument("--replay", help="run the saved reproducers in this folder and check their expected outcomes")
    ap.add_argument("--check", action="store_true", help="exit 1 when a defect is found")
    ap.add_argument("--allow", default="", help="defect kinds that do not fail --check (comma-separated)")
    ap.add_argument("--small-pinions", action="store_true", help="one gear of each pair z 6-10, shift -0.6..0, at least half asymmetric")
    ap.add_argument("--table", help="write the summary table (markdown) here")
    args = ap.parse_args()
    if not (1 <= args.jobs <= 64):
        sys.exit("--jobs: use 1 to 64")
    args.gearquad = os.path.abspath(args.gearquad)
    os.makedirs(args.out, exist_ok=True)
    if args.replay:
        sys.exit(replay(args))
    if args.only is not None:
        args.keep = True
        d = draw_design(args.seed, args.only, args.small_pinions)
        print(json.dumps(d, indent=1))
        for g, cmd in runs_of(d):
            print(json.dumps(one(args, d, g, cmd)))
        return
    t0 = time.time()
    designs = [draw_design(args.seed, i, args.small_pinions) for i in range(args.first, args.first + args.designs)]
    tasks = [(d, g, c) for d in designs for g, c in runs_of(d)]
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as ex:
        futs = [ex.submit(one, args, d, g, c) for d, g, c in tasks]
        for k, fu in enumerate(concurrent.futures.as_completed(futs)):
            results.append(fu.result())
            if (k + 1) % 200 == 0:
                print(f"... {k + 1} of {len(tasks)} runs, {time.time() - t0:.0f} s", file=sys.stderr)
    secs = time.time() - t0
    results.sort(key=lambda r: (r["design"], r["gear"], r["command"]))
    with open(os.path.join(args.out, "results.jsonl"), "w") as f:
        for r in results:
            f.write(json.dumps(r) + "\n")
    t = table(results, len(designs), secs, args.jobs, args.seed, args.first)
    print(t)
    if args.table:
        with open(args.table, "w") as f:
            f.write(t + "\n")
    allowed = set(filter(None, args.allow.split(",")))
    defects = [r for r in results if r["cls"] == "defect" and r["kind"] not in allowed]
    for r in defects[:40]:
        print(f"defect {r['kind']}: design {r['design']} {' '.join(r['cli'])}: {r['note'][:240]}")
    if args.check and defects:
        sys.exit(1)


if __name__ == "__main__":
    main()
