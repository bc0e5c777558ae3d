// gearquad geometry and mesh: one gear of a job through the pipeline, and its outputs.
// The gearquad command-line program.
#include "cli_common.h"
#include "report_json.h"
#include "detail/side_work.h"
#include "huge_pages.h"
#include "progress.h"

#include "gearquad/argyris.h"
#include "gearquad/error.h"
#include "gearquad/version.h"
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
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

namespace gearquad::cli {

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

namespace {
constexpr std::size_t svg_max_elements = 50000;

std::string megabytes(std::uint64_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return b;
}

} // namespace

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

namespace {

// What the mesh command meshed: the job, the pipeline's run and, when asked for, the Argyris
// mesh of the same section; mesh() and quality() are the output's.
struct Meshed {
  Job job;
  Mesh_run run;
  double pipeline_s = 0;
  bool use_argyris = false, want_comparison = false;
  std::optional<Mesh> argyris;
  std::optional<Quality_summary> argyris_quality;
  const Mesh& mesh() const { return use_argyris ? *argyris : run.mesh(); }
  const Quality_summary& quality() const { return use_argyris ? *argyris_quality : run.quality; }
};

// Phase 1: the job read and meshed (and the Argyris mesh if it is the output or the comparison).
Meshed mesh_job(const std::string& job_path, Overrides& o, bool no_refine, bool no_smooth, const std::string& method,
                const std::string& compare, bool quiet, Progress& P, nlohmann::ordered_json& timing) {
  auto t = P.begin("reading the job");
  // A left-driving pair job is meshed as its mirror image, as `model` does (job.h).
  Meshed m{driving_frame_job(read_job(job_path)), {}, 0, false, false, {}, {}};
  timing["job"] = P.done(t, "job read");
  if (m.job.mirrored && !quiet)
    std::fprintf(stderr, "gearquad: mesh: gear 1 drives through its left flanks ([pair] driving_flanks): the meshes are of the "
                         "pair's mirror image (x -> -x), contact and loaded fillets on its right flanks (frame \"mirrored\")\n");
  if (method != "proposed" && method != "argyris") throw Error("--method " + method + ": use proposed or argyris");
  if (!compare.empty() && compare != "argyris") throw Error("--compare " + compare + ": the comparison mesher is argyris");
  o.refine = !no_refine;
  o.smooth = !no_smooth;
  t = P.begin("meshing (base mesh, refinement, smoothing, quality)");
  o.progress = P.stage_callback(); // each stage printed as it ends
  m.run = run_mesh(m.job, o);
  for (const std::string& w : m.run.base.report.warnings) std::fprintf(stderr, "gearquad: warning: %s\n", w.c_str());
  m.pipeline_s = P.done(t, "pipeline", std::to_string(m.run.mesh().number_of_faces()) + " elements");
  m.use_argyris = method == "argyris";
  m.want_comparison = compare == "argyris";
  // The Argyris mesh of the same section with about as many elements as the proposed one,
  // built only when it is the output or the comparison was asked for.
  if (m.use_argyris || m.want_comparison) {
    t = P.begin("Argyris mesh");
    Argyris_options ao;
    ao.elements_per_tooth = std::max<std::size_t>(8, m.run.mesh().number_of_faces() / m.run.base.section.size());
    m.argyris = argyris_mesh(m.run.base.section, ao);
    m.argyris_quality = compute_quality(*m.argyris);
    timing["argyris"] = P.done(t, "Argyris mesh", std::to_string(m.argyris->number_of_faces()) + " elements");
  }
  return m;
}

struct Checked { Validity validity; Shape_floor shape; };

// Phase 2: validity and shape floor of the output mesh; throws, naming the stage that made it,
// when the mesh is invalid or below the floor.
Checked check_output_mesh(const Meshed& m, int gear, Progress& P, nlohmann::ordered_json& timing) {
  const Mesh& mesh = m.mesh();
  const auto t = P.begin("checking the mesh");
  // The shape floor only reads the mesh: measured on a second thread beside the validity check
  // (detail::Side_work) for meshes large enough to pay the thread. Its error is kept and thrown
  // only once the mesh is known valid, so an invalid mesh is reported as such first.
  Shape_floor shape;
  std::exception_ptr shape_error;
  auto measure_shape = [&](const Stage_progress&) {
    try {
      shape = check_shape_floor(mesh);
    } catch (...) {
      shape_error = std::current_exception();
    }
  };
  std::optional<detail::Side_work> shape_work;
  if (mesh.number_of_faces() >= 50000) shape_work.emplace(Stage_progress{}, measure_shape);
  const Validity v = check_mesh(mesh, m.quality()); // its inverted quads counted by compute_quality
  if (shape_work) shape_work->join();
  else measure_shape({});
  timing["validity"] = P.done(t, "validity checked");
  const Mesh_run& run = m.run;
  if (v.inverted || !v.conformal) {
    const bool base_ok = !m.use_argyris && run.refined && [&] { const Validity b = check_mesh(run.base.mesh); return b.conformal && !b.inverted; }();
    throw Error("gear " + std::to_string(gear) + ": the mesh is invalid: " + v.problem +
                (base_ok ? " (the base mesh is valid: the refinement made them; --no-refine meshes this gear)" : ""));
  }
  // No element below the shape floor at exit 0: say which stage made it.
  if (shape_error) std::rethrow_exception(shape_error);
  if (shape.below) {
    const std::string counts = "try another mesh.nseg, leave out mesh.counts_per_nseg, or give mesh.divisions";
    std::string why;
    if (m.use_argyris) why = "the Argyris mesh's counts make it; use the proposed method";
    else if (run.refined && check_shape_floor(run.base.mesh).below == 0) // smoothing moved the refined mesh's nodes only
      why = "the base mesh is above the floor and the refinement or smoothing made it (--no-refine meshes this gear)";
    else if (run.smoothing && !run.refined) why = "the base mesh or its smoothing made it (try --no-smooth), or " + counts;
    else why = "the base mesh's counts make it: " + counts;
    throw Error("gear " + std::to_string(gear) + ": " + shape.problem + "; " + why);
  }
  return {v, shape};
}

Svg_options svg_options(const Meshed& m, bool nodes, const std::string& colour, const Output_options& oo) {
  Svg_options so;
  so.draw_nodes = nodes;
  so.window = oo.window;
  if (colour == "auto") so.colouring = m.use_argyris ? Svg_colouring::quality : m.run.refined ? Svg_colouring::level : Svg_colouring::patch;
  else if (colour == "patch") so.colouring = Svg_colouring::patch;
  else if (colour == "level") so.colouring = Svg_colouring::level;
  else if (colour == "quality") so.colouring = Svg_colouring::quality;
  else throw Error("--colour " + colour + ": use auto, patch, level or quality");
  return so;
}

// Phase 3: report.json's content without its timing and files.
nlohmann::ordered_json mesh_report(const Meshed& m, const Checked& c, const std::string& job_path, const Overrides& o,
                                   const std::string& method, bool no_refine, bool no_smooth) {
  const Mesh& mesh = m.mesh();
  const Mesh_run& run = m.run;
  const Base_mesh& bm = run.base;
  const Validity& v = c.validity;
  const Shape_floor& shape = c.shape;
  nlohmann::ordered_json r;
  r["gearquad_version"] = version();
  r["job"] = job_path;
  r["gear"] = o.gear;
  r["tooth"] = bm.section.tooth.description; // for profile CSVs with profile_fit: the fit's RMS and maximum deviation
  r["method"] = method;
  if (m.job.mirrored) r["frame"] = "mirrored: the job's pair mirrored x -> -x (gear 1 drives through its left flanks)";
  r["teeth"] = bm.section.size();
  std::size_t nb = 0;
  for (Edge_index e : mesh.edges()) nb += mesh.is_border(e);
  r["mesh"] = {{"nodes", mesh.number_of_vertices()}, {"elements", mesh.number_of_faces()}, {"boundary_edges", nb}};
  r["base_mesh"] = {{"nodes", bm.report.nodes}, {"elements", bm.report.elements}, {"boundary_edges", bm.report.boundary_edges}};
  nlohmann::ordered_json div;
  for (int k = 1; k <= 23; ++k) div["n" + std::to_string(k)] = bm.report.divisions[k];
  r["divisions"] = div;
  const bool explicit_div = m.job.seeding.explicit_divisions && o.nseg == 0;
  r["seeding"] = explicit_div ? "explicit" : "automatic";
  if (!explicit_div) r["nseg"] = bm.report.nseg;
  if (!bm.report.warnings.empty()) r["warnings"] = bm.report.warnings;
  r["validity"] = {{"conformal", v.conformal}, {"inverted", v.inverted}, {"hanging_nodes", v.hanging_nodes},
                   {"boundary_loops", v.boundary_loops}, {"euler_characteristic", v.euler_characteristic},
                   {"scaled_jacobian_min", shape.scaled_jacobian}, {"scaled_jacobian_floor", scaled_jacobian_floor},
                   {"edge_ratio_min", shape.edge_ratio}, {"edge_ratio_floor", edge_ratio_floor}};
  r["quality"] = quality_json(m.quality());
  nlohmann::ordered_json pts;
  for (int i = 1; i <= 16; ++i) pts[point_name(i)] = {bm.decomposition.points[i].x, bm.decomposition.points[i].y};
  r["decomposition"] = {{"points", pts}, {"d_A", bm.decomposition.d_A}, {"q13_guarded", bm.decomposition.q13_guarded}};
  if (run.contact) r["contact"] = contact_json(*run.contact);
  if (m.use_argyris) r["refinement"] = "none (the Argyris mesh cannot be refined locally)";
  else if (run.refined) r["refinement"] = refinement_json(run);
  else r["refinement"] = no_refine ? "off (--no-refine)" : "no areas in the job";
  if (m.use_argyris) r["smoothing"] = "none";
  else if (run.smoothing) {
    const Smoothing_report& s = *run.smoothing;
    r["smoothing"] = {{"sweeps", s.sweeps_done}, {"oddy_avg_by_sweep", s.oddy_avg}, {"oddy_max_by_sweep", s.oddy_max},
                      {"global_steps", s.global_steps_done}, {"free_nodes", s.free_nodes}, {"sliding_nodes", s.sliding_nodes},
                      {"seconds", s.seconds}};
    if (s.global_steps_done > 0) { // after the sweeps' last entry
      r["smoothing"]["oddy_avg_after_global"] = s.oddy_avg_global;
      r["smoothing"]["oddy_max_after_global"] = s.oddy_max_global;
    }
  }
  else r["smoothing"] = no_smooth ? "off (--no-smooth)" : "off";
  // The paper's comparison (§5): Argyris f_O over ours, at about the same number of elements.
  if (m.want_comparison)
    r["comparison"] = {{"argyris", {{"elements", m.argyris->number_of_faces()}, {"nodes", m.argyris->number_of_vertices()},
                                    {"oddy_avg", m.argyris_quality->oddy_avg}, {"oddy_max", m.argyris_quality->oddy_max}}},
                       {"proposed", {{"elements", run.mesh().number_of_faces()}, {"oddy_avg", run.quality.oddy_avg},
                                     {"oddy_max", run.quality.oddy_max}}},
                       {"oddy_max_ratio", m.argyris_quality->oddy_max / run.quality.oddy_max},
                       {"oddy_avg_ratio", m.argyris_quality->oddy_avg / run.quality.oddy_avg}};
  return r;
}

// Phase 4's file writer: each output streamed into its temporary file (moved into place by
// commit()), its time and size recorded.
struct Mesh_writer {
  Progress& P;
  const std::string& dir;
  nlohmann::ordered_json& timing;
  Output_files out;
  nlohmann::ordered_json files;
  std::vector<std::string> written;

