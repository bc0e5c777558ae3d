// The gearquad command-line program.
#include "cli_common.h"
#include "huge_pages.h"
#include "progress.h"

#include "gearquad/argyris.h"
#include "gearquad/error.h"
#include "gearquad/fe_model.h"
#include "gearquad/fe_results.h"
#include "gearquad/mesh_readers.h"
#include "gearquad/quality.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/mesh_writers.h"
#include "gearquad/section.h"
#include "gearquad/writers.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

namespace gearquad::cli {

namespace {

std::string out_path(const std::string& dir, const char* name) { return (std::filesystem::path(dir) / name).string(); }

void make_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create the output directory '" + dir + "': " + ec.message());
}

int cmd_geometry(const std::string& job_path, const std::string& dir, const Overrides& o, int samples) {
  const Job job = read_job(job_path);
  const Tooth tooth = make_tooth(job, o.gear);
  const Section s = make_section(tooth, o.teeth > 0 ? o.teeth : job.section_teeth);
  if (samples < 1) throw Error("--samples must be at least 1");
  // Build every output before writing any.
  std::vector<std::pair<std::string, std::string>> files = {
      {out_path(dir, "boundary.csv"), boundary_csv(s, samples)},
      {out_path(dir, "points.csv"), points_csv(s)},
      {out_path(dir, "section.svg"), section_svg(s)}};
  make_dir(dir);
  write_files_atomic(files);
  std::cout << "gearquad geometry: gear " << o.gear << ", " << s.size() << " teeth; r_tip " << tooth.tip_radius
            << " mm, r_root " << tooth.root_radius << " mm, rim " << tooth.rim_radius << " mm"
            << (tooth.undercut[0] || tooth.undercut[1] ? ", undercut" : "") << "; wrote " << dir << "/{boundary.csv,points.csv,section.svg}\n";
  return 0;
}

constexpr double pi = 3.14159265358979323846;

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

int cmd_quality(const std::string& path, bool json, const std::string& elements_csv) {
  const Read_mesh r = read_mesh_file(path);
  std::vector<std::array<Vec2, 4>> quads;
  quads.reserve(r.quads.size());
  for (const auto& q : r.quads) quads.push_back({r.nodes[q[0]], r.nodes[q[1]], r.nodes[q[2]], r.nodes[q[3]]});
  const Quality_summary s = summarize_quality(quads, r.triangles, r.other);
  if (!elements_csv.empty()) {
    std::string out = "element,oddy,scaled_jacobian,min_angle,max_angle,aspect_ratio\n";
    char b[256];
    for (std::size_t i = 0; i < quads.size(); ++i) {
      const Quad_quality q = quad_quality(quads[i]);
      std::snprintf(b, sizeof b, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g\n", i, q.oddy, q.scaled_jacobian, q.min_angle, q.max_angle, q.aspect_ratio);
      out += b;
    }
    write_file_atomic(elements_csv, out);
  }
  if (json) {
    nlohmann::ordered_json j = quality_json(s);
    j["file"] = path;
    j["format"] = r.format;
    j["nodes"] = r.nodes.size();
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << path << " (" << r.format << "): " << r.nodes.size() << " nodes, " << s.elements << " quads, "
              << s.triangles << " triangles, " << s.other << " other cells\n"
              << "  Oddy f_O: avg " << s.oddy_avg << ", median " << s.oddy_median << ", max " << s.oddy_max << "\n"
              << "  scaled Jacobian: min " << s.scaled_jacobian_min << ", avg " << s.scaled_jacobian_avg << "\n"
              << "  angles: min " << s.min_angle_min << " deg, max " << s.max_angle_max << " deg; aspect ratio max "
              << s.aspect_ratio_max << "\n  inverted: " << s.inverted << "\n";
    if (s.triangles) std::cout << "  note: " << s.triangles << " triangles are counted but not measured\n";
  }
  return 0;
}

nlohmann::ordered_json model_json(const Fe_model& fm) {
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
  return j;
}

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
  mo.nseg = nseg;
  return mo;
}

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
  const Fe_model fm = make_pair_model(job, mo);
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
  const Fe_model fm = make_pair_model(job, mo);
  P.done(t, "model built");
  make_dir(dir);
  t = P.begin("CalculiX (ccx) running");
  const Fe_results res = solve_with_calculix(fm, dir);
  const double secs = P.done(t, "CalculiX solved and its results read");
  const Hertz_result& h = res.hertz;
  nlohmann::ordered_json r;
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
  out.open(out_path(dir, "results.json")).write(r.dump(2) + "\n");
  out.commit();
  P.finish("");
  std::cout << "gearquad solve: p_max " << res.p_max << " MPa (Hertz " << h.p_max << "), width " << res.width_fit
            << " mm (Hertz " << 2 * h.half_width << "), von Mises " << res.von_mises_contact << " MPa at the contact, "
            << res.von_mises_fillet[0] << " MPa at the loaded fillet; wrote " << dir << "/results.json\n";
  return 0;
}

