// The gearquad command-line program.
#include "cli_common.h"
#include "cmd_cycle.h"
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
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

int main(int argc, char** argv) {
  using namespace gearquad;
  using namespace gearquad::cli;
  reexec_with_huge_pages(argc, argv);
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
  geo->add_option("--teeth", o.teeth, "Teeth in the section (1..z), overrides section.teeth")->check(CLI::Range(1, 10000));
  geo->add_option("--samples", samples, "Sampled segments per curve in boundary.csv")->check(CLI::Range(2, 100000));

  auto* mesh = app.add_subcommand("mesh", "Mesh one gear of the job: base mesh (decomposition, seeds, transfinite "
                                          "interpolation), local refinement and smoothing when the job asks for them; "
                                          "mesh.vtu, mesh.msh, mesh.svg, report.json");
  bool nodes = false, no_refine = false, no_smooth = false;
  std::string colour = "auto";
  mesh->add_option("job", job, "Job file (TOML)")->required();
  mesh->add_option("-o,--output", dir, "Output directory (created if missing)")->required();
  mesh->add_option("--gear", o.gear, "Gear of a pair: 1 (driving) or 2")->check(CLI::Range(1, 2));
  mesh->add_option("--teeth", o.teeth, "Teeth in the section (1..z), overrides section.teeth")->check(CLI::Range(1, 10000));
  mesh->add_option("--nseg", o.nseg, "Automatic seeding with this nseg (§3.3), overrides the job's mesh settings")
      ->check(CLI::Range(1, 1000));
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
  std::string driving_flanks; // empty: the job's [pair] driving_flanks
  for (auto* c : {model, solve}) {
    c->add_option("job", job, "Job file (TOML) with [gear1], [gear2], [pair], [material]")->required();
    c->add_option("-o,--output", dir, "Output directory (created if missing)")->required();
    c->add_option("--method", fe_method, "Meshes: proposed or argyris");
    c->add_option("--penalty", penalty, "Contact stiffness of the linear pressure-overclosure law, MPa/mm "
                                        "(default: model.penalty of the job, else " + [] { std::ostringstream o; o << Contact_law{}.penalty; return o.str(); }() + ")");
    c->add_option("--friction", friction, "Coulomb friction coefficient (default: model.friction, else 0 = frictionless)");
    c->add_option("--nseg", o.nseg, "Automatic seeding with this nseg")->check(CLI::Range(1, 1000));
    c->add_flag("--no-refine", no_refine, "Uniform meshes: no local refinement (the paper's Reference model with --nseg 32)");
    c->add_flag("--no-smooth", no_smooth, "No smoothing");
    c->add_flag("--ascii", ascii, "ASCII mesh_gear*.vtu (default: binary, VTK appended raw data)");
    c->add_flag("--compress", compress, "zlib-compressed mesh_gear*.vtu");
    c->add_flag("-q,--quiet", quiet, "No progress on stderr");
    c->add_option("--driving-flanks", driving_flanks,
                  "right or left: the flanks of gear 1 that drive (overrides [pair] driving_flanks; left: gear 1 turns "
                  "counter-clockwise, modelled as the pair's mirror image)")
        ->check(CLI::IsMember({"right", "left"}));
  }
  model->add_option("--dialect", dialect, "abaqus or calculix");
  Solve_options so;
  solve->add_option("--ccx", so.ccx, "The CalculiX program: a name on PATH or a path (default: ccx)");
  solve->add_option("--threads", so.threads, "Threads for ccx (OMP_NUM_THREADS, CCX_NPROC_EQUATION_SOLVER; default 1)")
      ->check(CLI::Range(1, 1024));
  solve->add_flag("--verify", so.verify, "Solve again with one more level at every contact and at the fillet areas "
                                         "(in OUTPUT/verify) and report the change of each figure (results.json "
                                         "'verify'); changes above 1 % are flagged");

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
  sweep->add_option("--jobs", jobs, "Worker threads (default: all cores)")->check(CLI::Range(0, 256));
  sweep->add_option("--gear", o.gear, "Gear of a pair: 1 or 2")->check(CLI::Range(1, 2));

  // gearquad cycle (cmd_cycle.cpp)
  Cycle_args cycle_args;
  auto* cycle = add_cycle_command(app, cycle_args);

  app.set_version_flag("--version", std::string("gearquad ") + gearquad::version());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print and exit 0; every usage error is exit status 1 with CLI11's message.
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 1;
  }
  try {
    if (*geo) return cmd_geometry(job, dir, o, samples);
    if (*mesh)
      return cmd_mesh(job, dir, o, nodes, colour, no_refine, no_smooth, method, compare,
                      output_options(formats, formats_opt->count() > 0, ascii, compress, window), quiet);
    const Vtu_encoding enc = output_options("vtu", false, ascii, compress, "").vtu_encoding();
    if (*qual) return cmd_quality(mesh_file, as_json, elements_csv);
    if (*model) return cmd_model(job, dir, dialect, fe_method, penalty, friction, o.nseg, !no_refine, !no_smooth, enc, quiet, driving_flanks);
    if (*solve) return cmd_solve(job, dir, fe_method, penalty, friction, o.nseg, !no_refine, !no_smooth, enc, quiet, so, driving_flanks);
    if (*sweep) return run_sweep(job, vary, csv, jobs, o.gear);
    if (*cycle) return cmd_cycle(cycle_args);
  } catch (const std::exception& e) {
    std::cerr << "gearquad: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

