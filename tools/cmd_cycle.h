// gearquad cycle: the pair through the mesh cycle (cycle.h).
#pragma once
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace gearquad::cli {

struct Cycle_args {
  std::string job, dir;
  int positions = 24, jobs = 1, threads = 1;
  std::optional<double> from, to;
  std::optional<double> open_gap; ///< mm; default: the cycle's own (cycle.h)
  std::string ccx = "ccx";
  bool job_contact = false, quiet = false;
  bool plan = false;           ///< write the decks and task lists only
  std::string collect;         ///< DIR of a plan: read its ccx results
  std::string driving_flanks;  ///< "right" / "left" overrides [pair] driving_flanks; empty: the job's
};

/// Adds the `cycle` subcommand to the app, filling `a`.
CLI::App* add_cycle_command(CLI::App& app, Cycle_args& a);
int cmd_cycle(const Cycle_args& a);

} // namespace gearquad::cli
