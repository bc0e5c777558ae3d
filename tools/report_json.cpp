// The JSON sections that the commands write.
#include "report_json.h"

#include <cmath>

namespace gearquad::cli {
namespace {
} // namespace

nlohmann::ordered_json refinement_json(const Mesh_run& run) {
  nlohmann::ordered_json r;
  const Refinement_report& rr = run.refined->report;
  r["elements_by_level"] = rr.elements_by_level;
  r["subdivided_elements"] = rr.subdivided_elements;
  r["subdivided_nodes"] = rr.subdivided_nodes;
  r["new_elements_templates"] = rr.new_elements_templates;
  r["new_nodes_templates"] = rr.new_nodes_templates;
  r["template1_elements"] = rr.template1;
  r["template2_elements"] = rr.template2;
  r["halves_elements"] = rr.halves; // stretched elements split in two instead of template 2
  r["balance_splits"] = rr.balance_splits;
  r["closure_splits"] = rr.closure_splits;
  nlohmann::ordered_json areas = nlohmann::ordered_json::array();
  for (const auto& a : run.areas) {
    nlohmann::ordered_json j;
    j["name"] = a.name;
    j["level"] = a.level;
    if (a.kind == Refinement_area::Kind::circle) {
      j["centre"] = {a.centre.x, a.centre.y};
      j["radius"] = a.radius;
    } else {
      nlohmann::ordered_json poly = nlohmann::ordered_json::array();
      for (const auto& p : a.polygon) poly.push_back({p.x, p.y});
      j["polygon"] = poly;
    }
    areas.push_back(j);
  }
  r["areas"] = areas;
  r["seconds"] = rr.seconds;
  return r;
}

nlohmann::ordered_json contact_json(const Contact_result& c) {
  nlohmann::ordered_json r;
  r["rotation1_deg"] = c.rotation1 * 180 / pi;
  r["rotation2_deg"] = c.rotation2 * 180 / pi;
  nlohmann::ordered_json pts = nlohmann::ordered_json::array();
  for (const auto& cp : c.contacts)
    pts.push_back({{"tooth1", cp.tooth1}, {"tooth2", cp.tooth2}, {"world", {cp.world.x, cp.world.y}},
                   {"gear1", {cp.local1.x, cp.local1.y}}, {"gear2", {cp.local2.x, cp.local2.y}},
                   {"radius1", cp.radius1}, {"radius2", cp.radius2}});
  r["points"] = pts;
  return r;
}

nlohmann::ordered_json quality_json(const Quality_summary& q) {
  nlohmann::ordered_json h = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < q.oddy_bins.size(); ++i)
    h.push_back({{"from", q.oddy_bins[i]}, {"count", q.oddy_counts[i]}});
  return {{"elements", q.elements}, {"triangles", q.triangles}, {"other_cells", q.other}, {"inverted", q.inverted},
          {"oddy_avg", q.oddy_avg}, {"oddy_max", q.oddy_max}, {"oddy_median", q.oddy_median},
          {"scaled_jacobian_min", q.scaled_jacobian_min}, {"scaled_jacobian_avg", q.scaled_jacobian_avg},
          {"min_angle_min_deg", q.min_angle_min}, {"max_angle_max_deg", q.max_angle_max},
          {"aspect_ratio_max", q.aspect_ratio_max}, {"oddy_histogram", h}};
}

nlohmann::ordered_json model_json(const Fe_model& fm, const Job* job) {
  nlohmann::ordered_json j;
  j["method"] = fm.options.method;
  j["refined"] = fm.options.refine;
  j["smoothed"] = fm.options.smooth;
  j["contact_law"] = {{"type", "linear penalty (pressure-overclosure LINEAR)"}, {"stiffness_MPa_per_mm", fm.options.penalty},
                      {"friction", fm.options.friction}};
  j["initial_overlap_mm"] = fm.options.overlap;
  j["overlap_angle_rad"] = fm.overlap_angle;
  j["units"] = "mm, N, MPa";
  j["torque_Nmm"] = fm.torque;
  for (int b = 0; b < 2; ++b)
    j[fm.body[b].name] = {{"nodes", fm.body[b].mesh.number_of_vertices()}, {"elements", fm.body[b].mesh.number_of_faces()},
                          {"centre", {fm.body[b].pose.centre.x, fm.body[b].pose.centre.y}}, {"angle_rad", fm.body[b].pose.angle}};
  j["contact"] = contact_json(fm.contact);
  if (fm.pair) j["pair"] = pair_json(*fm.pair, job && job->mirrored);
  j["contact_elements"] = fm.options.contact_elements;
  Json cr = Json::object();
  for (int b = 0; b < 2; ++b) {
    Json areas = Json::array();
    for (const Refinement_area& a : fm.contact_areas[b])
      areas.push_back({{"name", a.name}, {"centre", {a.centre.x, a.centre.y}}, {"radius_mm", a.radius}, {"level", a.level}});
    cr[fm.body[b].name] = areas;
  }
  j["contact_refinement"] = cr;
  return j;
}

