// gearquad: the mesh type every stage returns, and its property maps.
//
// A gearquad mesh is a CGAL::Surface_mesh of Epick Point_3 with z = 0, all faces quads
// (counter-clockwise), so that CGAL's own algorithms and IO run on it as it is; see the README
// ("Using the mesh with CGAL") for which Polygon_mesh_processing functions assume triangles.
//
// Property maps (names prefixed "gq_"; read them with find_gear_maps on a const mesh):
//   map                    type            meaning
//   v:gq_logical           Logical         the vertex's tooth, patch (0..7 = A..H) and (xi, eta) in
//                                          that patch's unit square (a vertex on a patch side holds
//                                          one of its patches)
//   v:gq_boundary          Boundary_param  boundary curve (Boundary_curve, -1 inside) and curve
//                                          parameter t of vertices on the mesh boundary
//   f:gq_patch             int             patch 0..7 (A..H) of the face
//   f:gq_tooth             int             tooth index (section.h: tooth k is tooth 0 turned by -k 2pi/z)
//   f:gq_level             int             refinement level (0 in the base mesh; refinement adds)
//   f:gq_transition        int             0, or the transition template (1, 2) that made the face
//   f:gq_quality           double          Oddy's f_O of the face (quality.h); 0 for a perfect square
//   f:gq_corners           Corner_logical  (xi, eta) of the face's four corners in its patch, in the
//                                          order of vertices_around_face(halfedge(f))
//   e:gq_curve             Boundary_tag    (tooth, Boundary_curve) of boundary edges; curve -1 inside
// Added by compute_quality (quality.h), each a double per face:
//   f:gq_scaled_jacobian, f:gq_min_angle, f:gq_max_angle (degrees), f:gq_aspect_ratio
#pragma once
#include "gearquad/curve.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <optional>
#include <string>

namespace gearquad {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_2 = Kernel::Point_2;
using Point_3 = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point_3>;
using Vertex_index = Mesh::Vertex_index;
using Face_index = Mesh::Face_index;
using Edge_index = Mesh::Edge_index;
using Halfedge_index = Mesh::Halfedge_index;

struct Logical {
  int tooth = 0;
  int patch = -1;
  double xi = 0.0, eta = 0.0;
};
struct Boundary_param {
  int tooth = 0;
  int curve = -1; ///< Boundary_curve, or -1 for interior vertices
  double t = 0.0;
};
struct Boundary_tag {
  int tooth = 0;
  int curve = -1; ///< Boundary_curve, or -1 for interior edges
};
struct Corner_logical {
  std::array<std::array<double, 2>, 4> uv{};
};

/// Handles to the gearquad property maps of a mesh (the list above). Surface_mesh property
/// maps are handles: copies refer to the same data.
struct Gear_maps {
  Mesh::Property_map<Vertex_index, Logical> logical;
  Mesh::Property_map<Vertex_index, Boundary_param> boundary;
  Mesh::Property_map<Face_index, int> patch, tooth, level, transition;
  Mesh::Property_map<Face_index, double> quality;
  Mesh::Property_map<Face_index, Corner_logical> corners;
  Mesh::Property_map<Edge_index, Boundary_tag> curve;
};

/// The maps of a mesh made by gearquad, without changing the mesh; empty when any is missing.
std::optional<Gear_maps> find_gear_maps(const Mesh& mesh);

/// As find_gear_maps, but throws Error naming the missing map (`what` says who needs it).
Gear_maps gear_maps(const Mesh& mesh, const std::string& what);

/// Finds the maps on `mesh`, adding the missing ones with their defaults (patch -1, level 0, ...).
Gear_maps add_gear_maps(Mesh& mesh);

/// The per-metric maps that compute_quality adds.
struct Quality_maps {
  Mesh::Property_map<Face_index, double> scaled_jacobian, min_angle, max_angle, aspect_ratio;
};
std::optional<Quality_maps> find_quality_maps(const Mesh& mesh);

/// The four vertices of a quad face, from target(halfedge(f)) on. Throws Error when the face
/// is not a quad.
std::array<Vertex_index, 4> quad_vertices(const Mesh& mesh, Face_index f);

/// The four corners of a quad face in the plane (x, y of the points).
std::array<Vec2, 4> quad_points(const Mesh& mesh, Face_index f);

inline Vec2 xy(const Point_3& p) { return {p.x(), p.y()}; }
inline Point_2 to_point_2(const Vec2& v) { return {v.x, v.y}; }
inline Vec2 to_vec2(const Point_2& p) { return {p.x(), p.y()}; }

} // namespace gearquad
