// gearquad: running CalculiX and reading its result files (used by fe_results.h; usable on any
// CalculiX job).
#pragma once
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace gearquad {

struct Ccx_options {
  std::string program = "ccx";  ///< a name looked up on PATH, or a path
  int threads = 1;              ///< OMP_NUM_THREADS and CCX_NPROC_EQUATION_SOLVER
};

/// True when `program` can be run (found on PATH or an executable file).
bool ccx_available(const Ccx_options& options = {});
/// Throws Error naming Debian's calculix-ccx package (or the program given) when it cannot be run.
void require_ccx(const Ccx_options& options = {});

/// Runs `program -i JOB` in `dir` without a shell (paths with spaces or quotes are fine),
/// stdout and stderr to DIR/ccx.log; returns the log. Throws Error naming Debian's calculix-ccx
/// package when the program is missing, and quoting the log's end when ccx fails (exit status,
/// *ERROR, or no "Job finished").
std::string run_ccx(const std::string& dir, const std::string& job, const Ccx_options& options = {});

/// Node id -> values of the last block of result type `name` (DISP, STRESS, FORC, CONTACT, ...)
/// of an ASCII .frd file's lines. Throws Error when the block is missing or a line is unreadable.
std::map<std::size_t, std::vector<double>> frd_block(const std::vector<std::string>& lines, const std::string& name);

/// The lines of a file; throws Error naming it when it cannot be read.
std::vector<std::string> read_lines(const std::string& path);

/// Node id -> values of the last "*NODE PRINT" block of a .dat file whose title contains
/// `title` (e.g. "displacements (vx,vy,vz) for set REFS").
std::map<std::size_t, std::vector<double>> dat_block(const std::vector<std::string>& lines, const std::string& title);

} // namespace gearquad
