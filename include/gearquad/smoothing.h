// gearquad, stage 7: optimization-based smoothing with Oddy's metric (paper §4).
//
// Each free node in turn (Gauss-Seidel sweeps) moves by the modified Newton step
// x <- x - alpha H^-1 G on its local objective, the mean of f_O^power of the elements around
// it (Knupp's local approach; power 1 is the paper's average, the default 2), with power >= 2 each
// element's term plus its four corners' values^power (smooth where corners tie; README, "Mesh
// quality"); no move takes an element below the shape floor (mesh_checks.h) or, already
// below it, further down: G analytic (the active corner of each element), H by central
// differences of G and made positive definite (eigenvalues clamped), alpha halved until the
// step lowers the objective and no adjacent element inverts (exact orientation test). With
// power >= 2 the step is over-relaxed (alpha tried at 1.7 first, then 1: SOR; `relaxation`), and
// after the sweeps a global phase moves every inner node that still moves at once: L-BFGS on the
// sum of the elements' terms, the same guards (`global_steps`; README, "Mesh quality").
#pragma once
#include "gearquad/base_mesh.h"
#include "gearquad/section.h"
#include "gearquad/smoothing_options.h"

#include <CGAL/Named_function_parameters.h>

#include <vector>

namespace gearquad {

struct Smoothing_report {
  int sweeps_done = 0;
  std::vector<double> oddy_avg;    ///< average element f_O before sweep 1 and after each sweep
  std::vector<double> oddy_max;
  int global_steps_done = 0;       ///< L-BFGS steps of the global phase after the sweeps
  double oddy_avg_global = 0, oddy_max_global = 0; ///< after the global phase (when it ran)
  std::size_t free_nodes = 0, sliding_nodes = 0;
  double seconds = 0.0;
};

/// Smooths `mesh` in place. `section` gives the boundary curves for sliding nodes (it must be
/// the section the mesh was built on; only read when boundary == slide).
Smoothing_report smooth_oddy(Mesh& mesh, const Section& section, const Smoothing_options& options = {});

/// The relaxation factor smooth_oddy uses with these options (options.relaxation, or with 0 the
/// automatic one: 1.7 with power >= 2, 1 with power 1).
double relaxation(const Smoothing_options& options);

/// The same with CGAL named parameters, as CGAL's own smoothing functions take them:
///   number_of_iterations(n)          the sweeps (default 10)
///   vertex_is_constrained_map(map)   a readable property map Vertex_index -> bool of vertices
///                                    that stay where they are (default: none)
/// e.g. smooth_oddy(mesh, section, CGAL::parameters::number_of_iterations(5)
///                                     .vertex_is_constrained_map(pinned));
/// Everything else as Smoothing_options' defaults (boundary nodes slide, power 2).
template <class NamedParameters>
Smoothing_report smooth_oddy(Mesh& mesh, const Section& section, const NamedParameters& np) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using CGAL::parameters::is_default_parameter;
  Smoothing_options o;
  o.sweeps = choose_parameter(get_parameter(np, CGAL::internal_np::number_of_iterations), o.sweeps);
  if constexpr (!is_default_parameter<NamedParameters, CGAL::internal_np::vertex_is_constrained_t>::value) {
    const auto pinned = get_parameter(np, CGAL::internal_np::vertex_is_constrained);
    o.is_constrained = [pinned](std::size_t v) {
      return static_cast<bool>(get(pinned, Vertex_index(static_cast<Mesh::size_type>(v))));
    };
  }
  return smooth_oddy(mesh, section, o);
}

} // namespace gearquad
