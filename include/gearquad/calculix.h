// gearquad: running CalculiX and reading its result files (used by fe_results.h; usable on any
// CalculiX job).
#pragma once
#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <map>
#include <string>
#include <vector>

namespace gearquad {

struct Ccx_options {
  std::string program = "ccx";  ///< a name looked up on PATH, or a path
  int threads = 1;              ///< OMP_NUM_THREADS and CCX_NPROC_EQUATION_SOLVER
  /// Called with each line ccx writes while it runs (increments, iterations), in the calling
  /// thread; ccx writes to a pseudo-terminal so that its lines come as they are printed.
  std::function<void(const std::string&)> on_line;
};

/// ccx's progress from its output lines: one message per finished increment or cutback, e.g.
/// "increment 3 (attempt 1): step time 0.35 of 1, converged in 3 iterations".
class Ccx_progress {
public:
  /// Feeds one line; returns a message when the line ends an increment or cuts one back.
  std::optional<std::string> feed(const std::string& line);
private:
  int increment_ = 0, attempt_ = 0, iteration_ = 0;
  std::string step_time_;
};

/// The likely cause of a failed ccx run from its log, in words a user can act on (no contact
/// closed at the start, too many cutbacks, a singular matrix, an input error, ...).
std::string ccx_failure_hint(const std::string& log);

/// True when `program` can be run (found on PATH or an executable file).
bool ccx_available(const Ccx_options& options = {});
/// Throws Error naming Debian's calculix-ccx package (or the program given) when it cannot be run.
void require_ccx(const Ccx_options& options = {});

/// Runs `program -i JOB` in `dir` without a shell (paths with spaces or quotes are fine),
/// stdout and stderr to DIR/ccx.log (and to options.on_line); returns the log. Throws Error
/// naming Debian's calculix-ccx package when the program is missing, and, when ccx fails (exit
/// status, *ERROR, or no "Job finished"), the likely cause (ccx_failure_hint), the log's path
/// and its end.
std::string run_ccx(const std::string& dir, const std::string& job, const Ccx_options& options = {});

/// Node id -> values of the last block of result type `name` (DISP, STRESS, FORC, CONTACT, ...)
/// of an ASCII .frd file's lines. Throws Error when the block is missing or a line is unreadable.
std::map<std::size_t, std::vector<double>> frd_block(const std::vector<std::string>& lines, const std::string& name);

/// The lines of a file; throws Error naming it when it cannot be read.
std::vector<std::string> read_lines(const std::string& path);

/// Node id -> values of the last "*NODE PRINT" block of a .dat file whose title contains
/// `title` (e.g. "displacements (vx,vy,vz) for set REFS").
std::map<std::size_t, std::vector<double>> dat_block(const std::vector<std::string>& lines, const std::string& title);

/// One contact pair's totals from a .dat file's "*CONTACT PRINT ... CF" output: the force on the
/// slave surface and its moment about the origin, summed by CalculiX over the contact elements
/// (pressure at each slave integration point times its area).
struct Ccx_contact_force {
  std::string slave, master;      ///< surface names as CalculiX prints them (upper case)
  double time = 0;
  std::array<double, 3> force{}, moment{}; ///< N, N mm about (0, 0, 0)
  std::array<double, 3> centroid{}, mean_normal{};
  double area = 0;                ///< mm^2 of slave surface in contact
  double normal_force = 0;        ///< along the mean normal, + = tension
  double shear_force = 0;
};
/// The last time's totals of every contact pair in a .dat file (in order of first appearance).
/// Throws Error when a block is cut short.
std::vector<Ccx_contact_force> dat_contact_forces(const std::vector<std::string>& lines);

} // namespace gearquad
