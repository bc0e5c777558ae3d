// gearquad cycle: positions of the pair over the mesh cycle, each solved with CalculiX; the
// transmission error, load sharing, mesh stiffness, contact and root stress against position.
#include "cmd_cycle.h"
#include "cli_common.h"

#include "gearquad/cycle.h"
#include "gearquad/error.h"
#include "gearquad/version.h"
#include "gearquad/writers.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace gearquad::cli {

CLI::App* add_cycle_command(CLI::App& app, Cycle_args& a) {
  auto* c = app.add_subcommand("cycle", "The pair through the mesh cycle: a CalculiX solve at each position; cycle.csv, "
                                        "cycle.json, transmission error, load sharing, pressure and root stress pictures, cycle.pvd");
  c->add_option("job", a.job, "Job file (TOML) describing a pair (not with --collect)");
  c->add_option("-o,--output", a.dir, "Output directory (positions in DIR/pos_XXX)");
  c->add_option("--positions", a.positions, "Number of positions (default 24: one pitch and a margin)")->check(CLI::Range(1, 10000));
  c->add_option("--from", a.from, "Gear-1 rotation of the first position, deg (as [refinement] rotation)");
  c->add_option("--to", a.to, "Gear-1 rotation of the last position, deg");
  c->add_option("--jobs", a.jobs, "Positions solved at the same time")->check(CLI::Range(1, 256));
  c->add_option("--threads", a.threads, "Threads of each ccx run")->check(CLI::Range(1, 256));
  c->add_option("--open-gap", a.open_gap,
                 "Flank pairs meshing with an unloaded gap up to this (mm) get contact pairs, open at the start "
                 "(default: one pair's approach at the whole load and 10 N/(mm um); 0: touching pairs only)")
      ->check(CLI::Range(0.0, 1e6));
  c->add_option("--ccx", a.ccx, "CalculiX program (name on PATH or path)");
  c->add_flag("--job-contact", a.job_contact,
              "Keep the job's [model] contact_level/contact_radius circle instead of the automatic contact refinement");
  c->add_flag("--quiet", a.quiet, "Print nothing but errors");
  c->add_option("--driving-flanks", a.driving_flanks,
                "right or left: the flanks of gear 1 that drive (overrides [pair] driving_flanks; left: gear 1 turns "
                "counter-clockwise, run as the pair's mirror image)")
      ->check(CLI::IsMember({"right", "left"}));
  c->add_flag("--plan", a.plan,
              "Write one CalculiX deck per position, tasks.txt, run_parallel.sh (GNU parallel) and cycle.sbatch (Slurm array) "
              "instead of solving");
  c->add_option("--collect", a.collect, "Read the results of a plan's positions in DIR (solved elsewhere) and write the cycle's outputs there");
  return c;
}

namespace {

// The plan's settings, so that --collect DIR rebuilds the same models.
std::string plan_json(const Cycle_args& a) {
  nlohmann::ordered_json j = {{"gearquad_version", version()},
                              {"job", std::filesystem::absolute(a.job).lexically_normal().string()},
                              {"positions", a.positions}, {"threads", a.threads}, {"ccx", a.ccx}, {"job_contact", a.job_contact}};
  j["from"] = a.from ? nlohmann::ordered_json(*a.from) : nlohmann::ordered_json(nullptr);
  j["to"] = a.to ? nlohmann::ordered_json(*a.to) : nlohmann::ordered_json(nullptr);
  j["open_gap"] = a.open_gap ? nlohmann::ordered_json(*a.open_gap) : nlohmann::ordered_json(nullptr);
  if (!a.driving_flanks.empty()) j["driving_flanks"] = a.driving_flanks;
  return j.dump(2) + "\n";
}

Cycle_args from_plan(const Cycle_args& given) {
  const std::string path = given.collect + "/plan.json";
  std::ifstream in(path);
  if (!in) throw Error("--collect " + given.collect + ": no plan.json there (made by gearquad cycle JOB -o DIR --plan)");
  nlohmann::json j;
  try {
    in >> j;
    Cycle_args a = given;
    a.dir = given.collect;
    a.job = j.at("job").get<std::string>();
    a.positions = j.at("positions").get<int>();
    a.threads = j.at("threads").get<int>();
    a.ccx = j.at("ccx").get<std::string>();
    a.job_contact = j.at("job_contact").get<bool>();
    if (!j.at("from").is_null()) a.from = j.at("from").get<double>();
    if (!j.at("to").is_null()) a.to = j.at("to").get<double>();
    // Plans from before open contacts: touching pairs only, as they were planned.
    a.driving_flanks = j.value("driving_flanks", std::string());
    a.open_gap = !j.contains("open_gap") ? std::optional<double>(0.0)
                 : j.at("open_gap").is_null() ? std::nullopt : std::optional<double>(j.at("open_gap").get<double>());
    return a;
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + " is not a plan of gearquad cycle (" + e.what() + "): plan again");
  }
}

} // namespace

