// Internal: builds the halfedge structure of an all-quad Surface_mesh face by face, without
// CGAL::Euler::add_face's per-face bookkeeping (its vectors and border relinking dominate for
// 10^6 faces). Faces are linked as they come; border halfedges and vertex halfedges are fixed
// once at the end, so the mesh is valid only after finish().
#pragma once
#include "gearquad/base_mesh.h"
#include "gearquad/error.h"

#include <array>
#include <vector>

namespace gearquad::detail {

/// The last step of building a Surface_mesh's halfedges by hand (Quad_builder, the refinement's
/// assembly): links the border halfedges into cycles and points every vertex at an incoming
/// halfedge (a border one on the border, as CGAL expects). Throws on a non-manifold vertex.
inline void link_border_cycles(Mesh& m) {
  const std::size_t nh = m.number_of_halfedges();
  std::vector<int> border_out(m.number_of_vertices(), -1);
  for (std::size_t i = 0; i < nh; ++i) {
    const Mesh::Halfedge_index h(static_cast<Mesh::size_type>(i));
    if (!m.is_border(h)) continue;
    int& slot = border_out[m.source(h).idx()];
    if (slot >= 0)
      throw Error("internal: vertex " + std::to_string(m.source(h).idx()) +
                  " joins two separate parts of the boundary (non-manifold mesh)");
    slot = static_cast<int>(i);
  }
  for (std::size_t i = 0; i < nh; ++i) {
    const Mesh::Halfedge_index h(static_cast<Mesh::size_type>(i));
    const Vertex_index t = m.target(h);
    if (m.is_border(h)) {
      m.set_next(h, Mesh::Halfedge_index(static_cast<Mesh::size_type>(border_out[t.idx()])));
      m.set_halfedge(t, h);
    } else if (m.halfedge(t) == Mesh::null_halfedge()) {
      m.set_halfedge(t, h);
    }
  }
}

class Quad_builder {
public:
  using Halfedge_index = Mesh::Halfedge_index;

  /// `vertex_capacity`: an upper bound of the vertices the mesh will have (grows if exceeded).
  Quad_builder(Mesh& m, std::size_t vertex_capacity, std::size_t halfedge_capacity)
      : m_(m), out_head_(vertex_capacity, -1) {
    out_next_.reserve(halfedge_capacity);
  }

  /// Adds the face v0 v1 v2 v3 (counter-clockwise). Returns Mesh::null_face() when an edge
  /// already has a face on this side (the face would overlap another or run clockwise).
  Face_index add(const std::array<Vertex_index, 4>& v) {
    std::array<Halfedge_index, 4> h;
    for (int k = 0; k < 4; ++k) {
      h[k] = halfedge(v[k], v[(k + 1) % 4]);
      if (m_.face(h[k]) != Mesh::null_face()) return Mesh::null_face();
    }
    const Face_index f = m_.add_face();
    for (int k = 0; k < 4; ++k) {
      m_.set_face(h[k], f);
      m_.set_next(h[k], h[(k + 1) % 4]);
    }
    m_.set_halfedge(f, h[3]); // ends at v0, as Euler::add_face leaves it: face circulators start at v0
    return f;
  }

  /// Links the border halfedges into cycles and points every vertex at an incoming halfedge
  /// (a border one on the border, as CGAL expects). Throws on a non-manifold vertex.
  void finish() { link_border_cycles(m_); }

private:
  Mesh& m_;
  std::vector<int> out_head_; // per vertex: first halfedge leaving it, chained by out_next_
  std::vector<int> out_next_; // per halfedge

  // The halfedge a -> b, created with its opposite when the edge is new.
  Halfedge_index halfedge(Vertex_index a, Vertex_index b) {
    const std::size_t need = std::max(a.idx(), b.idx()) + 1;
    if (need > out_head_.size()) out_head_.resize(2 * need, -1);
    for (int e = out_head_[a.idx()]; e >= 0; e = out_next_[e]) {
      const Halfedge_index h(static_cast<Mesh::size_type>(e));
      if (m_.target(h) == b) return h;
    }
    const Halfedge_index h = m_.add_edge(a, b);
    const Halfedge_index o = m_.opposite(h);
    if (out_next_.size() < m_.number_of_halfedges()) out_next_.resize(m_.number_of_halfedges(), -1);
    out_next_[h.idx()] = out_head_[a.idx()];
    out_head_[a.idx()] = static_cast<int>(h.idx());
    out_next_[o.idx()] = out_head_[b.idx()];
    out_head_[b.idx()] = static_cast<int>(o.idx());
    return h;
  }
};

} // namespace gearquad::detail
