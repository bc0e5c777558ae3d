// gearquad, stage 7: optimization-based smoothing with Oddy's metric (paper §4).
//
// Each free node in turn (Gauss-Seidel sweeps) moves by the modified Newton step
// x <- x - alpha H^-1 G on its local objective, the average f_O of the elements around it
// (Knupp's local approach): G analytic (the active corner of each element), H by central
// differences of G and made positive definite (eigenvalues clamped), alpha halved until the
// step lowers the objective and no adjacent element inverts (exact orientation test).
#pragma once
#include "gearquad/base_mesh.h"
#include "gearquad/section.h"
#include "gearquad/smoothing_options.h"

#include <vector>

namespace gearquad {

struct Smoothing_report {
  int sweeps_done = 0;
  std::vector<double> oddy_avg;    ///< average element f_O before sweep 1 and after each sweep
  std::vector<double> oddy_max;
  std::size_t free_nodes = 0, sliding_nodes = 0;
  double seconds = 0.0;
};

/// Smooths `mesh` in place. `section` gives the boundary curves for sliding nodes (it must be
/// the section the mesh was built on; only read when boundary == slide).
Smoothing_report smooth_oddy(Mesh& mesh, const Section& section, const Smoothing_options& options = {});

} // namespace gearquad
