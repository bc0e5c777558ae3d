// gearquad internals: the global phase of the smoothing (smoothing.cpp): the free nodes at once,
// by L-BFGS on the sum over the elements of the default objective.
#pragma once
#include "gearquad/curve.h"

#include <array>
#include <vector>

namespace gearquad::detail {

struct Global_problem {
  const std::vector<std::array<int, 4>>& faces; // counter-clockwise vertex indices
  std::vector<Vec2>& pos;                       // node positions, updated in place
  std::vector<char> moves;                      // per node: 1 if it moves (a free inner node)
  int power = 2;                                // each face's term: f_O^p + its corners' values^p
};

struct Global_result {
  int iterations = 0;
  double objective_before = 0, objective_after = 0;
};

/// Moves the nodes with moves[v] set (the others stay) by at most `max_iterations` L-BFGS steps;
/// stops earlier when ten steps together lowered the objective by less than `rel_tolerance` of
/// it. Every accepted step keeps every element positive (exact test behind a floating-point
/// filter), keeps elements above the shape floor above it and those below it no worse.
Global_result smooth_global(Global_problem& p, int max_iterations, double rel_tolerance);

} // namespace gearquad::detail