// What `mesh` writes and how (--formats, --ascii, --compress, --window).
struct Output_options {
  bool vtu = true, msh = true, svg = true;
  bool formats_given = false; // an explicit --formats draws the SVG at any size
  bool ascii = false, compress = false;
  std::optional<std::array<double, 4>> window;
  Vtu_encoding vtu_encoding() const { return ascii ? Vtu_encoding::ascii : compress ? Vtu_encoding::zlib : Vtu_encoding::raw; }
};

constexpr std::size_t svg_max_elements = 50000;

Output_options output_options(const std::string& formats, bool formats_given, bool ascii, bool compress,
                              const std::string& window) {
  Output_options oo;
  oo.formats_given = formats_given;
  oo.ascii = ascii;
  oo.compress = compress;
  if (ascii && compress) throw Error("--compress applies to the binary .vtu: drop --ascii or --compress");
  if (compress && !zlib_available())
    throw Error("--compress needs zlib: this gearquad was built without it (install zlib1g-dev and rebuild)");
  oo.vtu = oo.msh = oo.svg = false;
  std::size_t p = 0;
  for (;;) {
    const auto e = formats.find(',', p);
    const std::string f = formats.substr(p, e == std::string::npos ? std::string::npos : e - p);
    if (f == "vtu") oo.vtu = true;
    else if (f == "msh") oo.msh = true;
    else if (f == "svg") oo.svg = true;
    else if (f == "inp") throw Error("--formats " + formats + ": 'inp' is the FE model of the pair: use `gearquad model`");
    else throw Error("--formats " + formats + ": unknown format '" + f + "'; use a comma-separated list of vtu, msh, svg");
    if (e == std::string::npos) break;
    p = e + 1;
  }
  if (!window.empty()) {
    std::array<double, 4> w{};
    std::size_t q = 0;
    int k = 0;
    try {
      for (; k < 4; ++k) {
        std::size_t used = 0;
        w[k] = std::stod(window.substr(q), &used);
        q += used;
        if (k < 3) {
          if (q >= window.size() || window[q] != ',') throw std::invalid_argument("comma");
          ++q;
        }
      }
      if (q != window.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw Error("--window " + window + ": give four numbers x0,y0,x1,y1 (mm, the mesh's frame)");
    }
    if (!(w[2] > w[0]) || !(w[3] > w[1])) throw Error("--window " + window + ": needs x1 > x0 and y1 > y0");
    oo.window = w;
    oo.svg = true;
  }
  return oo;
}

std::string megabytes(std::uint64_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return b;
}

int cmd_mesh(const std::string& job_path, const std::string& dir, Overrides o, bool nodes, const std::string& colour,
             bool no_refine, bool no_smooth, const std::string& method, const std::string& compare,
             const Output_options& oo, bool quiet) {
  Progress P("mesh", quiet);
  nlohmann::ordered_json timing;
  auto t = P.begin("reading the job");
  const Job job = read_job(job_path);
  timing["job"] = P.done(t, "job read");
  if (method != "proposed" && method != "argyris") throw Error("--method " + method + ": use proposed or argyris");
  if (!compare.empty() && compare != "argyris") throw Error("--compare " + compare + ": the comparison mesher is argyris");
  o.refine = !no_refine;
  o.smooth = !no_smooth;
  t = P.begin("meshing (base mesh, refinement, smoothing, quality)");
  Mesh_run run = run_mesh(job, o);
  const double pipeline = P.done(t, "pipeline", std::to_string(run.mesh().number_of_faces()) + " elements");
  {
    const Base_mesh_report& br = run.base.report;
    P.line("  base mesh", br.seconds_decomposition + br.seconds_seeding + br.seconds_meshing,
           std::to_string(br.elements) + " elements");
    if (run.refined) P.line("  refinement", run.refined->report.seconds, std::to_string(run.refined->mesh.number_of_faces()) + " elements");
    if (run.smoothing) P.line("  smoothing", run.smoothing->seconds, std::to_string(run.smoothing->sweeps_done) + " sweeps");
  }
  const bool use_argyris = method == "argyris";
  const bool want_comparison = compare == "argyris";
  // The Argyris mesh of the same section with about as many elements as the proposed one,
  // built only when it is the output or the comparison was asked for.
  std::optional<Mesh> argyris;
  std::optional<Quality_summary> argyris_quality;
  if (use_argyris || want_comparison) {
    t = P.begin("Argyris mesh");
    Argyris_options ao;
    ao.elements_per_tooth = std::max<std::size_t>(8, run.mesh().number_of_faces() / run.base.section.size());
    argyris = argyris_mesh(run.base.section, ao);
    argyris_quality = compute_quality(*argyris);
    timing["argyris"] = P.done(t, "Argyris mesh", std::to_string(argyris->number_of_faces()) + " elements");
  }
  const Mesh& mesh = use_argyris ? *argyris : run.mesh();
  const Quality_summary& quality = use_argyris ? *argyris_quality : run.quality;
  t = P.begin("checking the mesh");
  const Validity v = check_mesh(mesh);
  timing["validity"] = P.done(t, "validity checked");
  if (v.inverted || !v.conformal) throw Error("the mesh is invalid: " + v.problem);
  Svg_options so;
  so.draw_nodes = nodes;
  so.window = oo.window;
  if (colour == "auto") so.colouring = use_argyris ? Svg_colouring::quality : run.refined ? Svg_colouring::level : Svg_colouring::patch;
  else if (colour == "patch") so.colouring = Svg_colouring::patch;
  else if (colour == "level") so.colouring = Svg_colouring::level;
  else if (colour == "quality") so.colouring = Svg_colouring::quality;
  else throw Error("--colour " + colour + ": use auto, patch, level or quality");
  const Base_mesh& bm = run.base;
  nlohmann::ordered_json r;
  r["job"] = job_path;
  r["gear"] = o.gear;
  r["method"] = method;
  r["teeth"] = bm.section.size();
  std::size_t nb = 0;
  for (Edge_index e : mesh.edges()) nb += mesh.is_border(e);
  r["mesh"] = {{"nodes", mesh.number_of_vertices()}, {"elements", mesh.number_of_faces()}, {"boundary_edges", nb}};
  r["base_mesh"] = {{"nodes", bm.report.nodes}, {"elements", bm.report.elements}, {"boundary_edges", bm.report.boundary_edges}};
  nlohmann::ordered_json div;
  for (int c = 1; c <= 23; ++c) div["n" + std::to_string(c)] = bm.report.divisions[c];
  r["divisions"] = div;
  const bool explicit_div = job.seeding.explicit_divisions && o.nseg == 0;
  r["seeding"] = explicit_div ? "explicit" : "automatic";
  if (!explicit_div) r["nseg"] = o.nseg > 0 ? o.nseg : job.seeding.nseg;
  r["validity"] = {{"conformal", v.conformal}, {"inverted", v.inverted}, {"hanging_nodes", v.hanging_nodes},
                   {"boundary_loops", v.boundary_loops}, {"euler_characteristic", v.euler_characteristic}};
  r["quality"] = quality_json(quality);
  nlohmann::ordered_json pts;
  for (int i = 1; i <= 16; ++i) pts[point_name(i)] = {bm.decomposition.points[i].x, bm.decomposition.points[i].y};
  r["decomposition"] = {{"points", pts}, {"d_A", bm.decomposition.d_A}, {"q13_guarded", bm.decomposition.q13_guarded}};
  if (run.contact) r["contact"] = contact_json(*run.contact);
  if (use_argyris) r["refinement"] = "none (the Argyris mesh cannot be refined locally)";
  else if (run.refined) r["refinement"] = refinement_json(run);
  else r["refinement"] = no_refine ? "off (--no-refine)" : "no areas in the job";
  if (use_argyris) r["smoothing"] = "none";
  else if (run.smoothing)
    r["smoothing"] = {{"sweeps", run.smoothing->sweeps_done}, {"oddy_avg_by_sweep", run.smoothing->oddy_avg},
                      {"oddy_max_by_sweep", run.smoothing->oddy_max}, {"free_nodes", run.smoothing->free_nodes},
                      {"sliding_nodes", run.smoothing->sliding_nodes}, {"seconds", run.smoothing->seconds}};
  else r["smoothing"] = no_smooth ? "off (--no-smooth)" : "no [smoothing] in the job";
  // The paper's comparison (§5): Argyris f_O over ours, at about the same number of elements.
  if (want_comparison)
    r["comparison"] = {{"argyris", {{"elements", argyris->number_of_faces()}, {"nodes", argyris->number_of_vertices()},
                                    {"oddy_avg", argyris_quality->oddy_avg}, {"oddy_max", argyris_quality->oddy_max}}},
                       {"proposed", {{"elements", run.mesh().number_of_faces()}, {"oddy_avg", run.quality.oddy_avg},
                                     {"oddy_max", run.quality.oddy_max}}},
                       {"oddy_max_ratio", argyris_quality->oddy_max / run.quality.oddy_max},
                       {"oddy_avg_ratio", argyris_quality->oddy_avg / run.quality.oddy_avg}};
  // Every output streamed into its temporary file; all moved into place at the end.
  bool svg = oo.svg;
  if (svg) {
    const std::size_t n = svg_element_count(mesh, so);
    if (n > svg_max_elements && !oo.formats_given) {
      svg = false;
      P.note("mesh.svg not written: " + std::to_string(n) + " elements" + (so.window ? " in the window" : "") +
             " (more than " + std::to_string(svg_max_elements) +
             " make a picture no viewer shows usefully); draw a part with --window x0,y0,x1,y1, or ask for the "
             "whole picture with --formats including svg");
    }
  }
  make_dir(dir);
  Output_files out;
  nlohmann::ordered_json files;
  std::vector<std::string> written;
  auto write = [&](const std::string& name, const std::string& key, const std::string& format, auto&& fn) {
    const auto tw = P.begin("writing " + name);
    Sink& s = out.open(out_path(dir, name.c_str()));
    fn(s);
    const std::uint64_t bytes = s.position();
    timing[key] = P.done(tw, "wrote " + name, megabytes(bytes) + ", " + format);
    files[name] = {{"format", format}, {"bytes", bytes}};
    written.push_back(name);
  };
  const Vtu_encoding enc = oo.vtu_encoding();
  if (oo.vtu)
    write("mesh.vtu", "write_vtu",
          enc == Vtu_encoding::ascii ? "VTK XML ASCII" : enc == Vtu_encoding::zlib ? "VTK XML appended, zlib" : "VTK XML appended, raw",
          [&](Sink& s) { write_vtu(s, mesh, enc); });
  if (oo.msh)
    write("mesh.msh", "write_msh", oo.ascii ? "Gmsh 4.1 ASCII" : "Gmsh 4.1 binary", [&](Sink& s) { write_msh(s, mesh, !oo.ascii); });
  if (svg) write("mesh.svg", "write_svg", "SVG", [&](Sink& s) { write_svg(s, mesh, so); });
  const Base_mesh_report& br = bm.report;
  const double in_pipeline = br.seconds_decomposition + br.seconds_seeding + br.seconds_meshing +
                             (run.refined ? run.refined->report.seconds : 0.0) + (run.smoothing ? run.smoothing->seconds : 0.0);
  nlohmann::ordered_json ts = {{"decomposition", br.seconds_decomposition}, {"seeding", br.seconds_seeding},
                               {"meshing", br.seconds_meshing},
                               {"refinement", run.refined ? run.refined->report.seconds : 0.0},
                               {"smoothing", run.smoothing ? run.smoothing->seconds : 0.0},
                               {"contact_areas_quality", std::max(0.0, pipeline - in_pipeline)}};
  for (auto& kv : timing.items()) ts[kv.key()] = kv.value();
  ts["total"] = P.elapsed();
  r["timing_s"] = ts;
  r["files"] = files;
  write("report.json", "report", "JSON", [&](Sink& s) { s.write(r.dump(2) + "\n"); });
  t = P.begin("moving the files into place");
  out.commit();
  P.done(t, "files in place");
  P.finish(std::to_string(mesh.number_of_faces()) + " elements");
  std::cout << "gearquad mesh: gear " << o.gear << ", " << bm.section.size() << " teeth: " << mesh.number_of_faces()
            << " elements, " << mesh.number_of_vertices() << " nodes";
  if (use_argyris) std::cout << " (Argyris)";
  else if (run.refined) std::cout << " (base " << bm.report.elements << " elements, refined in " << run.areas.size() << " areas)";
  std::cout << "; f_O avg " << quality.oddy_avg << ", max " << quality.oddy_max;
  std::cout << "; wrote " << dir << "/{";
  for (std::size_t i = 0; i < written.size(); ++i) std::cout << (i ? "," : "") << written[i];
  std::cout << "}\n";
  return 0;
}

} // namespace
} // namespace gearquad::cli

