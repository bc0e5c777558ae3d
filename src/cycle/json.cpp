// The cycle's JSON: one position's figures (written by the position, read back on a rerun and by
// --collect) and cycle.json with the set-up, the ISO comparison and every position.
#include "cycle/json.h"
#include "gearquad/version.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace gearquad {

namespace {

using Json = nlohmann::ordered_json;

Json num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
double get(const Json& j, const char* k) {
  const Json& v = j.at(k);
  return v.is_null() ? cycle_nan : v.get<double>();
}

Json pair_json(const Cycle_pair& p) {
  return {{"tooth1", p.tooth1}, {"tooth2", p.tooth2}, {"radius1_mm", p.radius1}, {"radius2_mm", p.radius2},
          {"unloaded_gap_um", 1000.0 * p.unloaded_gap},
          {"normal_force_N", p.normal_force}, {"share", p.share}, {"torque_share", p.torque_share},
          {"p_max_MPa", p.p_max}, {"hertz_p_max_MPa", num(p.hertz_p_max)}, {"contact_width_mm", p.contact_width},
          {"elements_across_width", p.elements_across},
          {"fillet_max_principal1_MPa", num(p.fillet_max_principal1)}, {"fillet_max_principal2_MPa", num(p.fillet_max_principal2)},
          {"sigma_F0_1_MPa", num(p.sigma_F0_1)}, {"sigma_F0_2_MPa", num(p.sigma_F0_2)}};
}

Cycle_pair pair_from(const Json& j) {
  Cycle_pair p;
  p.tooth1 = j.at("tooth1").get<int>();
  p.tooth2 = j.at("tooth2").get<int>();
  p.radius1 = get(j, "radius1_mm");
  p.radius2 = get(j, "radius2_mm");
  p.unloaded_gap = j.contains("unloaded_gap_um") ? get(j, "unloaded_gap_um") / 1000.0 : 0.0;
  p.normal_force = get(j, "normal_force_N");
  p.share = get(j, "share");
  p.torque_share = get(j, "torque_share");
  p.p_max = get(j, "p_max_MPa");
  p.hertz_p_max = get(j, "hertz_p_max_MPa");
  p.contact_width = get(j, "contact_width_mm");
  p.elements_across = get(j, "elements_across_width");
  p.fillet_max_principal1 = get(j, "fillet_max_principal1_MPa");
  p.fillet_max_principal2 = get(j, "fillet_max_principal2_MPa");
  p.sigma_F0_1 = get(j, "sigma_F0_1_MPa");
  p.sigma_F0_2 = get(j, "sigma_F0_2_MPa");
  return p;
}

Json position_json(const Cycle_position& p) {
  Json pairs = Json::array();
  for (const Cycle_pair& q : p.pairs) pairs.push_back(pair_json(q));
  Json j = {{"index", p.index}, {"rotation1_deg", p.rotation1 * 180.0 / pi}, {"roll_deg", p.roll_deg}, {"ok", p.ok}};
  if (!p.ok) {
    j["error"] = p.error;
    return j;
  }
  j.update(Json{{"elements", {p.elements1, p.elements2}}, {"fe_rotation1_rad", p.fe_rotation1},
                {"lever1_mm", p.lever1}, {"lever2_mm", p.lever2}, {"overlap_angle_rad", p.overlap_angle},
                {"te_unloaded_urad", p.te_unloaded_urad}, {"te_unloaded_um", p.te_unloaded_um},
                {"te_loaded_urad", p.te_loaded_urad}, {"te_loaded_um", p.te_loaded_um},
                {"deflection_um", p.deflection_um}, {"normal_load_N", p.normal_load},
                {"mesh_stiffness_N_per_mm_um", p.mesh_stiffness}, {"torque2_Nmm", p.torque2},
                {"torque2_expected_Nmm", num(p.torque2_expected)}, {"torque_balance_error", num(p.torque_balance_error)},
                {"force_balance_error", p.force_balance_error}, {"seconds_model", p.seconds_model},
                {"seconds_ccx", p.seconds_ccx}, {"reused", p.reused}, {"deck_hash", p.deck_hash}, {"pairs", pairs}});
  return j;
}

} // namespace

namespace cycle_detail {

std::string position_to_json(const Cycle_position& p) {
  Json j = position_json(p);
  j.erase("reused");
  Json out = {{"gearquad_version", version()}};
  out.update(j);
  return out.dump(2) + "\n";
}

Cycle_position position_from_json(const std::string& text) {
  const Json j = Json::parse(text);
  Cycle_position p;
  p.index = j.at("index").get<std::size_t>();
  p.rotation1 = get(j, "rotation1_deg") * pi / 180.0;
  p.roll_deg = get(j, "roll_deg");
  p.ok = j.at("ok").get<bool>();
  if (!p.ok) { p.error = j.value("error", ""); return p; }
  p.elements1 = j.at("elements").at(0).get<std::size_t>();
  p.elements2 = j.at("elements").at(1).get<std::size_t>();
  p.fe_rotation1 = get(j, "fe_rotation1_rad");
  p.lever1 = get(j, "lever1_mm");
  p.lever2 = get(j, "lever2_mm");
  p.overlap_angle = get(j, "overlap_angle_rad");
  p.te_unloaded_urad = get(j, "te_unloaded_urad");
  p.te_unloaded_um = get(j, "te_unloaded_um");
  p.te_loaded_urad = get(j, "te_loaded_urad");
  p.te_loaded_um = get(j, "te_loaded_um");
  p.deflection_um = get(j, "deflection_um");
  p.normal_load = get(j, "normal_load_N");
  p.mesh_stiffness = get(j, "mesh_stiffness_N_per_mm_um");
  p.torque2 = get(j, "torque2_Nmm");
  p.torque2_expected = get(j, "torque2_expected_Nmm");
  p.torque_balance_error = get(j, "torque_balance_error");
  p.force_balance_error = get(j, "force_balance_error");
  p.seconds_model = get(j, "seconds_model");
  p.seconds_ccx = get(j, "seconds_ccx");
  p.deck_hash = j.at("deck_hash").get<std::string>();
  for (const Json& q : j.at("pairs")) p.pairs.push_back(pair_from(q));
  return p;
}

} // namespace cycle_detail

