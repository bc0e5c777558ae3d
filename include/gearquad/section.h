// gearquad, stage 1b: sections of N teeth side by side (1 <= N <= z).
//
// Tooth index k is the tooth rotated by -k * 2 pi / z (clockwise: k = +1 lies to the right of
// tooth 0, which stands on the +y axis). A section of N < z teeth holds the indices
// -floor((N-1)/2) .. ceil((N-1)/2); the right rim side of tooth k is the left rim side of
// tooth k+1. For N = z the section is the whole gear (indices 0..z-1): it has no rim sides,
// its rim is an annulus, and later stages produce a mesh with two boundary loops (the outer
// toothed loop and the inner rim circle), on which the rim's rigid edge is the inner circle.
#pragma once
#include "gearquad/geometry.h"

#include <optional>
#include <vector>

namespace gearquad {

struct Section {
  Tooth tooth;               ///< tooth 0, local frame
  std::vector<int> indices;  ///< tooth indices, left to right
  bool full_gear = false;    ///< N == z

  int size() const { return static_cast<int>(indices.size()); }
  /// Rotation of tooth index k about the gear centre, radians (counter-clockwise positive).
  double rotation(int k) const;
  /// Boundary curve c of tooth index k, in the gear frame.
  Curve curve(int k, Boundary_curve c) const;
  /// Point P_i (1..8) of tooth index k, in the gear frame.
  Vec2 point(int k, int i) const;
  /// The section's own index of tooth k, or std::nullopt when the section does not hold it. On a
  /// full gear every k is held, as k mod z (tooth -1 of a contact analysis is tooth z - 1).
  std::optional<int> index_of(int k) const;
};

/// Section of `n_teeth` teeth of `tooth`. Throws Error when n_teeth is not in 1..z.
Section make_section(const Tooth& tooth, int n_teeth);

} // namespace gearquad
