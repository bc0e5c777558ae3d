// Phase 3 of the local refinement: the final elements (leaves and template pieces) written
// straight into a Surface_mesh with the gq_ maps. Vertices are added when an element first
// uses them, so only nodes of final elements become vertices.
#include "detail/quad_builder.h"
#include "detail/refiner.h"
#include "detail/side_work.h"
#include "gearquad/error.h"
#include "gearquad/quality.h"

#include <chrono>
#include <optional>
#include <thread>

namespace gearquad::detail {
namespace {

// The halfedge structure of the quads, written into a Surface_mesh whose vertices, edges and
// faces are made ahead (Surface_mesh::add_vertex, add_edge and add_face push one element onto
// every property array each: about half of the assembly's instructions at 10^6 elements). The
// numbering is detail::Quad_builder's: edge e is halfedges 2e (its first use's direction) and
// 2e + 1, in the order of first use; border cycles and vertex halfedges as its finish().
class Halfedge_table {
public:
  using H = Halfedge_index;
  static Mesh::size_type idx(std::size_t i) { return static_cast<Mesh::size_type>(i); }

  // `m` has room for its halfedges (more are made if needed; the tail is cut by the caller).
  // The lookup tables come made: `out_head` -1 for every vertex, `out_next` one per halfedge.
  Halfedge_table(Mesh& m, std::vector<int>&& out_head, std::vector<int>&& out_next)
      : m_(m), out_head_(std::move(out_head)), out_next_(std::move(out_next)) {}
  std::size_t edges() const { return used_ / 2; }
  /// Adds the quad v0 v1 v2 v3 as face `f` (counter-clockwise); false when an edge already has a
  /// face on this side (the face would overlap another or run clockwise).
  bool add(const std::array<int, 4>& v, Face_index f) {
    std::array<H, 4> h;
    for (int k = 0; k < 4; ++k) {
      h[k] = halfedge(v[k], v[(k + 1) % 4]);
      if (m_.face(h[k]) != Mesh::null_face()) return false;
    }
    for (int k = 0; k < 4; ++k) {
      m_.set_face(h[k], f);
      m_.set_next(h[k], h[(k + 1) % 4]);
    }
    m_.set_halfedge(f, h[3]); // ends at v0, as Euler::add_face leaves it: face circulators start at v0
    return true;
  }
  /// The lookup tables are not needed once every face is in.
  void release_lookup() {
    std::vector<int>().swap(out_next_);
    std::vector<int>().swap(out_head_);
  }
  /// Border cycles and vertex halfedges (the mesh cut to what was used). Throws on a
  /// non-manifold vertex.
  void finish() { link_border_cycles(m_); }

private:
  Mesh& m_;
  std::vector<int> out_head_; // per vertex: first halfedge leaving it, chained by out_next_
  std::vector<int> out_next_; // per halfedge
  std::size_t used_ = 0;      // halfedges made

