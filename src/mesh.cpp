#include "gearquad/mesh.h"
#include "gearquad/error.h"
#include "detail/cgal_compat.h"

namespace gearquad {

using detail::add_property;
using detail::find_property;

std::optional<Gear_maps> find_gear_maps(const Mesh& m) {
  const auto logical = find_property<Vertex_index, Logical>(m, "v:gq_logical");
  const auto boundary = find_property<Vertex_index, Boundary_param>(m, "v:gq_boundary");
  const auto patch = find_property<Face_index, int>(m, "f:gq_patch");
  const auto tooth = find_property<Face_index, int>(m, "f:gq_tooth");
  const auto level = find_property<Face_index, int>(m, "f:gq_level");
  const auto transition = find_property<Face_index, int>(m, "f:gq_transition");
  const auto quality = find_property<Face_index, double>(m, "f:gq_quality");
  const auto corners = find_property<Face_index, Corner_logical>(m, "f:gq_corners");
  const auto curve = find_property<Edge_index, Boundary_tag>(m, "e:gq_curve");
  if (!logical || !boundary || !patch || !tooth || !level || !transition || !quality || !corners || !curve)
    return std::nullopt;
  return Gear_maps{*logical, *boundary, *patch, *tooth, *level, *transition, *quality, *corners, *curve};
}

Gear_maps gear_maps(const Mesh& m, const std::string& what) {
  if (auto maps = find_gear_maps(m)) return *maps;
  throw Error(what + " needs a mesh made by gearquad (make_base_mesh or refine_locally): this mesh lacks the "
              "gq_ property maps (v:gq_logical, f:gq_patch, f:gq_level, e:gq_curve, ...); add_gear_maps adds "
              "empty ones");
}

Gear_maps add_gear_maps(Mesh& m) {
  Gear_maps M;
  M.logical = add_property<Vertex_index, Logical>(m, "v:gq_logical");
  M.boundary = add_property<Vertex_index, Boundary_param>(m, "v:gq_boundary");
  M.patch = add_property<Face_index, int>(m, "f:gq_patch", -1);
  M.tooth = add_property<Face_index, int>(m, "f:gq_tooth", 0);
  M.level = add_property<Face_index, int>(m, "f:gq_level", 0);
  M.transition = add_property<Face_index, int>(m, "f:gq_transition", 0);
  M.quality = add_property<Face_index, double>(m, "f:gq_quality", 0.0);
  M.corners = add_property<Face_index, Corner_logical>(m, "f:gq_corners");
  M.curve = add_property<Edge_index, Boundary_tag>(m, "e:gq_curve");
  return M;
}

std::optional<Quality_maps> find_quality_maps(const Mesh& m) {
  const auto sj = find_property<Face_index, double>(m, "f:gq_scaled_jacobian");
  const auto amin = find_property<Face_index, double>(m, "f:gq_min_angle");
  const auto amax = find_property<Face_index, double>(m, "f:gq_max_angle");
  const auto ar = find_property<Face_index, double>(m, "f:gq_aspect_ratio");
  if (!sj || !amin || !amax || !ar) return std::nullopt;
  return Quality_maps{*sj, *amin, *amax, *ar};
}

std::array<Vertex_index, 4> quad_vertices(const Mesh& m, Face_index f) {
  // A quad's cycle, read straight from the halfedges: the circulator's vertices in its order
  // (h0's target first); any other cycle goes to the circulator for its error.
  if (const Halfedge_index h0 = m.halfedge(f); h0 != Mesh::null_halfedge()) {
    const Halfedge_index h1 = m.next(h0), h2 = m.next(h1), h3 = m.next(h2);
    if (h1 != h0 && h2 != h0 && h3 != h0 && m.next(h3) == h0) return {m.target(h0), m.target(h1), m.target(h2), m.target(h3)};
  }
  std::array<Vertex_index, 4> q{};
  int k = 0;
  for (Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) {
    if (k == 4) throw Error("face " + std::to_string(f.idx()) + " has more than four vertices: gearquad meshes are all quads");
    q[k++] = v;
  }
  if (k != 4) throw Error("face " + std::to_string(f.idx()) + " has " + std::to_string(k) + " vertices: gearquad meshes are all quads");
  return q;
}

std::array<Vec2, 4> quad_points(const Mesh& m, Face_index f) {
  const auto v = quad_vertices(m, f);
  return {xy(m.point(v[0])), xy(m.point(v[1])), xy(m.point(v[2])), xy(m.point(v[3]))};
}

} // namespace gearquad
