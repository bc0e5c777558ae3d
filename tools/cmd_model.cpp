// gearquad model and solve: the pair's FE model, and its CalculiX solution.
// The gearquad command-line program.
#include "cli_common.h"
#include "report_json.h"
#include "huge_pages.h"
#include "progress.h"

#include "gearquad/argyris.h"
#include "gearquad/error.h"
#include "gearquad/version.h"
#include "gearquad/fe_model.h"
#include "gearquad/fe_results.h"
#include "gearquad/hertz.h"
#include "gearquad/mesh_readers.h"
#include "gearquad/quality.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/mesh_writers.h"
#include "gearquad/section.h"
#include "gearquad/writers.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

namespace gearquad::cli {
namespace {

// The job's [model] settings, with the command line's where given (negative: not given).
Model_options model_options(const Job& job, const std::string& method, double penalty, double friction, int nseg,
                            bool refine, bool smooth) {
  Model_options mo;
  mo.refine = refine;
  mo.smooth = smooth;
  mo.method = method;
  mo.penalty = penalty > 0 ? penalty : job.model.penalty;
  mo.friction = friction >= 0 ? friction : job.model.friction;
  mo.overlap = job.model.overlap;
  mo.contact_elements = job.model.contact_elements;
  mo.nseg = nseg;
  return mo;
}

// The pair analysis's warnings (a contact ratio below 1, ...) on stderr.
void print_warnings(const Fe_model& fm) {
  if (fm.pair)
    for (const std::string& w : fm.pair->warnings) std::cerr << "gearquad: warning: " << w << "\n";
}

// ISO 6336-3 method B nominal root stress of both loaded teeth for the load at the analysed
// contact (its normal force from the torque), beside the FE figures.
Json root_stress_json(const Fe_model& fm, const Hertz_result& h) {
  Json out = Json::array();
  const Contact_point& cp = fm.contact.contacts[primary_contact(fm)];
  for (int g = 0; g < 2; ++g) {
    const Tooth& tooth = fm.body[g].section.tooth;
    try {
      const Iso6336_root_stress s =
          iso6336_root_stress(tooth, right_flank, g == 0 ? cp.t1 : cp.t2, h.normal_load, fm.facewidth);
      out.push_back({{"gear", g + 1}, {"tooth", g == 0 ? cp.tooth1 : cp.tooth2}, {"flank", "right"},
                     {"sigma_F0_MPa", s.sigma_F0}, {"Y_F", std::isfinite(s.Y_F) ? Json(s.Y_F) : Json(nullptr)},
                     {"Y_S", s.Y_S}, {"s_Fn_mm", s.s_Fn}, {"h_F_mm", s.h_F}, {"alpha_Fen_deg", s.alpha_Fen_deg},
                     {"rho_F_mm", s.rho_F}, {"q_s", s.q_s}, {"q_s_in_range", s.q_s_in_range},
                     {"normal_force_N", s.normal_force}, {"tension_point", {s.tension_point.x, s.tension_point.y}}});
    } catch (const Error& e) {
      out.push_back({{"gear", g + 1}, {"error", e.what()}});
    }
  }
  return out;
}

// Every contact of the solve: teeth, radii, FE force and share, FE pressure and width, Hertz at
// the FE force with signed curvatures, element size.
Json contacts_json(const Fe_results& res) {
  Json out = Json::array();
  auto num = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  for (std::size_t i = 0; i < res.contacts.size(); ++i) {
    const Contact_fe_result& c = res.contacts[i];
    Json j = {{"tooth1", c.tooth1}, {"tooth2", c.tooth2}, {"primary", i == res.primary},
              {"world", {c.world.x, c.world.y}}, {"radius1_mm", c.radius1}, {"radius2_mm", c.radius2},
              {"curvature_radius1_mm", num(signed_curvature_radius(c.curvature1))},
              {"curvature_radius2_mm", num(signed_curvature_radius(c.curvature2))},
              {"lever1_mm", c.lever1}, {"lever2_mm", c.lever2},
              {"normal_force_N", c.normal_force}, {"share", c.share},
              {"p_max_MPa", c.p_max}, {"s_at_p_max_mm", c.s_at_p_max},
              {"contact_width_fit_mm", c.width_fit}, {"contact_width_nodes_mm", c.width_nodes},
              {"avg_element_size_mm", c.avg_element_size},
              {"elements_across_width", c.avg_element_size > 0 ? Json(c.width_fit / c.avg_element_size) : Json(nullptr)}};
    if (c.hertz_applies)
      j["hertz_at_fe_force"] = {{"p_max_MPa", c.hertz.p_max}, {"contact_width_mm", 2 * c.hertz.half_width},
                                {"effective_radius_mm", c.hertz.effective_radius},
                                {"load_per_length_N_per_mm", c.hertz.load_per_length},
                                {"p_max_vs_hertz", c.p_max / c.hertz.p_max - 1.0}};
    else
      j["hertz_at_fe_force"] = {{"applies", false}, {"why", c.hertz_note}};
    out.push_back(j);
  }
  return out;
}

} // namespace

int cmd_model(const std::string& job_path, const std::string& dir, const std::string& dialect, const std::string& method,
              double penalty, double friction, int nseg, bool refine, bool smooth, Vtu_encoding enc, bool quiet) {
  Progress P("model", quiet);
  if (dialect != "abaqus" && dialect != "calculix") throw Error("--dialect " + dialect + ": use abaqus or calculix");
  auto t = P.begin("reading the job");
  const Job job = read_job(job_path);
  nlohmann::ordered_json timing;
  timing["job"] = P.done(t, "job read");
  const Model_options mo = model_options(job, method, penalty, friction, nseg, refine, smooth);
  t = P.begin("building the model (both gears meshed, placed, contact)");
  const Fe_model fm = make_pair_model(job, mo, P.stage_callback());
  print_warnings(fm);
  timing["model"] = P.done(t, "model built", std::to_string(fm.body[0].mesh.number_of_faces()) + " + " +
                                                 std::to_string(fm.body[1].mesh.number_of_faces()) + " elements");
  t = P.begin("writing the deck");
  const std::string deck = write_inp(fm, dialect == "abaqus" ? Dialect::abaqus : Dialect::calculix);
  timing["deck"] = P.done(t, "deck formatted");
  make_dir(dir);
  Output_files out;
  out.open(out_path(dir, "model.inp")).write(deck);
  t = P.begin("writing the meshes");
  write_vtu(out.open(out_path(dir, "mesh_gear1.vtu")), fm.body[0].mesh, enc);
  write_vtu(out.open(out_path(dir, "mesh_gear2.vtu")), fm.body[1].mesh, enc);
  timing["write_vtu"] = P.done(t, "wrote mesh_gear1.vtu, mesh_gear2.vtu");
  nlohmann::ordered_json r;
  r["gearquad_version"] = version();
  r["job"] = job_path;
  r["dialect"] = dialect;
  r["model"] = model_json(fm);
  timing["total"] = P.elapsed();
  r["timing_s"] = timing;
  out.open(out_path(dir, "report.json")).write(r.dump(2) + "\n");
  out.commit();
  P.finish("");
  std::cout << "gearquad model: " << dialect << " deck with " << fm.body[0].mesh.number_of_faces() << " + "
            << fm.body[1].mesh.number_of_faces() << " elements; wrote " << dir << "/{model.inp,mesh_gear1.vtu,mesh_gear2.vtu,report.json}\n";
  return 0;
}

int cmd_solve(const std::string& job_path, const std::string& dir, const std::string& method, double penalty,
              double friction, int nseg, bool refine, bool smooth, Vtu_encoding enc, bool quiet) {
  Progress P("solve", quiet);
  const Job job = read_job(job_path);
  const Model_options mo = model_options(job, method, penalty, friction, nseg, refine, smooth);
  auto t = P.begin("building the model");
  const Fe_model fm = make_pair_model(job, mo, P.stage_callback());
  print_warnings(fm);
  P.done(t, "model built");
  make_dir(dir);
  t = P.begin("CalculiX (ccx) running");
  const Fe_results res = solve_with_calculix(fm, dir);
  const double secs = P.done(t, "CalculiX solved and its results read");
  const Hertz_result& h = res.hertz;
  nlohmann::ordered_json r;
  r["gearquad_version"] = version();
  r["job"] = job_path;
  r["model"] = model_json(fm);
  r["solver"] = {{"program", "CalculiX ccx"}, {"seconds", secs}};
  r["hertz"] = {{"p_max_MPa", h.p_max}, {"contact_width_mm", 2 * h.half_width}, {"radius1_mm", h.radius1},
                {"radius2_mm", h.radius2}, {"effective_radius_mm", h.effective_radius}, {"normal_load_N", h.normal_load},
                {"e_star_MPa", h.e_star}};
  r["contact"] = {{"p_max_MPa", res.p_max}, {"p_max_vs_hertz", res.p_max / h.p_max - 1.0},
                  {"contact_width_fit_mm", res.width_fit}, {"contact_width_nodes_mm", res.width_nodes},
                  {"semi_ellipse_p0_MPa", res.p0_fit}, {"avg_element_size_mm", res.avg_element_size_contact},
                  {"contact_law", "linear penalty"}, {"penalty_MPa_per_mm", mo.penalty}};
  r["von_mises"] = {{"contact_max_MPa", res.von_mises_contact}, {"contact_depth_mm", res.von_mises_contact_depth},
                    {"contact_at", {res.von_mises_contact_at.x, res.von_mises_contact_at.y}},
                    {"fillet_loaded_max_MPa", res.von_mises_fillet[0]},
                    {"fillet_loaded_at", {res.von_mises_fillet_at[0].x, res.von_mises_fillet_at[0].y}},
                    {"fillet_other_max_MPa", res.von_mises_fillet[1]},
                    {"fillet_other_at", {res.von_mises_fillet_at[1].x, res.von_mises_fillet_at[1].y}}};
  r["contacts"] = contacts_json(res);
  const Force_balance& fb = res.force_balance;
  r["force_balance"] = {{"load", fm.force_load ? "force" : "torque"},
                        {"applied", fb.applied},
                        {"from_contacts", fb.from_contacts},
                        {"relative_error", fb.relative_error},
                        {"tolerance", fb.tolerance},
                        {"ok", fb.ok},
                        {"normal_load_total_N", fb.normal_load_total},
                        {"normal_load_expected_N", fb.normal_load_expected},
                        {"check", fm.force_load ? "sum of the contacts' normal forces = |F|"
                                                : "sum over contacts of F_i lever1_i = T (N mm)"}};
  if (!fb.ok)
    std::cerr << "gearquad: warning: the integrated contact pressure transmits " << fb.from_contacts << " N mm against the applied "
              << fb.applied << " N mm (" << 100 * fb.relative_error << " %, tolerance " << 100 * fb.tolerance
              << " %): the contact may not be resolved (the integral of CalculiX's nodal pressure reads 1.5-2.5 % high on resolved "
                 "contacts, far more on coarse ones): check contacts[].elements_across_width, refine with [model] contact_level "
                 "and solve again\n";
  r["root_stress_iso6336"] = root_stress_json(fm, h);
  {
    Json fl = Json::array();
    for (const Fillet_stress& f : res.fillets)
      fl.push_back({{"gear", f.gear}, {"tooth", f.tooth}, {"fillet", f.curve == Boundary_curve::right_fillet ? "right (loaded)" : "left"},
                    {"nodes", f.nodes}, {"max_principal_MPa", f.max_principal},
                    {"max_principal_at", {f.max_principal_at.x, f.max_principal_at.y}}, {"von_mises_MPa", f.von_mises},
                    {"von_mises_at", {f.von_mises_at.x, f.von_mises_at.y}}});
    r["fillet_stress"] = fl;
  }
  const int z1 = fm.body[0].section.tooth.teeth, z2 = fm.body[1].section.tooth.teeth;
  r["rotation_O1_rad"] = res.rotation1;
  r["torque_balance"] = {{"torque_O2_Nmm", res.torque2}, {"expected_Nmm", fm.torque * z2 / z1},
                         {"relative_error", std::abs(std::abs(res.torque2) / (fm.torque * z2 / z1) - 1.0)}};
  std::string csv = "node,s_mm,x,y,pressure_MPa\n";
  char b[200];
  for (const auto& p : res.pressure) {
    std::snprintf(b, sizeof b, "%zu,%.9g,%.12g,%.12g,%.9g\n", p.node, p.s, p.world.x, p.world.y, p.pressure);
    csv += b;
  }
  Output_files out;
  out.open(out_path(dir, "pressure.csv")).write(csv);
  out.open(out_path(dir, "pressure.svg")).write(pressure_svg(res));
  out.open(out_path(dir, "von_mises.svg")).write(von_mises_svg(fm, res));
  write_vtu(out.open(out_path(dir, "mesh_gear1.vtu")), fm.body[0].mesh, enc);
  write_vtu(out.open(out_path(dir, "mesh_gear2.vtu")), fm.body[1].mesh, enc);
  out.open(out_path(dir, "results_gear1.vtu")).write(results_vtu(fm, res, 0));
  out.open(out_path(dir, "results_gear2.vtu")).write(results_vtu(fm, res, 1));
  out.open(out_path(dir, "results.json")).write(r.dump(2) + "\n");
  out.commit();
  P.finish("");
  std::cout << "gearquad solve: p_max " << res.p_max << " MPa (Hertz " << h.p_max << "), width " << res.width_fit
            << " mm (Hertz " << 2 * h.half_width << "), von Mises " << res.von_mises_contact << " MPa at the contact, "
            << res.von_mises_fillet[0] << " MPa at the loaded fillet; wrote " << dir << "/results.json\n";
  return 0;
}

} // namespace gearquad::cli