  // The halfedge a -> b, made with its opposite when the edge is new.
  H halfedge(int a, int b) {
    const std::size_t need = static_cast<std::size_t>(std::max(a, b)) + 1;
    if (need > out_head_.size()) out_head_.resize(2 * need, -1);
    const Vertex_index vb(idx(b));
    for (int e = out_head_[a]; e >= 0; e = out_next_[e])
      if (m_.target(H(idx(e))) == vb) return H(idx(e));
    if (used_ + 2 > m_.number_of_halfedges()) {
      m_.resize(m_.number_of_vertices(), idx(used_ + 16), m_.number_of_faces()); // twice the edges made
      out_next_.resize(m_.number_of_halfedges());
    }
    const std::size_t h = used_;
    used_ += 2;
    m_.set_target(H(idx(h)), vb);
    m_.set_target(H(idx(h + 1)), Vertex_index(idx(a)));
    out_next_[h] = out_head_[a];
    out_head_[a] = static_cast<int>(h);
    out_next_[h + 1] = out_head_[b];
    out_head_[b] = static_cast<int>(h + 1);
    return H(idx(h));
  }
};

// Counts of the subdivided mesh before the templates (hanging nodes included).
void count_subdivided(Refiner& r, const std::vector<int>& leaves, Refinement_report& report) {
  std::vector<char> seen(r.pos.size() + 4 * leaves.size(), 0);
  std::size_t nodes = 0;
  for (int ci : leaves)
    for (int n : r.corner_nodes(r.cells[ci])) {
      if (static_cast<std::size_t>(n) >= seen.size()) seen.resize(2 * n + 1, 0);
      if (!seen[n]) { seen[n] = 1; ++nodes; }
    }
  report.subdivided_elements = leaves.size();
  report.subdivided_nodes = nodes;
}

// Two passes over the leaves. The first, in order, makes the vertices (first use), the
// template centres and the halfedge table; the second writes each face's maps, which depend
// only on its leaf, its nodes and the positions the first pass left, so its two halves run on
// two threads (detail::Side_work), beside the border cycles and boundary tags.
class Assembler {
public:
  // `m` has nv_max vertices, room for the edges and the faces to come (upper bounds, cut to the
  // used ones at finish()), so that the maps and the connectivity are written in place.
  // The lookup tables come made (Halfedge_table's, and `vid` -1 for each of nv_max nodes).
  Assembler(Refiner& r, Mesh& m, const Gear_maps& maps, std::size_t nv_max, std::vector<int>&& out_head,
            std::vector<int>&& out_next, std::vector<int>&& vid, Refinement_report& rep)
      : r_(r), m_(m), M_(maps), table_(m, std::move(out_head), std::move(out_next)), vid_(std::move(vid)), report_(rep) {
    order_.reserve(nv_max);
  }

  // First pass over one leaf.
  void leaf(int ci, const Template_choice& tc) {
    const Cell& c = r_.cells[ci];
    if (tc.kind == 0) {
      std::array<Dyadic, 4> d;
      corner_dyadics(c, d);
      add_face(c, c.nodes, d);
      return;
    }
    // Corners come from the leaf (one may be its parent's centre, which has no key); edge
    // midpoints and the centre by key, shared with the neighbours.
    std::array<Dyadic, 4> cor;
    corner_dyadics(c, cor);
    auto ids = [&](const std::array<Dyadic, 4>& d) {
      std::array<int, 4> n{};
      for (int k = 0; k < 4; ++k) {
        int corner = -1;
        for (int q = 0; q < 4; ++q) if (d[k] == cor[q]) corner = q;
        n[k] = corner >= 0 ? c.nodes[corner] : r_.node(c.face, d[k][0], d[k][1]);
      }
      return n;
    };
    std::array<std::array<Dyadic, 4>, 4> d;
    std::array<int, 4> at;
    const int pieces = template_layout(c, tc, d, at);
    if (tc.kind == 2) ++report_.template2;
    else if (tc.kind == 3) ++report_.halves;
    else { ++report_.template1; ++report_.template1_by_corner[tc.corner]; }
    std::array<std::array<int, 4>, 4> n{};
    for (int p = 0; p < pieces; ++p) n[p] = ids(d[p]);
    if (tc.kind == 3) { // no centre
      for (int p = 0; p < pieces; ++p) add_face(c, n[p], d[p]);
      template_nodes_.push_back(n);
      return;
    }
    const int centre = n[0][at[0]];
    Template_pieces T;
    T.count = pieces;
    T.at = at;
    for (int p = 0; p < pieces; ++p)
      for (int k = 0; k < 4; ++k) T.q[p][k] = r_.pos[n[p][k]];
    const Centre_fit fit = fit_template_centre(T, r_.pos[centre]);
    if (fit.moved) { r_.pos[centre] = fit.at; ++report_.template_centres_moved; }
    for (int p = 0; p < pieces; ++p) add_face(c, n[p], d[p]);
    template_nodes_.push_back(n);
  }