std::string cycle_json(const Cycle_result& r, const std::string& job_path) {
  const Cycle_setup& s = r.setup;
  const Cycle_summary sm = summarise_cycle(r);
  Json setup = {{"teeth", {s.z1, s.z2}}, {"positions", s.rotations.size()},
                {"pitch1_deg", s.pitch1 * 180.0 / pi}, {"step_deg", s.step_deg},
                {"rotation_pitch_point_deg", s.rotation_pitch_point * 180.0 / pi},
                {"roll_angle", "psi = rotation1 at the pitch point - rotation1, deg of gear 1 (increases as the mesh runs)"},
                {"section_teeth", s.section_teeth}, {"job_section_teeth", s.job_section_teeth},
                {"contact_ratio", s.contact_ratio},
                {"contact_start_rotation1_deg", s.contact_start_rotation1 * 180.0 / pi},
                {"contact_end_rotation1_deg", s.contact_end_rotation1 * 180.0 / pi},
                {"single_contact_begin_roll_deg", s.single_begin_deg}, {"single_contact_end_roll_deg", s.single_end_deg},
                {"lpstc_radius1_mm", num(s.lpstc_radius1)}, {"hpstc_radius1_mm", num(s.hpstc_radius1)},
                {"open_contact_gap_mm", s.open_contact_gap},
                {"te_sign", "gear 2's lag behind its rigid kinematic position (positive: behind)"},
                {"driving_flanks", s.driving_flanks == left_flank ? "left" : "right"},
                {"gear1_turns", s.driving_flanks == left_flank ? "counter-clockwise" : "clockwise"},
                {"frame", s.mirrored ? "mirrored" : "job"},
                {"frame_note", s.mirrored ? "the job's pair mirrored x -> -x (driven clockwise through the mirror's right flanks, "
                                            "the job's left): rotations, positions, tooth indices and the .vtu fields are of the "
                                            "mirror image; the job's gear-1 rotation is -rotation1"
                                          : "the job's frame"},
                {"loaded_flank_pressure_angle_deg", {num(s.loaded_pressure_angle_deg[0]), num(s.loaded_pressure_angle_deg[1])}},
                {"operating_pressure_angle_deg", num(s.operating_pressure_angle_deg)}};
  const Iso6336_stiffness& iso = r.iso;
  Json iso_j = {{"method", "ISO 6336-1 method B, solid bodies (C_R = 1), C_M = 0.8"},
                {"q_prime_mm_um_per_N", num(iso.q_prime)}, {"c_th", num(iso.c_th)}, {"C_B", num(iso.C_B)},
                {"load_factor", iso.load_factor}, {"c_prime", num(iso.c_prime)}, {"c_gamma_alpha", num(iso.c_gamma_alpha)},
                {"contact_ratio", iso.contact_ratio},
                {"fe_single", num(sm.stiffness_single)}, {"fe_mean", num(sm.stiffness_mean)},
                {"fe_single_vs_c_prime", num(sm.stiffness_single / iso.c_prime - 1.0)},
                {"fe_single_vs_c_th", num(sm.stiffness_single / iso.c_th - 1.0)},
                {"fe_mean_vs_c_gamma_alpha", num(sm.stiffness_mean / iso.c_gamma_alpha - 1.0)},
                {"units", "N/(mm um), normal load per facewidth over the approach along the line of action"}};
  double tm = 0, tc = 0;
  for (const Cycle_position& p : r.positions) { tm += p.seconds_model; tc += p.seconds_ccx; }
  Json summary = {{"te_loaded_peak_to_peak_urad", num(sm.te_loaded_ptp_urad)},
                  {"te_loaded_peak_to_peak_um", num(sm.te_loaded_ptp_um)},
                  {"te_loaded_mean_um", num(sm.te_loaded_mean_um)},
                  {"te_unloaded_peak_to_peak_um", num(sm.te_unloaded_ptp_um)},
                  {"max_torque_balance_error", sm.max_torque_balance_error},
                  {"max_torque_share_sum_error", sm.max_share_sum_error},
                  {"failed_positions", r.failed()}};
  Json timing = {{"wall_s", r.wall_seconds}, {"jobs", r.jobs}, {"model_s_sum", tm}, {"ccx_s_sum", tc},
                 {"per_position_wall_s", r.positions.empty() ? 0.0 : r.wall_seconds / r.positions.size()}};
  Json pos = Json::array();
  for (const Cycle_position& p : r.positions) pos.push_back(position_json(p));
  Json out = {{"gearquad_version", version()}, {"job", job_path}, {"setup", setup}, {"summary", summary},
              {"stiffness_iso6336", iso_j}, {"timing", timing}, {"positions", pos}};
  return out.dump(2) + "\n";
}

} // namespace gearquad
