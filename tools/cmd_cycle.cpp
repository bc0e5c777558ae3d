// gearquad cycle: positions of the pair over the mesh cycle, each solved with CalculiX; the
// transmission error, load sharing, mesh stiffness, contact and root stress against position.
#include "cmd_cycle.h"
#include "cli_common.h"

#include "gearquad/cycle.h"
#include "gearquad/error.h"
#include "gearquad/writers.h"

#include <cmath>
#include <cstdio>
#include <iostream>

namespace gearquad::cli {

CLI::App* add_cycle_command(CLI::App& app, Cycle_args& a) {
  auto* c = app.add_subcommand("cycle", "The pair through the mesh cycle: a CalculiX solve at each position; cycle.csv, "
                                        "cycle.json, transmission error, load sharing, pressure and root stress pictures, cycle.pvd");
  c->add_option("job", a.job, "Job file (TOML) describing a pair")->required();
  c->add_option("-o,--output", a.dir, "Output directory (positions in DIR/pos_XXX)")->required();
  c->add_option("--positions", a.positions, "Number of positions (default 24: one pitch and a margin)")->check(CLI::Range(1, 10000));
  c->add_option("--from", a.from, "Gear-1 rotation of the first position, deg (as [refinement] rotation)");
  c->add_option("--to", a.to, "Gear-1 rotation of the last position, deg");
  c->add_option("--jobs", a.jobs, "Positions solved at the same time")->check(CLI::Range(1, 256));
  c->add_option("--threads", a.threads, "Threads of each ccx run")->check(CLI::Range(1, 256));
  c->add_option("--ccx", a.ccx, "CalculiX program (name on PATH or path)");
  c->add_flag("--job-contact", a.job_contact,
              "Keep the job's [model] contact_level/contact_radius circle instead of the automatic contact refinement");
  c->add_flag("--quiet", a.quiet, "Print nothing but errors");
  return c;
}

int cmd_cycle(const Cycle_args& a) {
  const Job job = read_job(a.job);
  Cycle_options o;
  o.positions = a.positions;
  o.from_deg = a.from;
  o.to_deg = a.to;
  o.jobs = a.jobs;
  o.ccx.program = a.ccx;
  o.ccx.threads = a.threads;
  o.automatic_contact = !a.job_contact;
  require_ccx(o.ccx);
  make_dir(a.dir);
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
  std::printf("gearquad cycle: %zu positions (%zu failed) in %.1f s; loaded TE peak-to-peak %.3f um; mesh stiffness single %.2f, "
              "mean %.2f N/(mm um) (ISO 6336-1 c' %.2f, c_gamma_alpha %.2f); wrote %s/cycle.{csv,json,pvd} and cycle_*.svg\n",
              r.positions.size(), r.failed(), r.wall_seconds, s.te_loaded_ptp_um, s.stiffness_single, s.stiffness_mean,
              r.iso.c_prime, r.iso.c_gamma_alpha, a.dir.c_str());
  if (r.failed() > 0) {
    std::cerr << "gearquad: error: " << r.failed() << " of " << r.positions.size()
              << " positions failed (see above and cycle.json); a rerun solves only the positions without complete results\n";
    return 1;
  }
  return 0;
}

} // namespace gearquad::cli
