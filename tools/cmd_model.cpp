// gearquad model and solve: the pair's FE model, and its CalculiX solution.
// The gearquad command-line program.
#include "cli_common.h"
#include "report_json.h"
#include "huge_pages.h"
#include "progress.h"
#include "detail/side_work.h"

#include "gearquad/argyris.h"
#include "gearquad/error.h"
#include "gearquad/version.h"
#include "gearquad/fe_model.h"
#include "gearquad/calculix.h"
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

#include <algorithm>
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
// `mirrored`: the model is a left-driving job's mirror image; flanks are named as the job's.
Json root_stress_json(const Fe_model& fm, const Hertz_result& h, bool mirrored) {
  Json out = Json::array();
  const Contact_point& cp = fm.contact.contacts[primary_contact(fm)];
  for (int g = 0; g < 2; ++g) {
    const Tooth& tooth = fm.body[g].section.tooth;
    try {
      const Iso6336_root_stress s =
          iso6336_root_stress(tooth, right_flank, g == 0 ? cp.t1 : cp.t2, h.normal_load, fm.facewidth);
      out.push_back({{"gear", g + 1}, {"tooth", g == 0 ? cp.tooth1 : cp.tooth2}, {"flank", mirrored ? "left" : "right"},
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
              {"normal_force_N", c.normal_force}, {"share", c.share}, {"force_N", {c.force.x, c.force.y}},
              {"moment_O1_Nmm", c.moment_O1}, {"pressure_integral_N", c.pressure_integral},
              {"contact_width_area_mm", c.width_area},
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

// The job file with the command line's --driving-flanks, in the frame the model is made in: a
// left-driving job as its mirror image (job.h), said on stderr.
Job model_frame_job(const std::string& job_path, const std::string& driving_flanks, bool quiet, const char* command) {
  Job job = read_job(job_path);
  if (!driving_flanks.empty()) job.driving_flanks = parse_driving_flanks(driving_flanks, "--driving-flanks");
  if (job.driving_flanks == left_flank && !quiet)
    std::fprintf(stderr, "gearquad: %s: gear 1 drives through its left flanks (counter-clockwise): modelled as the pair's mirror "
                         "image driven clockwise; the deck, meshes and results are of the mirror image (frame \"mirrored\")\n",
                 command);
  return driving_frame_job(job);
}

} // namespace

int cmd_model(const std::string& job_path, const std::string& dir, const std::string& dialect, const std::string& method,
              double penalty, double friction, int nseg, bool refine, bool smooth, Vtu_encoding enc, bool quiet,
              const std::string& driving_flanks) {
  Progress P("model", quiet);
  if (dialect != "abaqus" && dialect != "calculix") throw Error("--dialect " + dialect + ": use abaqus or calculix");
  auto t = P.begin("reading the job");
  const Job job = model_frame_job(job_path, driving_flanks, quiet, "model");
  nlohmann::ordered_json timing;
  timing["job"] = P.done(t, "job read");
  const Model_options mo = model_options(job, method, penalty, friction, nseg, refine, smooth);
  t = P.begin("building the model (both gears meshed, placed, contact)");
  const Fe_model fm = make_pair_model(job, mo, P.stage_callback());
  print_warnings(fm);
  timing["model"] = P.done(t, "model built", std::to_string(fm.body[0].mesh.number_of_faces()) + " + " +
                                                 std::to_string(fm.body[1].mesh.number_of_faces()) + " elements");
  // The meshes' files do not depend on the deck: made in memory on a second thread while the
  // deck is formatted (detail::Side_work; both only read the model), then written after it.
  std::string vtu[2];
  double secs_vtu = 0;
  detail::Side_work vtu_work({}, [&](const Stage_progress&) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int g = 0; g < 2; ++g) vtu[g] = mesh_vtu(fm.body[g].mesh, enc);
    secs_vtu = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  t = P.begin("writing the deck");
  const std::string deck = write_inp(fm, dialect == "abaqus" ? Dialect::abaqus : Dialect::calculix);
  timing["deck"] = P.done(t, "deck formatted");
  vtu_work.join(); // rethrows the writer's error
  make_dir(dir);
  Output_files out;
  out.open(out_path(dir, "model.inp")).write(deck);
  t = P.begin("writing the meshes");
  out.open(out_path(dir, "mesh_gear1.vtu")).write(vtu[0]);
  out.open(out_path(dir, "mesh_gear2.vtu")).write(vtu[1]);
  timing["write_vtu"] = secs_vtu + P.done(t, "wrote mesh_gear1.vtu, mesh_gear2.vtu");
  nlohmann::ordered_json r;
  r["gearquad_version"] = version();
  r["job"] = job_path;
  r["dialect"] = dialect;
  r["loading"] = loading_json(job, fm);
  r["model"] = model_json(fm, &job);
  timing["total"] = P.elapsed();
  r["timing_s"] = timing;
  out.open(out_path(dir, "report.json")).write(r.dump(2) + "\n");
  out.commit();
  P.finish("");
  std::cout << "gearquad model: " << dialect << " deck with " << fm.body[0].mesh.number_of_faces() << " + "
            << fm.body[1].mesh.number_of_faces() << " elements; wrote " << dir << "/{model.inp,mesh_gear1.vtu,mesh_gear2.vtu,report.json}\n";
  return 0;
}

namespace {

// One solve of a job: the model, ccx (its progress on stderr unless quiet), the results.json tree.
struct Solved {
  Fe_model fm;
  Fe_results res;
  nlohmann::ordered_json r;
};

Solved solve_job(const Job& job, const std::string& job_path, const Model_options& mo, const std::string& dir,
                 const Solve_options& so, bool quiet, Progress& P) {
  auto t = P.begin("building the model");
  Solved s{make_pair_model(job, mo, P.stage_callback()), {}, {}};
  const Fe_model& fm = s.fm;
  print_warnings(fm);
  P.done(t, "model built", std::to_string(fm.body[0].mesh.number_of_faces()) + " + " +
                               std::to_string(fm.body[1].mesh.number_of_faces()) + " elements");
  make_dir(dir);
  Ccx_options cx;
  cx.program = so.ccx;
  cx.threads = so.threads;
  Ccx_progress progress;
  if (!quiet)
    cx.on_line = [&progress](const std::string& line) {
      if (const auto m = progress.feed(line)) std::fprintf(stderr, "gearquad: solve: ccx %s\n", m->c_str());
    };
  const auto t0 = std::chrono::steady_clock::now();
  s.res = solve_with_calculix(fm, dir, cx);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  P.line("CalculiX solved and its results read", secs);
  const Fe_results& res = s.res;
  const Hertz_result& h = res.hertz;
  nlohmann::ordered_json& r = s.r;
  r["gearquad_version"] = version();
  r["job"] = job_path;
  r["loading"] = loading_json(job, fm);
  r["model"] = model_json(fm, &job);
  r["solver"] = {{"program", so.ccx}, {"threads", so.threads}, {"seconds", secs}};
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
                        {"moment_O1_Nmm", fb.moment_O1},
                        {"moment_relative_error", fb.moment_relative_error},
                        {"forces_from", "CalculiX's contact totals per tooth pair (*CONTACT PRINT CF)"},
                        {"check", fm.force_load ? "sum of the contacts' normal forces = |F|"
                                                : "sum over contacts of F_i lever1_i = T (N mm)"}};
  if (!fb.ok) {
    const char* unit = fm.force_load ? " N" : " N mm";
    std::cerr << "gearquad: warning: the contact forces transmit " << fb.from_contacts << unit << " against the applied "
              << fb.applied << unit << " (" << 100 * fb.relative_error << " %, tolerance " << 100 * fb.tolerance
              << " %): a contact is missing or the contact analysis's levers do not hold under load; see results.json "
                 "force_balance and contacts[]\n";
  }
  r["root_stress_iso6336"] = root_stress_json(fm, h, job.mirrored);
  {
    Json fl = Json::array();
    for (const Fillet_stress& f : res.fillets)
      fl.push_back({{"gear", f.gear}, {"tooth", f.tooth}, {"fillet", f.curve == Boundary_curve::right_fillet ? (job.mirrored ? "left (loaded)" : "right (loaded)")
                                                                                 : (job.mirrored ? "right" : "left")},
                    {"nodes", f.nodes}, {"max_principal_MPa", f.max_principal},
                    {"max_principal_at", {f.max_principal_at.x, f.max_principal_at.y}}, {"von_mises_MPa", f.von_mises},
                    {"von_mises_at", {f.von_mises_at.x, f.von_mises_at.y}}});
    r["fillet_stress"] = fl;
  }
  const int z1 = fm.body[0].section.tooth.teeth, z2 = fm.body[1].section.tooth.teeth;
  r["rotation_O1_rad"] = res.rotation1;
  r["torque_balance"] = {{"torque_O2_Nmm", res.torque2}, {"expected_Nmm", fm.torque * z2 / z1},
                         {"relative_error", std::abs(std::abs(res.torque2) / (fm.torque * z2 / z1) - 1.0)}};
  return s;
}

void write_solve_outputs(const std::string& dir, const Solved& s, Vtu_encoding enc) {
  const Fe_model& fm = s.fm;
  const Fe_results& res = s.res;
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
  out.open(out_path(dir, "results.json")).write(s.r.dump(2) + "\n");
  out.commit();
}

// The figures --verify compares, by name: per contact p_max, widths (semi-ellipse fit to the
// nodal pressure; CalculiX's area in contact) and force; von Mises under
// the primary contact; per loaded tooth the fillets' stresses (maximum principal on the loaded
// fillet, von Mises on both); the torque at O2.
std::vector<std::pair<std::string, double>> verify_figures(const Fe_results& r) {
  std::vector<std::pair<std::string, double>> f;
  for (const Contact_fe_result& c : r.contacts) {
    const std::string k = "contact " + std::to_string(c.tooth1) + "/" + std::to_string(c.tooth2) + " ";
    f.push_back({k + "p_max_MPa", c.p_max});
    f.push_back({k + "width_fit_mm", c.width_fit});
    f.push_back({k + "width_area_mm", c.width_area});
    f.push_back({k + "normal_force_N", c.normal_force});
  }
  f.push_back({"von_mises_contact_MPa", r.von_mises_contact});
  for (const Fillet_stress& s : r.fillets) {
    const bool loaded = s.curve == Boundary_curve::right_fillet;
    const std::string k = "fillet G" + std::to_string(s.gear) + " tooth " + std::to_string(s.tooth) + (loaded ? " right " : " left ");
    if (loaded) f.push_back({k + "max_principal_MPa", s.max_principal});
    f.push_back({k + "von_mises_MPa", s.von_mises});
  }
  f.push_back({"torque_O2_Nmm", std::abs(r.torque2)});
  return f;
}

// The job one level finer: every contact refinement and every fillet area of the job one level up.
std::pair<Job, Model_options> finer_job(const Job& job, const Model_options& mo) {
  std::pair<Job, Model_options> out{job, mo};
  Job& j = out.first;
  // The automatic level is ceil(log2(h_base / (2 b / n))): twice n is one level more at every contact.
  if (j.model.contact_level > 0) ++j.model.contact_level;
  else out.second.contact_elements *= 2;
  for (Area_spec& a : j.refinement.areas)
    if (a.base == Area_spec::Base::tension_fillet || a.base == Area_spec::Base::compression_fillet) ++a.level;
  for (const Area_spec& a : j.refinement.areas) j.refinement.max_level = std::max(j.refinement.max_level, a.level);
  j.refinement.max_level = std::max(j.refinement.max_level, j.model.contact_level);
  return out;
}

Json verify_json(const Fe_results& a, const Fe_results& b, bool quiet) {
  const auto fa = verify_figures(a), fb = verify_figures(b);
  Json changes = Json::array();
  Json flagged = Json::array();
  double worst = 0;
  // The tooth-root figure a strength check reads: the loaded fillets' maximum principal stress.
  Json root = nullptr;
  double worst_root = -1;
  for (const auto& [name, x] : fa) {
    const auto it = std::find_if(fb.begin(), fb.end(), [&](const auto& p) { return p.first == name; });
    if (it == fb.end()) continue;
    const double change = x != 0 ? it->second / x - 1.0 : 0.0;
    const bool above = std::abs(change) > 0.01;
    changes.push_back({{"figure", name}, {"default", x}, {"finer", it->second}, {"change", change}, {"above_1_percent", above}});
    if (above) flagged.push_back(name);
    worst = std::max(worst, std::abs(change));
    if (name.find(" right max_principal_MPa") != std::string::npos && std::abs(change) > worst_root) {
      worst_root = std::abs(change);
      root = {{"figure", name}, {"change", change}};
    }
    if (!quiet)
      std::fprintf(stderr, "gearquad: solve: verify: %-44s %12.6g -> %12.6g  %+7.2f %%%s\n", name.c_str(), x, it->second,
                   100 * change, above ? "  ABOVE 1 %" : "");
  }
  return {{"refinement", "one more level at every contact and fillet area"}, {"finer_results", "verify/results.json"},
          {"largest_change", worst}, {"loaded_fillet_max_principal_largest_change", root},
          {"converged_within_1_percent", flagged.empty()}, {"flagged", flagged}, {"changes", changes}};
}

} // namespace

int cmd_solve(const std::string& job_path, const std::string& dir, const std::string& method, double penalty,
              double friction, int nseg, bool refine, bool smooth, Vtu_encoding enc, bool quiet, const Solve_options& so,
              const std::string& driving_flanks) {
  Progress P("solve", quiet);
  const Job job = model_frame_job(job_path, driving_flanks, quiet, "solve");
  const Model_options mo = model_options(job, method, penalty, friction, nseg, refine, smooth);
  Solved s = solve_job(job, job_path, mo, dir, so, quiet, P);
  if (so.verify) {
    if (!quiet) std::fprintf(stderr, "gearquad: solve: verify: solving again one level finer in %s/verify\n", dir.c_str());
    const auto [job2, mo2] = finer_job(job, mo);
    const Solved f = solve_job(job2, job_path, mo2, dir + "/verify", so, quiet, P);
    write_solve_outputs(dir + "/verify", f, enc);
    s.r["verify"] = verify_json(s.res, f.res, quiet);
    if (!s.r["verify"]["converged_within_1_percent"].get<bool>())
      std::cerr << "gearquad: warning: one level finer changes " << s.r["verify"]["flagged"].size()
                << " figure(s) by more than 1 %: see results.json verify\n";
  }
  write_solve_outputs(dir, s, enc);
  P.finish("");
  const Fe_results& res = s.res;
  const Hertz_result& h = res.hertz;
  std::cout << "gearquad solve: " << (job.mirrored ? "left flanks driving (mirrored frame): " : "") << "p_max " << res.p_max << " MPa (Hertz " << h.p_max << "), width " << res.width_fit
            << " mm (Hertz " << 2 * h.half_width << "), von Mises " << res.von_mises_contact << " MPa at the contact, "
            << res.von_mises_fillet[0] << " MPa at the loaded fillet; wrote " << dir << "/results.json\n";
  return 0;
}

} // namespace gearquad::cli
