// gearquad: the options of the smoothing (smoothing.h), apart from the mesh types so that the
// job can hold them without including CGAL's Surface_mesh.
#pragma once
#include <cstddef>
#include <functional>

namespace gearquad {

enum class Boundary_motion {
  fixed, ///< boundary nodes stay bit-identical
  slide  ///< nodes inside a boundary curve move along it (exactly on it, by its parameter t)
};

struct Smoothing_options {
  int sweeps = 10;                 ///< Gauss-Seidel sweeps (the paper uses 10)
  double tolerance = 1e-9;         ///< stop when no node moved more than this fraction of its element size
  /// Default slide: boundary nodes pinned at their places keep the worst elements of the paper's
  /// example (f_O 9.3 fixed, 5.1 sliding). The paper (section 4) moves inner nodes only: fixed.
  Boundary_motion boundary = Boundary_motion::slide;
  /// The node's objective, over its elements: 1 is the paper's average f_O, which lets one bad
  /// corner survive beside good ones; from 2 (the default) the mean of each element's f_O^power
  /// plus its four corner values^power, which weighs the worst element more and stays smooth
  /// where two corners tie (f_O is their largest); higher powers raise the average again
  /// (README, "Mesh quality" and Method notes, "Smoothing objective").
  int power = 2;
  /// Over-relaxation of each node's Newton step (SOR): the step times this is tried first, then
  /// the plain step, then halves. 0 (the default): automatic, 1.7 with power >= 2 (measured on
  /// bench/quality.py's set and the random designs: README, "Mesh quality"), 1 with power 1 (the
  /// paper's step, so its settings keep their meshes). Else within [1, 2).
  double relaxation = 0.0;
  /// With power >= 2, after the sweeps: at most this many L-BFGS steps moving every free inner
  /// node whose neighbourhood moved in the last sweep at once, on the sum of the elements' terms
  /// (same guards; boundary nodes stay where the sweeps left them). The sweeps stop far from
  /// converged (the paper's example: f_O average 0.534 after 10 over-relaxed sweeps, 0.420 after
  /// 100 plain ones; 0.383 with this phase). 0: none. Power 1 (the paper's settings) has none.
  int global_steps = 100;
  /// The global phase stops when ten steps together lowered the objective by less than this
  /// fraction of it.
  double global_tolerance = 1e-4;
  /// Vertices (by Vertex_index::idx()) that must not move, beside the fixed boundary; empty: none.
  std::function<bool(std::size_t vertex)> is_constrained;
};

} // namespace gearquad