  // After the first pass: the maps of every face (leaves[from, to) on a second thread, from
  // its first face and template there, as the first pass counted them), the table into the mesh.
  void finish(const std::vector<int>& leaves, const std::vector<Template_choice>& choice) {
    const std::size_t nl = leaves.size(), half = nl / 2;
    std::size_t face_at_half = 0, template_at_half = 0;
    for (std::size_t i = 0; i < half; ++i) {
      const int kind = choice[leaves[i]].kind;
      face_at_half += kind == 0 ? 1 : template_layout_count(r_.cells[leaves[i]], choice[leaves[i]]);
      template_at_half += kind != 0;
    }
    table_.release_lookup();
    m_.resize(static_cast<Mesh::size_type>(order_.size()), static_cast<Mesh::size_type>(table_.edges()),
              static_cast<Mesh::size_type>(faces_)); // down to what was used; nothing resizes after this
    std::vector<std::size_t> by_level_2;
    const bool two = nl >= 20000 && Side_work::parallel();
    std::optional<Side_work> second;
    if (two)
      second.emplace(Stage_progress{}, [&](const Stage_progress&) {
        face_maps(leaves, choice, half, nl, face_at_half, template_at_half, by_level_2);
      });
    table_.finish();
    tag_boundary();
    face_maps(leaves, choice, 0, half, 0, 0, report_.elements_by_level);
    if (two) second->join();
    else face_maps(leaves, choice, half, nl, face_at_half, template_at_half, by_level_2);
    auto& by_level = report_.elements_by_level;
    if (by_level_2.size() > by_level.size()) by_level.resize(by_level_2.size(), 0);
    for (std::size_t l = 0; l < by_level_2.size(); ++l) by_level[l] += by_level_2[l];
  }

private:
  Refiner& r_;
  Mesh& m_;
  const Gear_maps& M_;
  Halfedge_table table_;
  std::size_t faces_ = 0;  // faces made by the first pass
  std::vector<int> vid_;   // vertex of each node, or -1
  std::vector<int> order_; // node of each vertex
  std::vector<std::array<std::array<int, 4>, 4>> template_nodes_; // nodes of each template's pieces
  Refinement_report& report_;

  static void corner_dyadics(const Cell& c, std::array<Dyadic, 4>& d) {
    const std::uint32_t s = ONE >> c.level, u0 = c.i * s, v0 = c.j * s;
    d = {Dyadic{u0, v0}, Dyadic{u0 + s, v0}, Dyadic{u0 + s, v0 + s}, Dyadic{u0, v0 + s}};
  }
  static int template_layout_count(const Cell& c, Template_choice tc) {
    std::array<std::array<Dyadic, 4>, 4> d;
    std::array<int, 4> at;
    return template_layout(c, tc, d, at);
  }
  // Vertices and faces are made ahead (the counts are upper bounds) and cut at the end.
  void grow(std::size_t vertices, std::size_t faces) {
    m_.resize(static_cast<Mesh::size_type>(vertices), m_.number_of_edges(), static_cast<Mesh::size_type>(faces));
  }

  [[gnu::always_inline]] int vertex(int n, int face, const Dyadic& d) { // inlined into add_face (as before the storage split)
    if (static_cast<std::size_t>(n) >= vid_.size()) vid_.resize(2 * n + 1, -1);
    if (vid_[n] < 0) {
      if (order_.size() >= m_.number_of_vertices()) grow(2 * order_.size() + 16, m_.number_of_faces());
      vid_[n] = static_cast<int>(order_.size());
      order_.push_back(n);
      const Vertex_index v(static_cast<Mesh::size_type>(vid_[n]));
      m_.point(v) = Point_3(r_.pos[n].x, r_.pos[n].y, 0.0);
      r_.node_maps(n, face, d[0], d[1], M_.logical[v], M_.boundary[v]);
    }
    return vid_[n];
  }

  void add_face(const Cell& c, const std::array<int, 4>& n, const std::array<Dyadic, 4>& d) {
    const std::array<int, 4> vs{vertex(n[0], c.face, d[0]), vertex(n[1], c.face, d[1]), vertex(n[2], c.face, d[2]),
                                vertex(n[3], c.face, d[3])};
    if (faces_ >= m_.number_of_faces()) grow(m_.number_of_vertices(), 2 * faces_ + 16);
    if (!table_.add(vs, Face_index(static_cast<Mesh::size_type>(faces_))))
      throw Error("internal: refined element could not be added conformally");
    ++faces_;
  }