namespace {
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
} // namespace

Json pair_json(const Pair_analysis& p, bool mirrored) {
  Json j;
  j["centre_distance_mm"] = p.centre_distance;
  j["zero_backlash_centre_distance_mm"] = number(p.zero_backlash_centre_distance);
  j["operating_pitch_radius_mm"] = {p.operating_pitch_radius1, p.operating_pitch_radius2};
  j["backlash"] = {{"normal_mm", number(p.backlash_normal)}, {"circumferential_mm", number(p.backlash_circumferential)},
                   {"angle2_rad", number(p.backlash_angle2)}};
  for (int s = 0; s < 2; ++s) {
    const Side_analysis& a = p.side[s];
    j[s == drive_side ? "drive" : "coast"] = {
        {"flanks", (s == drive_side) != mirrored ? "right" : "left"},
        {"operating_pressure_angle_deg", number(a.operating_pressure_angle_deg)},
        {"contact_ratio", number(a.contact_ratio)},
        {"contact_ratio_unloaded", number(a.contact_ratio_unloaded)},
        {"contact_ratio_involute_active", number(a.contact_ratio_active)},
        {"contact_ratio_involute_tip_circles", number(a.contact_ratio_tip_circles)},
        {"contact_start_rotation1_deg", number(a.contact_start_rotation1 * 180 / pi)},
        {"contact_end_rotation1_deg", number(a.contact_end_rotation1 * 180 / pi)}};
  }
  j["contact_ratio_below_one"] = p.contact_ratio_below_one;
  j["warnings"] = p.warnings;
  Json contacts = Json::array();
  for (const Pair_contact& c : p.contacts)
    contacts.push_back({{"tooth1", c.point.tooth1}, {"tooth2", c.point.tooth2}, {"world", {c.point.world.x, c.point.world.y}},
                        {"radius1_mm", c.point.radius1}, {"radius2_mm", c.point.radius2}, {"on_profiles", c.on_profiles},
                        {"curvature_radius1_mm", number(c.curvature1 != 0 ? 1.0 / c.curvature1 : INFINITY)},
                        {"curvature_radius2_mm", number(c.curvature2 != 0 ? 1.0 / c.curvature2 : INFINITY)},
                        {"lever1_mm", c.lever1}, {"lever2_mm", c.lever2}, {"pressure_angle_deg", c.pressure_angle_deg}});
  j["contacts"] = contacts;
  return j;
}

Json loading_json(const Job& job, const Fe_model& fm) {
  const bool left = job.mirrored; // the model's job drives through its right flanks
  Json j = {{"driving_flanks", left ? "left" : "right"}, {"gear1_turns", left ? "counter-clockwise" : "clockwise"},
            {"frame", left ? "mirrored" : "job"}};
  if (left)
    j["frame_note"] = "the job's pair mirrored x -> -x, driven clockwise through the mirror's right flanks (the job's left): "
                      "model.inp, the meshes, the .vtu fields, coordinates, rotations and tooth indices are of the mirror image";
  j["loaded_flank_pressure_angle_deg"] = {number(driving_pressure_angle_deg(job, 1)), number(driving_pressure_angle_deg(job, 2))};
  j["operating_pressure_angle_deg"] = fm.pair ? number(fm.pair->side[drive_side].operating_pressure_angle_deg) : Json(nullptr);
  return j;
}

} // namespace gearquad::cli
