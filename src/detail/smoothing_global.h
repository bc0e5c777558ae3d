// gearquad internals: the global phase of the smoothing (smoothing.cpp): every free and sliding
// node at once, by preconditioned L-BFGS on the sum over the elements of the default objective.
#pragma once
#include "gearquad/curve.h"

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

namespace gearquad::detail {

struct Global_slide {
  const Curve* curve = nullptr; // the node's boundary curve (kind 2)
  double t = 0, lo = 0, hi = 1;  // its parameter and the neighbours' parameters on the curve
};

struct Global_problem {
  const std::vector<std::array<int, 4>>& faces; // counter-clockwise vertex indices
  std::vector<Vec2>& pos;                       // node positions, updated in place
  const std::vector<char>& kind;                // 0 fixed, 1 free, 2 sliding
  std::vector<Global_slide>& slide;             // per node; read and updated for kind 2
  int power = 2;                                // each face's term: f_O^p + its corners' values^p
  std::function<void()> after_step;             // called after each accepted step (slide[].lo, hi)
};

struct Global_result {
  int iterations = 0;
  double objective_before = 0, objective_after = 0;
};

/// Moves the nodes of kind 1 and 2 with active[v] set (the others stay) by at most
/// `max_iterations` L-BFGS steps; stops earlier when ten steps together lowered the objective by
/// less than `rel_tolerance` of it. Every accepted step keeps every element positive (exact test
/// behind a floating-point filter), keeps elements above the shape floor above it and those below
/// it no worse, and keeps each sliding node strictly between its curve neighbours.
Global_result smooth_global(Global_problem& p, const std::vector<char>& active, int max_iterations, double rel_tolerance);

} // namespace gearquad::detail