  // Second pass over leaves[from, to): their faces from `face` on, their templates from `tmpl` on.
  void face_maps(const std::vector<int>& leaves, const std::vector<Template_choice>& choice, std::size_t from,
                 std::size_t to, std::size_t face, std::size_t tmpl, std::vector<std::size_t>& by_level) const {
    for (std::size_t i = from; i < to; ++i) {
      const Cell& c = r_.cells[leaves[i]];
      const Template_choice tc = choice[leaves[i]];
      const Face_info& fi = r_.faces[c.face];
      const int level = fi.level + c.level;
      if (tc.kind == 0) {
        std::array<Dyadic, 4> d;
        corner_dyadics(c, d);
        // An input face left whole keeps its transition flag.
        face_map(face++, c, c.nodes, d, level, c.level == 0 ? fi.transition : 0, by_level);
        continue;
      }
      std::array<std::array<Dyadic, 4>, 4> d;
      std::array<int, 4> at;
      const int pieces = template_layout(c, tc, d, at);
      const auto& n = template_nodes_[tmpl++];
      for (int p = 0; p < pieces; ++p) face_map(face++, c, n[p], d[p], tc.kind == 2 ? level + 1 : level, tc.kind, by_level);
    }
  }

  void face_map(std::size_t face, const Cell& c, const std::array<int, 4>& n, const std::array<Dyadic, 4>& d, int level,
                int transition, std::vector<std::size_t>& by_level) const {
    const Face_index f(static_cast<Mesh::size_type>(face));
    const Face_info& fi = r_.faces[c.face];
    M_.patch[f] = fi.patch;
    M_.tooth[f] = fi.tooth;
    M_.level[f] = level;
    M_.transition[f] = transition;
    Corner_logical cl;
    for (int k = 0; k < 4; ++k) cl.uv[k] = r_.logical_at(c.face, d[k][0], d[k][1]);
    M_.corners[f] = cl;
    M_.quality[f] = quad_oddy({r_.pos[n[0]], r_.pos[n[1]], r_.pos[n[2]], r_.pos[n[3]]});
    if (static_cast<std::size_t>(level) >= by_level.size()) by_level.resize(level + 1, 0);
    ++by_level[level];
  }

