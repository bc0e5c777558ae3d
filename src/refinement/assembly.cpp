// Phase 3 of the local refinement: the final elements (leaves and template pieces) written
// straight into a Surface_mesh with the gq_ maps. Vertices are added when an element first
// uses them, so only nodes of final elements become vertices.
#include "detail/refiner.h"
#include "detail/quad_builder.h"
#include "gearquad/error.h"
#include "gearquad/quality.h"

namespace gearquad::detail {
namespace {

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

class Assembler {
public:
  Assembler(Refiner& r, Mesh& m, const Gear_maps& maps, std::size_t nv_max, std::size_t nfaces, Refinement_report& rep)
      : r_(r), m_(m), M_(maps), builder_(m, nv_max, 2 * (nv_max + nfaces + 1)), vid_(nv_max, -1), report_(rep) {
    order_.reserve(nv_max);
  }

  void leaf(int ci, const Template_choice& tc) {
    const Cell c = r_.cells[ci];
    std::array<std::uint32_t, 4> U, V;
    r_.corners(c, U, V);
    auto cor = [&](int k) { return Dyadic{U[k % 4], V[k % 4]}; };
    const Face_info& fi = r_.faces[c.face];
    const int level = fi.level + c.level;
    if (tc.kind == 0) {
      // An input face left whole keeps its transition flag.
      emit(c, c.nodes, {cor(0), cor(1), cor(2), cor(3)}, level, c.level == 0 ? fi.transition : 0);
      return;
    }
    // Corners come from the leaf (one may be its parent's centre, which has no key); edge
    // midpoints and the centre by key, shared with the neighbours.
    auto ids = [&](const std::array<Dyadic, 4>& d) {
      std::array<int, 4> n{};
      for (int k = 0; k < 4; ++k) {
        int corner = -1;
        for (int q = 0; q < 4; ++q) if (d[k] == cor(q)) corner = q;
        n[k] = corner >= 0 ? c.nodes[corner] : r_.node(c.face, d[k][0], d[k][1]);
      }
      return n;
    };
    std::array<std::array<Dyadic, 4>, 4> d;
    std::array<int, 4> at;
    const int pieces = template_layout(c, tc, d, at);
    const int lvl = tc.kind == 2 ? level + 1 : level;
    if (tc.kind == 2) ++report_.template2;
    else { ++report_.template1; ++report_.template1_by_corner[tc.corner]; }
    std::array<std::array<int, 4>, 4> n{};
    for (int p = 0; p < pieces; ++p) n[p] = ids(d[p]);
    const int centre = n[0][at[0]];
    Template_pieces T;
    T.count = pieces;
    T.at = at;
    for (int p = 0; p < pieces; ++p)
      for (int k = 0; k < 4; ++k) T.q[p][k] = r_.pos[n[p][k]];
    const Centre_fit fit = fit_template_centre(T, r_.pos[centre]);
    if (fit.moved) { r_.pos[centre] = fit.at; ++report_.template_centres_moved; }
    for (int p = 0; p < pieces; ++p) emit(c, n[p], d[p], lvl, tc.kind);
  }

  void finish() {
    builder_.finish();
    tag_boundary();
  }

private:
  Refiner& r_;
  Mesh& m_;
  const Gear_maps& M_;
  Quad_builder builder_;
  std::vector<int> vid_;   // vertex of each node, or -1
  std::vector<int> order_; // node of each vertex
  Refinement_report& report_;

  Vertex_index vertex(int n, int face, const Dyadic& d) {
    if (static_cast<std::size_t>(n) >= vid_.size()) vid_.resize(2 * n + 1, -1);
    if (vid_[n] < 0) {
      vid_[n] = static_cast<int>(order_.size());
      order_.push_back(n);
      const Vertex_index v = m_.add_vertex(Point_3(r_.pos[n].x, r_.pos[n].y, 0.0));
      r_.node_maps(n, face, d[0], d[1], M_.logical[v], M_.boundary[v]);
    }
    return Vertex_index(static_cast<Mesh::size_type>(vid_[n]));
  }

  void emit(const Cell& c, const std::array<int, 4>& n, const std::array<Dyadic, 4>& d, int level, int transition) {
    const std::array<Vec2, 4> pts{r_.pos[n[0]], r_.pos[n[1]], r_.pos[n[2]], r_.pos[n[3]]};
    const Face_index f = builder_.add({vertex(n[0], c.face, d[0]), vertex(n[1], c.face, d[1]), vertex(n[2], c.face, d[2]),
                                       vertex(n[3], c.face, d[3])});
    if (f == Mesh::null_face()) throw Error("internal: refined element could not be added conformally");
    const Face_info& fi = r_.faces[c.face];
    M_.patch[f] = fi.patch;
    M_.tooth[f] = fi.tooth;
    M_.level[f] = level;
    M_.transition[f] = transition;
    Corner_logical cl;
    for (int k = 0; k < 4; ++k) cl.uv[k] = r_.logical_at(c.face, d[k][0], d[k][1]);
    M_.corners[f] = cl;
    M_.quality[f] = quad_oddy(pts);
    auto& by_level = report_.elements_by_level;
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

Mesh assemble_refined_mesh(Refiner& r, const std::vector<int>& leaves, const std::vector<Template_choice>& choice,
                           Refinement_report& report) {
  count_subdivided(r, leaves, report);
  Mesh m;
  const Gear_maps M = add_gear_maps(m);
  std::size_t nfaces = 0, ntemplates = 0;
  for (int ci : leaves) {
    const int kind = choice[ci].kind;
    nfaces += kind == 0 ? 1 : kind == 1 ? 3 : 4;
    ntemplates += kind != 0;
  }
  const std::size_t nv_max = r.pos.size() + 2 * ntemplates;
  m.reserve(nv_max, nv_max + nfaces + 1, nfaces);
  Assembler a(r, m, M, nv_max, nfaces, report);
  for (int ci : leaves) a.leaf(ci, choice[ci]);
  a.finish();
  report.new_elements_templates = m.number_of_faces() - report.subdivided_elements;
  report.new_nodes_templates = m.number_of_vertices() - report.subdivided_nodes;
  return m;
}

} // namespace gearquad::detail
