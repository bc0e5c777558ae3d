#!/usr/bin/env python3
"""Both senses of the asymmetric pair's cycle side by side (README "Mesh cycle"):
   python3 scripts/cycle_sense_table.py out/sense/cycle_right/cycle.json out/sense/cycle_left/cycle.json"""
import json
import sys


def rng(v, fmt="%.3f"):
    v = [x for x in v if x is not None]
    return "n/a" if not v else (fmt % min(v)) + ".." + (fmt % max(v))


def figures(path):
    j = json.load(open(path))
    s, sm = j["setup"], j["summary"]
    ok = [p for p in j["positions"] if p["ok"]]
    f = {}
    f["flanks"] = "%s (%s, loaded-flank rack angle %.0f deg / %.0f deg, operating %.2f deg)" % (
        s["driving_flanks"], s["gear1_turns"], s["loaded_flank_pressure_angle_deg"][0],
        s["loaded_flank_pressure_angle_deg"][1], s["operating_pressure_angle_deg"])
    f["positions solved"] = "%d of %d (step %.3f deg)" % (len(ok), len(j["positions"]), s["step_deg"])
    f["contact ratio"] = "%.3f" % s["contact_ratio"]
    f["LPSTC / HPSTC radius gear 1"] = "%.3f / %.3f mm" % (s["lpstc_radius1_mm"] or float("nan"), s["hpstc_radius1_mm"] or float("nan"))
    f["single contact (roll, deg)"] = "%s .. %s" % (
        ", ".join("%.2f" % x for x in s["single_contact_begin_roll_deg"]),
        ", ".join("%.2f" % x for x in s["single_contact_end_roll_deg"]))
    f["normal load T/lever1"] = rng([p["normal_load_N"] for p in ok], "%.0f") + " N"
    f["loaded TE"] = rng([p["te_loaded_um"] for p in ok]) + " um"
    f["loaded TE peak-to-peak"] = "%.3f um (%.1f urad)" % (sm["te_loaded_peak_to_peak_um"] or float("nan"),
                                                          sm["te_loaded_peak_to_peak_urad"] or float("nan"))
    loaded = lambda p: [q for q in p["pairs"] if q["normal_force_N"] > 0]
    single = [p for p in ok if len(loaded(p)) == 1]
    double = [p for p in ok if len(loaded(p)) >= 2]
    f["positions with one / two loaded pairs"] = "%d / %d" % (len(single), len(double))
    f["torque share, single"] = rng([q["torque_share"] for p in single for q in loaded(p)])
    f["torque share, double"] = rng([q["torque_share"] for p in double for q in loaded(p)])
    # Hertz where it applies to a pair with a real share of the load (>= 0.2 of the torque).
    # Tip-corner contacts (p_max above twice Hertz: a singular corner, Hertz does not apply) apart.
    hz = [q["p_max_MPa"] / q["hertz_p_max_MPa"] - 1 for p in ok for q in p["pairs"]
          if q["hertz_p_max_MPa"] and q["torque_share"] >= 0.2 and q["p_max_MPa"] < 2 * q["hertz_p_max_MPa"]]
    corners = ["%.0f MPa at psi %.2f (share %.2f, %.1f um open unloaded)" % (q["p_max_MPa"], p["roll_deg"], q["torque_share"], q["unloaded_gap_um"])
               for p in ok for q in p["pairs"] if q["hertz_p_max_MPa"] and q["p_max_MPa"] >= 2 * q["hertz_p_max_MPa"]]
    f["tip-corner contacts (p_max > 2 Hertz)"] = "; ".join(corners) or "none"
    f["p_max (single)"] = rng([q["p_max_MPa"] for p in single for q in loaded(p)], "%.0f") + " MPa"
    f["p_max vs Hertz (pairs >= 0.2 of T, no corner)"] = rng([100 * x for x in hz], "%+.1f") + " %"
    f["p_max, all pairs"] = rng([q["p_max_MPa"] for p in ok for q in loaded(p)], "%.0f") + " MPa"
    f["root stress gear 1 / 2, single"] = rng([q["fillet_max_principal1_MPa"] for p in single for q in loaded(p)], "%.0f") + \
        " / " + rng([q["fillet_max_principal2_MPa"] for p in single for q in loaded(p)], "%.0f") + " MPa"
    f["ISO sigma_F0 gear 1 / 2, single"] = rng([q["sigma_F0_1_MPa"] for p in single for q in loaded(p)], "%.0f") + \
        " / " + rng([q["sigma_F0_2_MPa"] for p in single for q in loaded(p)], "%.0f") + " MPa"
    f["mesh stiffness single / mean"] = "%s / %s N/(mm um)" % (
        "%.2f" % sm_get(j, "fe_single"), "%.2f" % sm_get(j, "fe_mean"))
    f["ISO 6336-1 c' / c_gamma_alpha"] = "%.2f / %.2f" % (j["stiffness_iso6336"]["c_prime"], j["stiffness_iso6336"]["c_gamma_alpha"])
    f["torque balance at O2 (max)"] = "%.2f %%" % (100 * sm["max_torque_balance_error"])
    f["sum F_i lever1_i / T - 1 (max)"] = "%.2f %%" % (100 * max(abs(p["force_balance_error"]) for p in ok)) if ok else "n/a"
    f["frame"] = s["frame"]
    return f


def sm_get(j, k):
    v = j["stiffness_iso6336"][k]
    return float("nan") if v is None else v


a, b = figures(sys.argv[1]), figures(sys.argv[2])
print("| figure | %s | %s |" % (sys.argv[1], sys.argv[2]))
print("|---|---|---|")
for k in a:
    print("| %s | %s | %s |" % (k, a[k], b[k]))
