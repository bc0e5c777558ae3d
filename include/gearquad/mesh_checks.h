// gearquad: checkers used as test oracles and in reports (exact predicates where they decide).
#pragma once
#include "gearquad/base_mesh.h"

#include <array>
#include <string>

namespace gearquad {

/// True when all four corners of the quad turn left (exact orientation predicate).
bool quad_is_positive(const std::array<Vec2, 4>& q);

struct Validity {
  bool conformal = false;         ///< every interior edge shared by two faces, all faces quads, no isolated vertex
  std::size_t inverted = 0;       ///< faces with a corner that does not turn left (exact)
  std::size_t hanging_nodes = 0;  ///< vertices lying inside another face's edge (exact)
  int boundary_loops = 0;
  long euler_characteristic = 0;  ///< V - E + F
  std::string problem;            ///< first problem found, empty when valid
};
Validity check_mesh(const Mesh& mesh);
struct Quality_summary;
/// check_mesh of a mesh compute_quality has just measured (unchanged since): its exact count of
/// inverted quads is taken from `measured` (the same test), so only the faces' degrees and the
/// topology are checked; the same Validity as check_mesh(mesh).
Validity check_mesh(const Mesh& mesh, const Quality_summary& measured);

/// Sum of the faces' (signed) areas.
double mesh_area(const Mesh& mesh);
/// Area enclosed by the boundary loops (outer minus holes), through the boundary nodes.
double boundary_polygon_area(const Mesh& mesh);
/// Smallest scaled Jacobian over all corners of all faces.
double min_scaled_jacobian(const Mesh& mesh);

/// The floor of element shape that `gearquad mesh` writes at exit 0: every corner's scaled
/// Jacobian at least scaled_jacobian_floor (a parallelogram's angle of 2.9 degrees), and every
/// element's shortest edge at least edge_ratio_floor of its longest (a sliver of two nearly
/// coincident node pairs has right angles but no area to speak of).
constexpr double scaled_jacobian_floor = 0.05;
constexpr double edge_ratio_floor = 1e-3;

struct Shape_floor {
  std::size_t below = 0;       ///< quads below either floor
  double scaled_jacobian = 1;  ///< the smallest over the mesh
  double edge_ratio = 1;       ///< the smallest shortest-over-longest edge
  Face_index worst;            ///< the element with the smallest scaled Jacobian or edge ratio
  Vec2 centre;                 ///< its centroid
  std::string problem;         ///< empty when no element is below; else where and how bad
};
/// One quad's shape as check_shape_floor measures it: the smallest corner scaled Jacobian (0 where
/// an edge has zero length) and the shortest edge over the longest.
struct Quad_shape { double scaled_jacobian; double edge_ratio; };
Quad_shape quad_shape(const std::array<Vec2, 4>& q);
/// Every quad against scaled_jacobian_floor and edge_ratio_floor; the message names the worst
/// element's patch and tooth (when the mesh has gearquad's maps) and position.
Shape_floor check_shape_floor(const Mesh& mesh, double min_scaled_jacobian = scaled_jacobian_floor,
                              double min_edge_ratio = edge_ratio_floor);

} // namespace gearquad
