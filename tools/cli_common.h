// Shared pieces of the gearquad command-line program.
#pragma once
#include "gearquad/base_mesh.h"
#include "gearquad/job.h"
#include "gearquad/mesh_writers.h"
#include "gearquad/pipeline.h"

#include <array>
#include <optional>

#include <string>

namespace gearquad::cli {

/// Job overrides given on the command line.
using Overrides = Run_options;

/// The path of `name` in the output directory.
std::string out_path(const std::string& dir, const char* name);
/// Creates the output directory (and its parents); Error naming it when it cannot.
void make_dir(const std::string& dir);

// What `mesh` writes and how (--formats, --ascii, --compress, --window).
struct Output_options {
  bool vtu = true, msh = true, svg = true;
  bool formats_given = false; // an explicit --formats draws the SVG at any size
  bool ascii = false, compress = false;
  std::optional<std::array<double, 4>> window;
  Vtu_encoding vtu_encoding() const { return ascii ? Vtu_encoding::ascii : compress ? Vtu_encoding::zlib : Vtu_encoding::raw; }
};

Output_options output_options(const std::string& formats, bool formats_given, bool ascii, bool compress,
                              const std::string& window);

int cmd_geometry(const std::string& job_path, const std::string& dir, const Overrides& o, int samples);
int cmd_mesh(const std::string& job_path, const std::string& dir, Overrides o, bool nodes, const std::string& colour,
             bool no_refine, bool no_smooth, const std::string& method, const std::string& compare,
             const Output_options& oo, bool quiet);
int cmd_quality(const std::string& path, bool json, const std::string& elements_csv);
int cmd_model(const std::string& job_path, const std::string& dir, const std::string& dialect, const std::string& method,
              double penalty, double friction, int nseg, bool refine, bool smooth, Vtu_encoding enc, bool quiet,
              const std::string& driving_flanks = "");
/// gearquad solve's own options: the CalculiX program and threads, and --verify.
struct Solve_options {
  std::string ccx = "ccx";
  int threads = 1;
  bool verify = false;
};
int cmd_solve(const std::string& job_path, const std::string& dir, const std::string& method, double penalty,
              double friction, int nseg, bool refine, bool smooth, Vtu_encoding enc, bool quiet, const Solve_options& so,
              const std::string& driving_flanks = "");

int run_sweep(const std::string& job_path, const std::vector<std::string>& vary, const std::string& out_csv,
              int jobs, int gear);

} // namespace gearquad::cli