int main(int argc, char** argv) {
  using namespace gearquad;
  using namespace gearquad::cli;
  reexec_with_huge_pages(argv);
  CLI::App app{"gearquad: locally refined quadrilateral finite element meshes of gears\n"
               "(Roda-Casanova & Sanchez-Marin). Every command reads a TOML job file; see data/."};
  app.require_subcommand(1);
  std::string job, dir;
  Overrides o;

  auto* geo = app.add_subcommand("geometry", "Tooth section geometry: boundary.csv, points.csv, section.svg");
  int samples = 64;
  geo->add_option("job", job, "Job file (TOML)")->required();
  geo->add_option("-o,--output", dir, "Output directory (created if missing)")->required();
  geo->add_option("--gear", o.gear, "Gear of a pair: 1 (driving) or 2")->check(CLI::Range(1, 2));
  geo->add_option("--teeth", o.teeth, "Teeth in the section (1..z), overrides section.teeth");
  geo->add_option("--samples", samples, "Sampled segments per curve in boundary.csv");

  auto* mesh = app.add_subcommand("mesh", "Mesh one gear of the job: base mesh (decomposition, seeds, transfinite "
                                          "interpolation), local refinement and smoothing when the job asks for them; "
                                          "mesh.vtu, mesh.msh, mesh.svg, report.json");
  bool nodes = false, no_refine = false, no_smooth = false;
  std::string colour = "auto";
  mesh->add_option("job", job, "Job file (TOML)")->required();
  mesh->add_option("-o,--output", dir, "Output directory (created if missing)")->required();
  mesh->add_option("--gear", o.gear, "Gear of a pair: 1 (driving) or 2")->check(CLI::Range(1, 2));
  mesh->add_option("--teeth", o.teeth, "Teeth in the section (1..z), overrides section.teeth");
  mesh->add_option("--nseg", o.nseg, "Automatic seeding with this nseg (§3.3), overrides the job's mesh settings")
      ->check(CLI::PositiveNumber);
  mesh->add_flag("--nodes", nodes, "Draw the nodes in mesh.svg");
  mesh->add_option("--colour", colour, "Colour elements in mesh.svg: auto (level when refined, else patch), patch, level or quality");
  mesh->add_flag("--no-refine", no_refine, "Skip local refinement even when the job asks for it");
  mesh->add_flag("--no-smooth", no_smooth, "Skip smoothing even when the job asks for it");
  std::string method = "proposed";
  mesh->add_option("--method", method, "proposed (the paper's procedure) or argyris (the comparison mesh of §5, "
                                       "with about as many elements as the proposed one)");
  std::string compare, formats = "vtu,msh,svg", window;
  bool ascii = false, compress = false, quiet = false;
  mesh->add_option("--compare", compare, "argyris: also build the Argyris mesh with about as many elements and report "
                                         "the f_O ratios (report.json 'comparison')");
  auto* formats_opt = mesh->add_option("--formats", formats, "Comma-separated outputs among vtu, msh, svg (default: all "
                                                             "three; the SVG is skipped above 50,000 elements unless "
                                                             "svg is listed here)");
  mesh->add_flag("--ascii", ascii, "ASCII .vtu and .msh (default: binary: VTK appended raw data, Gmsh 4.1 binary)");
  mesh->add_flag("--compress", compress, "zlib-compressed .vtu (binary only)");
  mesh->add_option("--window", window, "Draw only x0,y0,x1,y1 (mm) in mesh.svg");
  mesh->add_flag("-q,--quiet", quiet, "No progress or notes on stderr");

  auto* model = app.add_subcommand("model", "Finite element model of the job's pair: model.inp (Abaqus or CalculiX), meshes, report.json");
  auto* solve = app.add_subcommand("solve", "Write the CalculiX model, run ccx, read the results: results.json, pressure.csv, "
                                            "pressure.svg, von_mises.svg");
  std::string dialect = "calculix", fe_method = "proposed";
  double penalty = -1, friction = -1;
  for (auto* c : {model, solve}) {
    c->add_option("job", job, "Job file (TOML) with [gear1], [gear2], [pair], [material]")->required();
    c->add_option("-o,--output", dir, "Output directory (created if missing)")->required();
    c->add_option("--method", fe_method, "Meshes: proposed or argyris");
    c->add_option("--penalty", penalty, "Contact stiffness of the linear pressure-overclosure law, MPa/mm "
                                        "(default: model.penalty of the job, else 1e8)");
    c->add_option("--friction", friction, "Coulomb friction coefficient (default: model.friction, else 0 = frictionless)");
    c->add_option("--nseg", o.nseg, "Automatic seeding with this nseg")->check(CLI::PositiveNumber);
    c->add_flag("--no-refine", no_refine, "Uniform meshes: no local refinement (the paper's Reference model with --nseg 32)");
    c->add_flag("--no-smooth", no_smooth, "No smoothing");
    c->add_flag("--ascii", ascii, "ASCII mesh_gear*.vtu (default: binary, VTK appended raw data)");
    c->add_flag("--compress", compress, "zlib-compressed mesh_gear*.vtu");
    c->add_flag("-q,--quiet", quiet, "No progress on stderr");
  }
  model->add_option("--dialect", dialect, "abaqus or calculix");

  auto* qual = app.add_subcommand("quality", "Quality of any quad mesh: .msh (Gmsh 4.1/2.2 ASCII), .inp, .vtu");
  std::string mesh_file, elements_csv;
  bool as_json = false;
  qual->add_option("mesh", mesh_file, "Mesh file")->required();
  qual->add_flag("--json", as_json, "Print the summary as JSON");
  qual->add_option("--elements", elements_csv, "Also write per-element metrics to this CSV");

  auto* sweep = app.add_subcommand("sweep", "Decomposition and base mesh over parameter ranges; writes a CSV");
  std::vector<std::string> vary;
  std::string csv;
  int jobs = 0;
  sweep->add_option("job", job, "Job file (TOML) with the base parameters")->required();
  sweep->add_option("--vary", vary,
                    "NAME=FROM:TO:STEP, repeatable; NAME one of pressure_angle, pressure_angle_left, "
                    "pressure_angle_right, teeth (z), profile_shift, fillet_radius_coef, fillet_radius_coef_left, "
                    "fillet_radius_coef_right, section_teeth, nseg")
      ->required();
  sweep->add_option("-o,--output", csv, "CSV file to write")->required();
  sweep->add_option("--jobs", jobs, "Worker threads (default: all cores)");
  sweep->add_option("--gear", o.gear, "Gear of a pair: 1 or 2")->check(CLI::Range(1, 2));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*geo) return cmd_geometry(job, dir, o, samples);
    if (*mesh)
      return cmd_mesh(job, dir, o, nodes, colour, no_refine, no_smooth, method, compare,
                      output_options(formats, formats_opt->count() > 0, ascii, compress, window), quiet);
    const Vtu_encoding enc = output_options("vtu", false, ascii, compress, "").vtu_encoding();
    if (*qual) return cmd_quality(mesh_file, as_json, elements_csv);
    if (*model) return cmd_model(job, dir, dialect, fe_method, penalty, friction, o.nseg, !no_refine, !no_smooth, enc, quiet);
    if (*solve) return cmd_solve(job, dir, fe_method, penalty, friction, o.nseg, !no_refine, !no_smooth, enc, quiet);
    if (*sweep) return run_sweep(job, vary, csv, jobs, o.gear);
  } catch (const std::exception& e) {
    std::cerr << "gearquad: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