  // Boundary tags from the input edges.
  void tag_boundary() {
    for (Edge_index e : m_.edges()) {
      if (!m_.is_border(e)) continue;
      const int a = order_[m_.vertex(e, 0).idx()], b = order_[m_.vertex(e, 1).idx()];
      int be = r_.origin[a] >= 0 ? r_.origin[a] : r_.origin[b];
      if (be < 0 && r_.origin[a] <= -2 && r_.origin[b] <= -2) { // both ends are input vertices: the edge joining them
        const auto bh = r_.input.halfedge(Vertex_index(static_cast<Mesh::size_type>(Refiner::input_vertex_of(r_.origin[a]))),
                                          Vertex_index(static_cast<Mesh::size_type>(Refiner::input_vertex_of(r_.origin[b]))));
        if (bh != Mesh::null_halfedge()) be = static_cast<int>(r_.input.edge(bh).idx());
      }
      if (be >= 0) M_.curve[e] = r_.input_maps.curve[Edge_index(static_cast<Mesh::size_type>(be))];
    }
    for (Vertex_index v : m_.vertices())
      if (!m_.is_border(v, false)) M_.boundary[v].curve = -1;
  }
};

} // namespace

Refined_mesh_storage::Refined_mesh_storage(const Refiner& r) {
  // Leaves so far: every split turned one leaf into four. Capacity for the templates (each adds
  // at most three faces and two nodes to its leaf) and the closure's splits: untouched capacity
  // costs no memory, exceeding it only a copy.
  const std::size_t leaves = r.input.number_of_faces() + 3 * r.split_log.size(), nodes = r.pos.size();
  const std::size_t fcap = leaves + leaves / 8 + 4096, vcap = nodes + nodes / 8 + 4096, ecap = vcap + fcap + 1;
  auto make = [this, leaves, nodes, fcap, vcap, ecap](const Stage_progress&) {
    maps = add_gear_maps(mesh);
    mesh.reserve(static_cast<Mesh::size_type>(vcap), static_cast<Mesh::size_type>(ecap), static_cast<Mesh::size_type>(fcap));
    mesh.resize(static_cast<Mesh::size_type>(nodes), static_cast<Mesh::size_type>(nodes + leaves + 1),
                static_cast<Mesh::size_type>(leaves)); // E = V + F - 1 on a disk
  };
  if (leaves >= 20000 && Side_work::parallel()) work_ = std::make_unique<Side_work>(Stage_progress{}, make);
  else make({});
}

Refined_mesh_storage::Refined_mesh_storage(const Refiner& r, Early) {
  // Capacity for two levels everywhere (more costs a copy when the assembly grows it): untouched,
  // it costs no memory, only address space.
  const std::size_t fcap = 16 * r.input.number_of_faces() + 4096, vcap = 16 * r.input.number_of_vertices() + 4096;
  const std::size_t ecap = vcap + fcap + 1;
  const auto caller = std::this_thread::get_id();
  auto grow = [this, fcap, vcap, ecap, caller](const Stage_progress&) {
    maps = add_gear_maps(mesh);
    mesh.reserve(static_cast<Mesh::size_type>(vcap), static_cast<Mesh::size_type>(ecap), static_cast<Mesh::size_type>(fcap));
    if (std::this_thread::get_id() == caller) return; // no thread to be had: the assembly sizes it
    std::size_t nodes = 0, leaves = 0;
    for (;;) {
      const bool last = growth.final.load(std::memory_order_acquire); // the final counts were stored before
      const std::size_t n = growth.nodes.load(std::memory_order_relaxed), l = growth.leaves.load(std::memory_order_relaxed);
      if (n > nodes || l > leaves) {
        nodes = std::max(n, nodes);
        leaves = std::max(l, leaves);
        mesh.resize(static_cast<Mesh::size_type>(nodes), static_cast<Mesh::size_type>(nodes + leaves + 1),
                    static_cast<Mesh::size_type>(leaves)); // E = V + F - 1 on a disk
      }
      if (last) return;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  };
  work_ = std::make_unique<Side_work>(Stage_progress{}, grow);
}

void Refined_mesh_storage::size_final(const Refiner& r) {
  growth.nodes.store(r.pos.size(), std::memory_order_relaxed);
  growth.leaves.store(r.input.number_of_faces() + 3 * r.split_log.size(), std::memory_order_relaxed);
  growth.final.store(true, std::memory_order_release);
}

Refined_mesh_storage::~Refined_mesh_storage() { growth.final.store(true, std::memory_order_release); } // then Side_work's destructor waits

void Refined_mesh_storage::join() {
  if (work_) work_->join();
  work_.reset();
}

Mesh assemble_refined_mesh(Refiner& r, const std::vector<int>& leaves, const std::vector<Template_choice>& choice,
                           Refinement_report& report, Refined_mesh_storage& storage) {
  count_subdivided(r, leaves, report);
  std::size_t nfaces = 0, ntemplates = 0;
  for (int ci : leaves) {
    const int kind = choice[ci].kind;
    nfaces += kind == 0 ? 1 : kind == 1 ? 3 : 4;
    ntemplates += kind != 0;
  }
  const std::size_t nv_max = r.pos.size() + 2 * ntemplates;
  const std::size_t nedges = nv_max + nfaces + 1; // E = V + F - 1 on a disk: room for the section's edges
  // The lookup tables here while the mesh's storage may still be on its way.
  std::vector<int> out_head(nv_max, -1), out_next(2 * nedges), vid(nv_max, -1);
  storage.join();
  Mesh& m = storage.mesh;
  m.resize(static_cast<Mesh::size_type>(nv_max), static_cast<Mesh::size_type>(nedges), static_cast<Mesh::size_type>(nfaces));
  Assembler a(r, m, storage.maps, nv_max, std::move(out_head), std::move(out_next), std::move(vid), report);
  for (int ci : leaves) a.leaf(ci, choice[ci]);
  a.finish(leaves, choice);
  report.new_elements_templates = m.number_of_faces() - report.subdivided_elements;
  report.new_nodes_templates = m.number_of_vertices() - report.subdivided_nodes;
  return std::move(m);
}

} // namespace gearquad::detail
