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

  /// `vertex_capacity`: an upper bound of the vertices the mesh will have (grows if exceeded);
  /// `halfedge_capacity` and `face_capacity` (0: unknown) bounds of the halfedges and faces, for
  /// which the caller reserved the mesh. Into a mesh without removed elements the edges and
  /// faces are made ahead to those bounds and written in place (Surface_mesh::add_edge and
  /// add_face push one element onto every property array each: most of the builder's
  /// instructions), with the indices add_edge and add_face would give; finish() cuts the rest.
  Quad_builder(Mesh& m, std::size_t vertex_capacity, std::size_t halfedge_capacity, std::size_t face_capacity = 0)
      : m_(m), out_head_(vertex_capacity, -1),
        ahead_(m.number_of_removed_vertices() == 0 && m.number_of_removed_edges() == 0 && m.number_of_removed_faces() == 0),
        edges_(m.number_of_edges()), faces_(m.number_of_faces()), edge_cap_(halfedge_capacity / 2), face_cap_(face_capacity) {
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
    const Face_index f = new_face();
    for (int k = 0; k < 4; ++k) {
      m_.set_face(h[k], f);
      m_.set_next(h[k], h[(k + 1) % 4]);
    }
    m_.set_halfedge(f, h[3]); // ends at v0, as Euler::add_face leaves it: face circulators start at v0
    return f;
  }

  /// Links the border halfedges into cycles and points every vertex at an incoming halfedge
  /// (a border one on the border, as CGAL expects). Throws on a non-manifold vertex.
  void finish() {
    if (ahead_)
      m_.resize(m_.number_of_vertices(), static_cast<Mesh::size_type>(edges_),
                face_cap_ ? static_cast<Mesh::size_type>(faces_) : m_.number_of_faces());
    link_border_cycles(m_);
  }

private:
  Mesh& m_;
  std::vector<int> out_head_; // per vertex: first halfedge leaving it, chained by out_next_
  std::vector<int> out_next_; // per halfedge
  bool ahead_;                // edges and faces made ahead, written in place
  std::size_t edges_, faces_; // edges and faces made so far
  std::size_t edge_cap_, face_cap_;

  // Room for one more edge or face: the first time up to the caller's bound (in the reserved
  // capacity), then doubling.
  void grow(std::size_t edges, std::size_t faces) {
    m_.resize(m_.number_of_vertices(), static_cast<Mesh::size_type>(std::max<std::size_t>(edges, m_.number_of_edges())),
              static_cast<Mesh::size_type>(std::max<std::size_t>(faces, m_.number_of_faces())));
  }
  Face_index new_face() {
    if (!ahead_ || face_cap_ == 0) return m_.add_face();
    if (faces_ >= m_.number_of_faces()) grow(0, std::max(face_cap_, 2 * faces_ + 16));
    return Face_index(static_cast<Mesh::size_type>(faces_++));
  }
  Halfedge_index new_edge(Vertex_index a, Vertex_index b) {
    if (!ahead_) return m_.add_edge(a, b);
    if (edges_ >= m_.number_of_edges()) grow(std::max(edge_cap_, 2 * edges_ + 16), 0);
    const Halfedge_index h(static_cast<Mesh::size_type>(2 * edges_++));
    m_.set_target(h, b); // as add_edge(a, b)
    m_.set_target(m_.opposite(h), a);
    return h;
  }

  // The halfedge a -> b, created with its opposite when the edge is new.
  Halfedge_index halfedge(Vertex_index a, Vertex_index b) {
    const std::size_t need = std::max(a.idx(), b.idx()) + 1;
    if (need > out_head_.size()) out_head_.resize(2 * need, -1);
    for (int e = out_head_[a.idx()]; e >= 0; e = out_next_[e]) {
      const Halfedge_index h(static_cast<Mesh::size_type>(e));
      if (m_.target(h) == b) return h;
    }
    const Halfedge_index h = new_edge(a, b);
    const Halfedge_index o = m_.opposite(h);
    const std::size_t used = ahead_ ? 2 * edges_ : m_.number_of_halfedges();
    if (out_next_.size() < used) out_next_.resize(std::max(used, out_next_.capacity()), -1); // at once, not two by two
    out_next_[h.idx()] = out_head_[a.idx()];
    out_head_[a.idx()] = static_cast<int>(h.idx());
    out_next_[o.idx()] = out_head_[b.idx()];
    out_head_[b.idx()] = static_cast<int>(o.idx());
    return h;
  }
};

} // namespace gearquad::detail
