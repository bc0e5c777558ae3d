// gearquad, stage 2: multiblock decomposition of a tooth into patches A-H (paper §2.1, Fig. 2-3).
//
// Points: 1..8 are P1..P8 of the tooth, 9..16 the auxiliary points Q9..Q16. Curves c1..c23
// (Fig. 2c, Table 1) run between them:
//   c1 Q11->P5  c2 P3->Q11  c3 P1->P3  c4 P1->Q9   c5 Q9->P2   c6 P2->P4   c7 P4->Q12
//   c8 Q12->P6  c9 P5->Q14  c10 P6->Q15 c11 Q14->P7 c12 Q15->P8 c13 P7->Q16 c14 Q16->P8
//   c15 Q9->Q10 c16 Q10->Q13 c17 Q13->Q16 c18 P3->Q10 c19 Q10->P4 c20 Q11->Q13
//   c21 Q13->Q12 c22 Q14->Q13 c23 Q13->Q15
// c1..c14 lie on the tooth boundary, c15..c23 are straight lines inside it.
#pragma once
#include "gearquad/geometry.h"

#include <array>
#include <string>

namespace gearquad {

/// One side of a patch: a curve c1..c23 and whether the side runs against the curve.
struct Patch_side {
  int curve = 0;
  bool reversed = false;
};

/// A patch in computational space: corners (0,0), (1,0), (1,1), (0,1) counter-clockwise;
/// sides bottom (xi 0->1 at eta 0), right (eta 0->1 at xi 1), top (xi 0->1 at eta 1),
/// left (eta 0->1 at xi 0).
struct Patch {
  char name = '?';
  std::array<int, 4> corners{}; ///< point ids at (0,0), (1,0), (1,1), (0,1)
  std::array<Patch_side, 4> sides{}; ///< bottom, right, top, left
};
enum Patch_side_index : int { side_bottom = 0, side_right = 1, side_top = 2, side_left = 3 };

/// The eight patches A..H (Fig. 2b).
const std::array<Patch, 8>& patches();

/// Where a boundary curve c1..c14 lies on the tooth's boundary curves: the window [t0, t1].
struct On_boundary {
  int curve = -1; ///< Boundary_curve, or -1 for the inner curves c15..c23
  double t0 = 0.0, t1 = 0.0;
};

struct Decomposition {
  std::array<Vec2, 17> points{};       ///< [1..16]: P1..P8, Q9..Q16
  std::array<Curve, 24> curves;        ///< [1..23]
  std::array<std::array<int, 2>, 24> ends{}; ///< start and end point ids of c1..c23
  std::array<On_boundary, 24> on_boundary{};
  Vec2 P3p, P4p, Q11p, Q12p;           ///< P3', P4', Q11', Q12' on Y_L
  double d_A = 0.0;
  /// True when Q13 from step iv fell outside (Q14/Q15 .. Q10) and was moved back inside (see
  /// decompose_tooth); the paper's steps leave it where it falls.
  bool q13_guarded = false;
  /// Parameters of Q11 and Q12 on the left and right fillets: 0.5 (the paper's middle) unless
  /// the patch maps of that placement nearly fold (decompose_tooth).
  double q11_parameter = 0.5, q12_parameter = 0.5;
};

/// Steps i-vii of §2.1, then checks the patches (four sides, simple, counter-clockwise, no
/// curve crossing another except at shared ends; exact predicates). Throws Error naming the
/// failing patch or curve. Not in the paper, each only where the paper's steps fail:
/// - Q13 is kept on Y_L between the rim-side points and Q10, a tenth of that span from either
///   end, when the fillet normals put it outside (q13_guarded);
/// - when the patch maps nearly fold (patch_map_quality below 0.15), Q11 and Q12 are searched
///   along the fillets, and if the maps are still below 0.15, Q13 leaves Y_L for the place
///   across the neck and in its band where they are best (an asymmetric neck off the axis).
Decomposition decompose_tooth(const Tooth& tooth);

/// The smallest corner scaled Jacobian of the patch maps A-H (base_mesh.h patch_point) on an
/// n x n grid of each patch: below zero where a map folds, whatever the seeds.
double patch_map_quality(const Decomposition& d, int n = 16);

/// Name of point id 1..16 ("P1".."P8", "Q9".."Q16").
std::string point_name(int id);

/// decompose_tooth for the automatic counts (no counts_per_nseg, no explicit divisions): where
/// the guard fires, Q13 goes to the height of its band (21 tried) where the patch maps are best
/// (patch_map_quality) instead of the band's nearer end. The paper's counts keep
/// decompose_tooth, so that their meshes stay as they were.
Decomposition decompose_tooth_automatic(const Tooth& tooth);

} // namespace gearquad
