// Node identity of the refinement quadtree across input faces (detail/refiner.h).
#include "detail/refiner.h"
#include "detail/side_work.h"
#include "gearquad/error.h"

#include <cmath>

namespace gearquad::detail {

Refiner::Refiner(const Gear_model& m, const Mesh& in)
    : model(m), input(in), input_maps(gear_maps(in, "refine_locally")) {
  for (int k : model.section.indices) {
    tooth_slot[k] = static_cast<int>(tooth_cos.size());
    tooth_cos.push_back(std::cos(model.section.rotation(k)));
    tooth_sin.push_back(std::sin(model.section.rotation(k)));
  }
  const std::size_t nf = input.number_of_faces() + input.number_of_removed_faces();
  faces.resize(nf);
  root.assign(nf, -1);
  std::vector<Face_index> list(input.faces().begin(), input.faces().end());
  // Each face's setup reads only the input: two halves on two threads for big meshes, the
  // first error in face order thrown (the second half's only when the first has none).
  const std::size_t n = list.size();
  split_in_two(0, n / 2, n, 20000, [&](std::size_t from, std::size_t to) { for (std::size_t i = from; i < to; ++i) setup_face(list[i]); });
  cells.reserve(n);
  for (Face_index f : list) {
    root[f.idx()] = static_cast<int>(cells.size());
    cells.push_back({static_cast<int>(f.idx()), 0, 0, 0, -1});
  }
}

// faces[f] from the input mesh and its maps.
void Refiner::setup_face(Face_index f) {
  Face_info& fi = faces[f.idx()];
  int k = 0;
  std::array<Halfedge_index, 4> hs;
  for (auto g : CGAL::halfedges_around_face(input.halfedge(f), input)) { if (k < 4) hs[k] = g; ++k; }
  if (k != 4) throw Error("refine_locally needs an all-quad mesh: face " + std::to_string(f.idx()) + " has " +
                          std::to_string(k) + " vertices");
  fi.uv = input_maps.corners[f];
  fi.patch = input_maps.patch[f];
  fi.tooth = input_maps.tooth[f];
  fi.level = input_maps.level[f];
  fi.transition = input_maps.transition[f];
  if (fi.patch < 0 || fi.patch > 7 || !tooth_slot.count(fi.tooth))
    throw Error("refine_locally: face " + std::to_string(f.idx()) + " has patch " + std::to_string(fi.patch) +
                " and tooth " + std::to_string(fi.tooth) + ", which the model's section does not hold: refine "
                "a mesh made from this model");
  // Corner 0 is the vertex at the logical corner uv[0]: find it rather than assume where
  // the face's halfedge starts.
  const Vec2 c0 = rotate(patch_point(model.decomposition, fi.patch, fi.uv.uv[0][0], fi.uv.uv[0][1]),
                         model.section.rotation(fi.tooth));
  int start = 0;
  double best = 1e300;
  for (int q = 0; q < 4; ++q) {
    const auto& p = input.point(input.source(hs[q]));
    const double d = std::hypot(p.x() - c0.x, p.y() - c0.y);
    if (d < best) { best = d; start = q; }
  }
  for (int q = 0; q < 4; ++q) { fi.v[q] = input.source(hs[(start + q) % 4]); fi.e[q] = input.edge(hs[(start + q) % 4]); }
}

// Every (face, U, V) that denotes the same point as (f, U, V).
void Refiner::aliases(int f, std::uint32_t U, std::uint32_t V, std::vector<std::array<std::uint32_t, 3>>& out) const {
  out.clear();
  int edge = -1;
  std::uint32_t epos = 0;
  const Key k = key_of(f, U, V, &edge, &epos);
  if ((k >> 62) == 0) {
    const Vertex_index v(static_cast<Mesh::size_type>(k));
    for (Face_index g : CGAL::faces_around_target(input.halfedge(v), input)) {
      if (g == Mesh::null_face()) continue;
      const Face_info& gi = faces[g.idx()];
      for (int c = 0; c < 4; ++c)
        if (gi.v[c] == v) {
          static const std::uint32_t CU[4] = {0, ONE, ONE, 0}, CV[4] = {0, 0, ONE, ONE};
          out.push_back({static_cast<std::uint32_t>(g.idx()), CU[c], CV[c]});
        }
    }
    return;
  }
  out.push_back({static_cast<std::uint32_t>(f), U, V});
  if ((k >> 62) != 1) return;
  const Edge_index e(static_cast<Mesh::size_type>(edge));
  for (int side = 0; side < 2; ++side) {
    const Face_index g = input.face(input.halfedge(e, side));
    if (g == Mesh::null_face() || static_cast<int>(g.idx()) == f) continue;
    const Face_info& gi = faces[g.idx()];
    for (int kk = 0; kk < 4; ++kk)
      if (gi.e[kk] == e) {
        const bool forward = gi.v[kk].idx() < gi.v[(kk + 1) % 4].idx();
        const std::uint32_t s = forward ? epos : ONE - epos;
        std::uint32_t u = 0, vv = 0;
        switch (kk) {
        case 0: u = s; vv = 0; break;
        case 1: u = ONE; vv = s; break;
        case 2: u = ONE - s; vv = ONE; break;
        default: u = 0; vv = ONE - s; break;
        }
        out.push_back({static_cast<std::uint32_t>(g.idx()), u, vv});
      }
  }
}

// All leaves touching the point (f, U, V), across input faces (of depth below `below`).
void Refiner::leaves_touching(int f, std::uint32_t U, std::uint32_t V, std::vector<int>& out, int below) const {
  out.clear();
  aliases(f, U, V, alias_buf);
  for (const auto& a : alias_buf) leaves_at(static_cast<int>(a[0]), a[1], a[2], out, below);
}

std::vector<int> Refiner::leaves() const {
  std::vector<int> out;
  for (std::size_t ci = 0; ci < cells.size(); ++ci) if (cells[ci].child < 0) out.push_back(static_cast<int>(ci));
  return out;
}

// The leaf of the same depth across edge k of cell ci, or -1.
int Refiner::same_level_across(int ci, int k) const {
  const Cell& c = cells[ci];
  const auto m = edge_mid(c, k);
  leaves_touching(c.face, m[0], m[1], touch_buf);
  for (int o : touch_buf) if (o != ci && cells[o].level == c.level) return o;
  return -1;
}

Across Refiner::across(int ci, int k) const {
  const Cell& c = cells[ci];
  const auto m = edge_mid(c, k);
  leaves_touching(c.face, m[0], m[1], touch_buf);
  Across a = Across::boundary;
  for (int o : touch_buf) {
    if (o == ci) continue;
    const int l = cells[o].level;
    if (l > c.level) return Across::finer;
    a = l == c.level ? Across::same : Across::coarser;
  }
  return a;
}

// Logical coordinates and boundary parameter of node n, seen from face f at (U, V).
void Refiner::node_maps(int n, int f, std::uint32_t U, std::uint32_t V, Logical& lgc, Boundary_param& b) const {
  if (origin[n] <= -2) {
    const Vertex_index v(static_cast<Mesh::size_type>(input_vertex_of(origin[n])));
    lgc = input_maps.logical[v];
    b = input_maps.boundary[v];
    return;
  }
  const Face_info& fi = faces[f];
  const auto lg = logical_at(f, U, V);
  lgc = {fi.tooth, fi.patch, lg[0], lg[1]};
  b = {fi.tooth, -1, 0.0};
  if (origin[n] >= 0 && input.is_border(Edge_index(static_cast<Mesh::size_type>(origin[n])))) b = boundary_param(fi, lg);
}

// Boundary curve and its t for a node on a patch side (exact: the side's parameter is linear
// in the curve's).
Boundary_param Refiner::boundary_param(const Face_info& fi, const std::array<double, 2>& lg) const {
  const Patch& P = patches()[fi.patch];
  int side;
  double u;
  if (lg[1] == 0.0) { side = side_bottom; u = lg[0]; }
  else if (lg[1] == 1.0) { side = side_top; u = lg[0]; }
  else if (lg[0] == 0.0) { side = side_left; u = lg[1]; }
  else if (lg[0] == 1.0) { side = side_right; u = lg[1]; }
  else return {fi.tooth, -1, 0.0};
  const Patch_side ps = P.sides[side];
  const On_boundary& ob = model.decomposition.on_boundary[ps.curve];
  if (ob.curve < 0) return {fi.tooth, -1, 0.0};
  const double tk = ps.reversed ? 1.0 - u : u;
  return {fi.tooth, ob.curve, ob.t0 + (ob.t1 - ob.t0) * tk};
}

} // namespace gearquad::detail
