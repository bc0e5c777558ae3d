// gearquad, stage 4: transfinite interpolation per patch, merged into one conformal
// CGAL::Surface_mesh of the section (paper §2.3, Fig. 4).
//
// The mesh type and its property maps are described in mesh.h.
#pragma once
#include "gearquad/mesh.h"
#include "gearquad/seeds.h"
#include "gearquad/section.h"

#include <array>

namespace gearquad {

struct Base_mesh_report {
  std::size_t nodes = 0, elements = 0, boundary_edges = 0;
  std::array<int, 24> divisions{}; ///< n1..n23
  double seconds_decomposition = 0, seconds_seeding = 0, seconds_meshing = 0;
};

/// Everything later stages need: the section, its decomposition (the patch maps) and seeds.
struct Base_mesh {
  Section section;
  Decomposition decomposition;
  Seeds seeds;
  Mesh mesh;
  Base_mesh_report report;
};

/// Decomposes the section's tooth, seeds the curves and meshes every patch of every tooth.
/// Throws Error when the decomposition or the seeds are invalid, or a patch folds.
Base_mesh make_base_mesh(const Section& section, const Seeding_options& options);

/// The transfinite map of patch `patch` (0..7) of the tooth in its local frame:
/// (xi, eta) in the unit square to the plane. Exact on the patch's sides.
Vec2 patch_point(const Decomposition& d, int patch, double xi, double eta);

} // namespace gearquad