int cmd_cycle(const Cycle_args& given) {
  if (!given.collect.empty() && given.plan) throw Error("cycle: --plan and --collect exclude each other");
  if (given.collect.empty() && (given.job.empty() || given.dir.empty()))
    throw Error("cycle: give the job and -o DIR (or --collect DIR of a plan)");
  const Cycle_args a = given.collect.empty() ? given : from_plan(given);
  Job job = read_job(a.job);
  if (!a.driving_flanks.empty()) job.driving_flanks = parse_driving_flanks(a.driving_flanks, "--driving-flanks");
  if (job.driving_flanks == left_flank && !a.quiet)
    std::cerr << "gearquad: cycle: gear 1 drives through its left flanks (counter-clockwise): run as the pair's mirror image "
                 "driven clockwise; --from/--to are negated into that frame, and the positions, rotations, tooth indices and "
                 ".vtu files are of the mirror image (cycle.json setup.frame = \"mirrored\")\n";
  Cycle_options o;
  o.positions = a.positions;
  o.from_deg = a.from;
  o.to_deg = a.to;
  o.open_contact_gap = a.open_gap;
  o.jobs = a.jobs;
  o.ccx.program = a.ccx;
  o.ccx.threads = a.threads;
  o.automatic_contact = !a.job_contact;
  o.collect_only = !a.collect.empty();
  make_dir(a.dir);
  if (a.plan) {
    const Cycle_setup s = write_cycle_plan(job, o, a.dir);
    write_file_atomic(a.dir + "/plan.json", plan_json(a));
    std::printf("gearquad cycle --plan: %zu positions; wrote %s/pos_XXX/model.inp, tasks.txt, run_parallel.sh, cycle.sbatch, "
                "plan.json; then: gearquad cycle --collect %s\n", s.rotations.size(), a.dir.c_str(), a.dir.c_str());
    return 0;
  }
  if (!o.collect_only) require_ccx(o.ccx);
  auto report = [&](const Cycle_position& p, std::size_t done, std::size_t total) {
    if (a.quiet && p.ok) return;
    char b[256];
    if (!p.ok)
      std::snprintf(b, sizeof b, "gearquad: cycle: position %zu (rotation %.4f deg) failed: ", p.index, p.rotation1 * 180 / pi);
    else if (p.reused)
      std::snprintf(b, sizeof b, "gearquad: cycle: %zu/%zu position %zu (roll %.3f deg): complete from an earlier run", done, total,
                    p.index, p.roll_deg);
    else
      std::snprintf(b, sizeof b, "gearquad: cycle: %zu/%zu position %zu (roll %.3f deg): %zu pair(s), TE %.3f um, model %.2f s, ccx %.1f s",
                    done, total, p.index, p.roll_deg, p.pairs.size(), p.te_loaded_um, p.seconds_model, p.seconds_ccx);
    std::cerr << b << (p.ok ? "" : p.error) << "\n";
  };
  const Cycle_result r = run_cycle(job, o, a.dir, report);
  Output_files out;
  out.open(out_path(a.dir, "cycle.csv")).write(cycle_csv(r));
  out.open(out_path(a.dir, "cycle.json")).write(cycle_json(r, a.job));
  out.open(out_path(a.dir, "cycle.pvd")).write(cycle_pvd(r));
  for (const char* w : {"te", "load_share", "contact_pressure", "root_stress", "mesh_stiffness"})
    out.open(out_path(a.dir, (std::string("cycle_") + w + ".svg").c_str())).write(cycle_svg(r, w));
  out.commit();
  const Cycle_summary s = summarise_cycle(r);
  std::printf("gearquad cycle: %s flanks driving%s; %zu positions (%zu failed) in %.1f s; loaded TE peak-to-peak %.3f um; mesh stiffness single %.2f, "
              "mean %.2f N/(mm um) (ISO 6336-1 c' %.2f, c_gamma_alpha %.2f); wrote %s/cycle.{csv,json,pvd} and cycle_*.svg\n",
              driving_flanks_name(r.setup.driving_flanks), r.setup.mirrored ? " (mirrored frame)" : "",
              r.positions.size(), r.failed(), r.wall_seconds, s.te_loaded_ptp_um, s.stiffness_single, s.stiffness_mean,
              r.iso.c_prime, r.iso.c_gamma_alpha, a.dir.c_str());
  if (r.failed() > 0) {
    std::cerr << "gearquad: error: " << r.failed() << " of " << r.positions.size()
              << " positions failed (see above and cycle.json); a rerun keeps the complete positions and "
              << (o.collect_only ? "reads the others again\n" : "solves only the others\n");
    return 1;
  }
  return 0;
}

} // namespace gearquad::cli