  template <class Fn> void write(const std::string& name, const std::string& key, const std::string& format, Fn&& fn) {
    const auto tw = P.begin("writing " + name);
    Sink& s = out.open(out_path(dir, name.c_str()));
    fn(s);
    const std::uint64_t bytes = s.position();
    timing[key] = P.done(tw, "wrote " + name, megabytes(bytes) + ", " + format);
    files[name] = {{"format", format}, {"bytes", bytes}};
    written.push_back(name);
  }
};

// Phase 4: mesh.vtu, mesh.msh and mesh.svg as asked (the SVG left out above svg_max_elements
// unless --formats names it).
void write_mesh_files(Mesh_writer& w, const Mesh& mesh, const Output_options& oo, const Svg_options& so) {
  Progress& P = w.P;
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
  make_dir(w.dir);
  const Vtu_encoding enc = oo.vtu_encoding();
  const std::string vtu_format =
      enc == Vtu_encoding::ascii ? "VTK XML ASCII" : enc == Vtu_encoding::zlib ? "VTK XML appended, zlib" : "VTK XML appended, raw";
  const std::string msh_format = oo.ascii ? "Gmsh 4.1 ASCII" : "Gmsh 4.1 binary";
  if (oo.vtu && oo.msh && detail::Side_work::parallel()) {
    // The two files do not depend on each other: mesh.msh on a second thread beside mesh.vtu
    // (both only read the mesh; detail::Side_work). Reported as one after the other.
    Sink& sv = w.out.open(out_path(w.dir, "mesh.vtu"));
    Sink& sm = w.out.open_also(out_path(w.dir, "mesh.msh"));
    double secs_msh = 0;
    detail::Side_work msh_work({}, [&](const Stage_progress&) {
      const auto t0 = std::chrono::steady_clock::now();
      write_msh(sm, mesh, !oo.ascii);
      secs_msh = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    });
    const auto tv = P.begin("writing mesh.vtu");
    write_vtu(sv, mesh, enc);
    w.timing["write_vtu"] = P.done(tv, "wrote mesh.vtu", megabytes(sv.position()) + ", " + vtu_format);
    msh_work.join(); // rethrows the writer's error
    P.line("wrote mesh.msh", secs_msh, megabytes(sm.position()) + ", " + msh_format);
    w.timing["write_msh"] = secs_msh;
    w.files["mesh.vtu"] = {{"format", vtu_format}, {"bytes", sv.position()}};
    w.files["mesh.msh"] = {{"format", msh_format}, {"bytes", sm.position()}};
    w.written.push_back("mesh.vtu");
    w.written.push_back("mesh.msh");
  } else {
    if (oo.vtu) w.write("mesh.vtu", "write_vtu", vtu_format, [&](Sink& s) { write_vtu(s, mesh, enc); });
    if (oo.msh) w.write("mesh.msh", "write_msh", msh_format, [&](Sink& s) { write_msh(s, mesh, !oo.ascii); });
  }
  if (svg) w.write("mesh.svg", "write_svg", "SVG", [&](Sink& s) { write_svg(s, mesh, so); });
}

// report.json's timing_s: the pipeline's stages, then the command's own.
nlohmann::ordered_json timing_json(const Meshed& m, const nlohmann::ordered_json& timing, double total) {
  const Mesh_run& run = m.run;
  const Base_mesh_report& br = run.base.report;
  const double in_pipeline = br.seconds_decomposition + br.seconds_seeding + br.seconds_meshing +
                             (run.refined ? run.refined->report.seconds : 0.0) + (run.smoothing ? run.smoothing->seconds : 0.0);
  nlohmann::ordered_json ts = {{"decomposition", br.seconds_decomposition}, {"seeding", br.seconds_seeding},
                               {"meshing", br.seconds_meshing},
                               {"refinement", run.refined ? run.refined->report.seconds : 0.0},
                               {"smoothing", run.smoothing ? run.smoothing->seconds : 0.0},
                               {"contact_areas_quality", std::max(0.0, m.pipeline_s - in_pipeline)}};
  for (auto& kv : timing.items()) ts[kv.key()] = kv.value();
  ts["total"] = total;
  return ts;
}

// The command's closing line on stdout.
void print_summary(const Meshed& m, int gear, const std::string& dir, const std::vector<std::string>& written) {
  const Mesh& mesh = m.mesh();
  const Base_mesh& bm = m.run.base;
  std::cout << "gearquad mesh: gear " << gear << ", " << bm.section.size() << " teeth: " << mesh.number_of_faces()
            << " elements, " << mesh.number_of_vertices() << " nodes";
  if (m.use_argyris) std::cout << " (Argyris)";
  else if (m.run.refined) std::cout << " (base " << bm.report.elements << " elements, refined in " << m.run.areas.size() << " areas)";
  std::cout << "; f_O avg " << m.quality().oddy_avg << ", max " << m.quality().oddy_max;
  std::cout << "; wrote " << dir << "/{";
  for (std::size_t i = 0; i < written.size(); ++i) std::cout << (i ? "," : "") << written[i];
  std::cout << "}\n";
}

} // namespace

int cmd_mesh(const std::string& job_path, const std::string& dir, Overrides o, bool nodes, const std::string& colour,
             bool no_refine, bool no_smooth, const std::string& method, const std::string& compare,
             const Output_options& oo, bool quiet) {
  Progress P("mesh", quiet);
  nlohmann::ordered_json timing;
  const Meshed m = mesh_job(job_path, o, no_refine, no_smooth, method, compare, quiet, P, timing);
  const Checked c = check_output_mesh(m, o.gear, P, timing);
  const Svg_options so = svg_options(m, nodes, colour, oo);
  nlohmann::ordered_json r = mesh_report(m, c, job_path, o, method, no_refine, no_smooth);
  Mesh_writer w{P, dir, timing, {}, {}, {}};
  write_mesh_files(w, m.mesh(), oo, so);
  r["timing_s"] = timing_json(m, timing, P.elapsed());
  r["files"] = w.files;
  w.write("report.json", "report", "JSON", [&](Sink& s) { s.write(r.dump(2) + "\n"); });
  const auto t = P.begin("moving the files into place");
  w.out.commit();
  P.done(t, "files in place");
  P.finish(std::to_string(m.mesh().number_of_faces()) + " elements");
  print_summary(m, o.gear, dir, w.written);
  return 0;
}

} // namespace gearquad::cli
