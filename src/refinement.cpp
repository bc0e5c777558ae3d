#include "gearquad/refinement.h"
#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/quality.h"
#include "detail/exact.h"
#include "detail/quad_builder.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <unordered_map>
#include <unordered_set>

namespace gearquad {

// ---------------------------------------------------------------------------------------------
// Refinement areas: exact tests on the element's straight-edged quad.

namespace {

// Sign of (squared distance from c to segment [p, s]) - r^2, exactly: interval arithmetic
// decides almost every case, exact rationals (Epeck) the rest.
CGAL::Comparison_result compare_distance_to_segment(const Vec2& c, const Vec2& p, const Vec2& s, double r) {
  {
    CGAL::Protect_FPU_rounding<true> guard;
    using I = CGAL::Interval_nt<false>;
    try {
      const I px(p.x), py(p.y), sx(s.x), sy(s.y), cx(c.x), cy(c.y), rr = I(r) * I(r);
      const I vx = sx - px, vy = sy - py, wx = cx - px, wy = cy - py;
      if (CGAL::make_certain(vx * wx + vy * wy <= 0)) return CGAL::make_certain(CGAL::compare(wx * wx + wy * wy, rr));
      const I ux = cx - sx, uy = cy - sy;
      if (CGAL::make_certain(ux * vx + uy * vy >= 0)) return CGAL::make_certain(CGAL::compare(ux * ux + uy * uy, rr));
      const I cr = vx * wy - vy * wx;
      return CGAL::make_certain(CGAL::compare(cr * cr, rr * (vx * vx + vy * vy)));
    } catch (CGAL::Uncertain_conversion_exception&) {
    }
  }
  using EK = CGAL::Exact_predicates_exact_constructions_kernel;
  const EK::Segment_2 seg(EK::Point_2(p.x, p.y), EK::Point_2(s.x, s.y));
  return CGAL::compare(CGAL::squared_distance(EK::Point_2(c.x, c.y), seg), EK::FT(r) * EK::FT(r));
}

} // namespace

bool quad_meets_area(const std::array<Vec2, 4>& q, const Refinement_area& a) {
  using detail::to_cgal;
  using P2 = detail::Point_2;
  const std::array<P2, 4> Q{to_cgal(q[0]), to_cgal(q[1]), to_cgal(q[2]), to_cgal(q[3])};
  if (a.kind == Refinement_area::Kind::circle) {
    // Meets the disk iff the centre is inside the quad or some edge comes within r of it.
    const P2 c = to_cgal(a.centre);
    if (CGAL::bounded_side_2(Q.begin(), Q.end(), c, detail::K()) != CGAL::ON_UNBOUNDED_SIDE) return true;
    for (int k = 0; k < 4; ++k) {
      // Cheap rejection first: the segment's bounding box farther than r from the centre.
      const Vec2 &p = q[k], &s = q[(k + 1) % 4];
      const double dx = std::max({std::min(p.x, s.x) - a.centre.x, a.centre.x - std::max(p.x, s.x), 0.0});
      const double dy = std::max({std::min(p.y, s.y) - a.centre.y, a.centre.y - std::max(p.y, s.y), 0.0});
      if (dx > a.radius * (1 + 1e-9) || dy > a.radius * (1 + 1e-9)) continue;
      if (compare_distance_to_segment(a.centre, p, s, a.radius) != CGAL::LARGER) return true;
    }
    return false;
  }
  // Polygon: some edges cross, or one contains a vertex of the other.
  std::vector<P2> poly;
  for (const auto& p : a.polygon) poly.push_back(to_cgal(p));
  for (int k = 0; k < 4; ++k) {
    const detail::Segment_2 s(Q[k], Q[(k + 1) % 4]);
    for (std::size_t j = 0; j < poly.size(); ++j)
      if (CGAL::do_intersect(s, detail::Segment_2(poly[j], poly[(j + 1) % poly.size()]))) return true;
  }
  if (CGAL::bounded_side_2(poly.begin(), poly.end(), Q[0], detail::K()) != CGAL::ON_UNBOUNDED_SIDE) return true;
  return CGAL::bounded_side_2(Q.begin(), Q.end(), poly[0], detail::K()) != CGAL::ON_UNBOUNDED_SIDE;
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr int D = 20;                  // dyadic resolution: levels up to 19 below a base element
constexpr uint32_t ONE = 1u << D;

struct Cell {
  int face;
  int level;
  uint32_t i, j;
  int child = -1;                  // first of four consecutive children, or -1 for a leaf
  std::array<int, 4> nodes{-1, -1, -1, -1}; // corner node ids once known
};

enum class Across { boundary, same, finer, coarser };

struct Face_info {
  std::array<Vertex_index, 4> v;
  std::array<Edge_index, 4> e;      // edge k joins v[k] and v[k+1]
  Corner_logical uv;
  int patch = 0, tooth = 0;
};

using Key = uint64_t;

// Open-addressing hash map Key -> int (no erase), much lighter than std::unordered_map on the
// millions of lookups that node identification and the frontier sets make.
class Key_map {
public:
  explicit Key_map(std::size_t expected = 16) { rehash(std::max<std::size_t>(16, expected * 10 / 7 + 1)); }
  int* find(Key k) {
    for (std::size_t i = slot(k);; i = (i + 1) & mask_) {
      if (slots_[i].key == empty) return nullptr;
      if (slots_[i].key == k) return &slots_[i].value;
    }
  }
  const int* find(Key k) const { return const_cast<Key_map*>(this)->find(k); }
  bool contains(Key k) const { return find(k) != nullptr; }
  /// Inserts (k, v) unless k is present; returns the stored value and whether it was inserted.
  std::pair<int*, bool> insert(Key k, int v) {
    if (10 * (size_ + 1) > 7 * slots_.size()) rehash(slots_.size() * 2); // linear probing stays short at 0.7
    for (std::size_t i = slot(k);; i = (i + 1) & mask_) {
      if (slots_[i].key == k) return {&slots_[i].value, false};
      if (slots_[i].key == empty) { slots_[i] = {k, v}; ++size_; return {&slots_[i].value, true}; }
    }
  }
  /// Starts loading the slot of k into the cache (the table is far larger than the cache, so
  /// several lookups issued together overlap their misses).
  void prefetch(Key k) const { __builtin_prefetch(&slots_[slot(k)]); }
  std::size_t size() const { return size_; }
  void clear() { std::fill(slots_.begin(), slots_.end(), Slot{}); size_ = 0; }

private:
  static constexpr Key empty = ~Key(0);
  struct Slot { Key key = empty; int value = 0; }; // key and value in one cache line: one miss
  std::vector<Slot> slots_;
  std::size_t mask_ = 0, size_ = 0;
  std::size_t slot(Key k) const {
    k += 0x9e3779b97f4a7c15ull; // splitmix64 finalizer spreads the structured keys
    k = (k ^ (k >> 30)) * 0xbf58476d1ce4e5b9ull;
    k = (k ^ (k >> 27)) * 0x94d049bb133111ebull;
    return static_cast<std::size_t>(k ^ (k >> 31)) & mask_;
  }
  void rehash(std::size_t cap) {
    std::size_t c = 16;
    while (c < cap) c <<= 1;
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(c, Slot{});
    mask_ = c - 1;
    size_ = 0;
    for (const Slot& e : old) if (e.key != empty) insert(e.key, e.value);
  }
};

struct Refiner {
  const Base_mesh& base;
  const Mesh& bm;
  Gear_maps bmaps;
  std::vector<Face_info> faces;
  std::vector<Cell> cells;
  std::vector<int> root;
  // Nodes.
  Key_map node_of;
  std::vector<Vec2> pos;
  // Where a node lies: on base edge e (>= 0), at base vertex v (-2 - v), or inside a base face (-1).
  std::vector<int> origin;
  static int base_vertex_of(int origin) { return -2 - origin; }
  std::vector<double> tooth_cos, tooth_sin;
  std::unordered_map<int, int> tooth_slot;

  explicit Refiner(const Base_mesh& b) : base(b), bm(b.mesh), bmaps(gear_maps(b.mesh, "refine_locally")) {
    for (int k : base.section.indices) {
      tooth_slot[k] = static_cast<int>(tooth_cos.size());
      tooth_cos.push_back(std::cos(base.section.rotation(k)));
      tooth_sin.push_back(std::sin(base.section.rotation(k)));
    }
    faces.resize(bm.number_of_faces());
    for (Face_index f : bm.faces()) {
      Face_info& fi = faces[f.idx()];
      int k = 0;
      std::array<Mesh::Halfedge_index, 4> hs;
      for (auto g : CGAL::halfedges_around_face(bm.halfedge(f), bm)) { if (k < 4) hs[k] = g; ++k; }
      if (k != 4) throw Error("refinement needs an all-quad base mesh");
      fi.uv = bmaps.corners[f];
      fi.patch = bmaps.patch[f];
      fi.tooth = bmaps.tooth[f];
      // Corner 0 is the vertex at the logical corner uv[0]: find it rather than assume where
      // the face's halfedge starts.
      const Vec2 c0 = rotate(patch_point(base.decomposition, fi.patch, fi.uv.uv[0][0], fi.uv.uv[0][1]),
                             base.section.rotation(fi.tooth));
      int start = 0;
      double best = 1e300;
      for (int q = 0; q < 4; ++q) {
        const auto& p = bm.point(bm.source(hs[q]));
        const double d = std::hypot(p.x() - c0.x, p.y() - c0.y);
        if (d < best) { best = d; start = q; }
      }
      for (int q = 0; q < 4; ++q) { fi.v[q] = bm.source(hs[(start + q) % 4]); fi.e[q] = bm.edge(hs[(start + q) % 4]); }
      root.push_back(static_cast<int>(cells.size()));
      cells.push_back({static_cast<int>(f.idx()), 0, 0, 0, -1});
    }
  }

  // Logical coordinates of a dyadic point of face f.
  std::array<double, 2> logical_at(int f, uint32_t U, uint32_t V) const {
    const double u = static_cast<double>(U) / ONE, v = static_cast<double>(V) / ONE;
    const auto& c = faces[f].uv.uv;
    return {(1 - u) * (1 - v) * c[0][0] + u * (1 - v) * c[1][0] + u * v * c[2][0] + (1 - u) * v * c[3][0],
            (1 - u) * (1 - v) * c[0][1] + u * (1 - v) * c[1][1] + u * v * c[2][1] + (1 - u) * v * c[3][1]};
  }

  Key key_of(int f, uint32_t U, uint32_t V, int* edge = nullptr, uint32_t* epos = nullptr) const {
    const Face_info& fi = faces[f];
    int corner = -1;
    if (U == 0 && V == 0) corner = 0;
    else if (U == ONE && V == 0) corner = 1;
    else if (U == ONE && V == ONE) corner = 2;
    else if (U == 0 && V == ONE) corner = 3;
    if (corner >= 0) return static_cast<Key>(fi.v[corner].idx());
    int k = -1;
    uint32_t s = 0;
    if (V == 0) { k = 0; s = U; }
    else if (U == ONE) { k = 1; s = V; }
    else if (V == ONE) { k = 2; s = ONE - U; }
    else if (U == 0) { k = 3; s = ONE - V; }
    if (k >= 0) {
      const bool forward = fi.v[k].idx() < fi.v[(k + 1) % 4].idx();
      const uint32_t cs = forward ? s : ONE - s;
      if (edge) { *edge = static_cast<int>(fi.e[k].idx()); *epos = cs; }
      return (Key(1) << 62) | (static_cast<Key>(fi.e[k].idx()) << 21) | cs;
    }
    return (Key(2) << 62) | (static_cast<Key>(f) << 40) | (static_cast<Key>(U) << 20) | V;
  }

  int node(int f, uint32_t U, uint32_t V) {
    int edge = -1;
    uint32_t epos = 0;
    const Key k = key_of(f, U, V, &edge, &epos);
    const int id = static_cast<int>(pos.size());
    const auto ins = node_of.insert(k, id);
    if (!ins.second) return *ins.first;
    if ((k >> 62) == 0) {
      const Vertex_index v(static_cast<Mesh::size_type>(k));
      pos.push_back({bm.point(v).x(), bm.point(v).y()});
      origin.push_back(-2 - static_cast<int>(v.idx()));
      return id;
    }
    pos.push_back(tfi_point(f, U, V));
    origin.push_back(edge);
    return id;
  }

  // The centre of a cell being split: inside the cell, so only its children ever use it (they
  // get it here) and nothing looks it up by key: it skips the node table.
  int centre_node(int f, uint32_t U, uint32_t V) {
    const int id = static_cast<int>(pos.size());
    pos.push_back(tfi_point(f, U, V));
    origin.push_back(-1);
    return id;
  }
  Vec2 tfi_point(int f, uint32_t U, uint32_t V) const {
    const Face_info& fi = faces[f];
    const auto lg = logical_at(f, U, V);
    const Vec2 p = patch_point(base.decomposition, fi.patch, lg[0], lg[1]);
    const int ts = tooth_slot.at(fi.tooth);
    return {tooth_cos[ts] * p.x - tooth_sin[ts] * p.y, tooth_sin[ts] * p.x + tooth_cos[ts] * p.y};
  }

  // Logical coordinates and boundary parameter of node n, seen from face f at (U, V).
  void node_maps(int n, int f, uint32_t U, uint32_t V, Logical& lgc, Boundary_param& b) const {
    if (origin[n] <= -2) {
      const Vertex_index v(static_cast<Mesh::size_type>(base_vertex_of(origin[n])));
      lgc = bmaps.logical[v];
      b = bmaps.boundary[v];
      return;
    }
    const Face_info& fi = faces[f];
    const auto lg = logical_at(f, U, V);
    lgc = {fi.tooth, fi.patch, lg[0], lg[1]};
    b = {fi.tooth, -1, 0.0};
    if (origin[n] >= 0 && bm.is_border(Edge_index(static_cast<Mesh::size_type>(origin[n])))) b = boundary_param(fi, lg);
  }

  // Boundary curve and its t for a node on a patch side (exact: the side's parameter is linear
  // in the curve's).
  Boundary_param boundary_param(const Face_info& fi, const std::array<double, 2>& lg) const {
    const Patch& P = patches()[fi.patch];
    int side;
    double u;
    if (lg[1] == 0.0) { side = side_bottom; u = lg[0]; }
    else if (lg[1] == 1.0) { side = side_top; u = lg[0]; }
    else if (lg[0] == 0.0) { side = side_left; u = lg[1]; }
    else if (lg[0] == 1.0) { side = side_right; u = lg[1]; }
    else return {fi.tooth, -1, 0.0};
    const Patch_side ps = P.sides[side];
    const On_boundary& ob = base.decomposition.on_boundary[ps.curve];
    if (ob.curve < 0) return {fi.tooth, -1, 0.0};
    const double tk = ps.reversed ? 1.0 - u : u;
    return {fi.tooth, ob.curve, ob.t0 + (ob.t1 - ob.t0) * tk};
  }

  // Dyadic corners of a cell: (0,0), (1,0), (1,1), (0,1) in its face's local square.
  void corners(const Cell& c, std::array<uint32_t, 4>& U, std::array<uint32_t, 4>& V) const {
    const uint32_t s = ONE >> c.level, u0 = c.i * s, v0 = c.j * s;
    U = {u0, u0 + s, u0 + s, u0};
    V = {v0, v0, v0 + s, v0 + s};
  }
  std::array<int, 4> corner_nodes(Cell& c) {
    if (c.nodes[0] >= 0) return c.nodes;
    std::array<uint32_t, 4> U, V;
    corners(c, U, V);
    c.nodes = {node(c.face, U[0], V[0]), node(c.face, U[1], V[1]), node(c.face, U[2], V[2]), node(c.face, U[3], V[3])};
    return c.nodes;
  }

  void split(int ci) {
    corner_nodes(cells[ci]); // children inherit them, and the frontier test needs every split cell's nodes
    const Cell c = cells[ci];
    split_log.push_back(ci);
    if (c.level + 1 >= D) throw Error("refinement deeper than 19 levels below a base element");
    const int first = static_cast<int>(cells.size());
    cells[ci].child = first;
    const uint32_t i2 = c.i * 2, j2 = c.j * 2;
    const int l = c.level + 1;
    // Children share the parent's corners; their other corners are found once here.
    const auto pn = c.nodes;
    cells.push_back({c.face, l, i2, j2, -1, {pn[0], -1, -1, -1}});
    cells.push_back({c.face, l, i2 + 1, j2, -1, {-1, pn[1], -1, -1}});
    cells.push_back({c.face, l, i2 + 1, j2 + 1, -1, {-1, -1, pn[2], -1}});
    cells.push_back({c.face, l, i2, j2 + 1, -1, {-1, -1, -1, pn[3]}});
    const uint32_t s = ONE >> l, u0 = i2 * s, v0 = j2 * s;
    for (const auto& uv : {std::array<uint32_t, 2>{u0 + s, v0}, {u0 + 2 * s, v0 + s}, {u0 + s, v0 + 2 * s}, {u0, v0 + s}})
      node_of.prefetch(key_of(c.face, uv[0], uv[1]));
    const int b = node(c.face, u0 + s, v0), r = node(c.face, u0 + 2 * s, v0 + s);
    const int t = node(c.face, u0 + s, v0 + 2 * s), lft = node(c.face, u0, v0 + s);
    const int o = centre_node(c.face, u0 + s, v0 + s);
    cells[first].nodes = {pn[0], b, o, lft};
    cells[first + 1].nodes = {b, pn[1], r, o};
    cells[first + 2].nodes = {o, r, pn[2], t};
    cells[first + 3].nodes = {lft, o, t, pn[3]};
  }

  // Leaves of face f whose closed square contains (U, V).
  void leaves_at(int f, uint32_t U, uint32_t V, std::vector<int>& out) const {
    int stack[4 * D + 8];
    int top = 0;
    stack[top++] = root[f];
    while (top > 0) {
      const int ci = stack[--top];
      const Cell& c = cells[ci];
      const uint32_t s = ONE >> c.level, u0 = c.i * s, v0 = c.j * s;
      if (U < u0 || U > u0 + s || V < v0 || V > v0 + s) continue;
      if (c.child < 0) out.push_back(ci);
      else for (int k = 0; k < 4; ++k) stack[top++] = c.child + k;
    }
  }

  // Every (face, U, V) that denotes the same point as (f, U, V).
  void aliases(int f, uint32_t U, uint32_t V, std::vector<std::array<uint32_t, 3>>& out) const {
    out.clear();
    int edge = -1;
    uint32_t epos = 0;
    const Key k = key_of(f, U, V, &edge, &epos);
    if ((k >> 62) == 0) {
      const Vertex_index v(static_cast<Mesh::size_type>(k));
      for (Face_index g : CGAL::faces_around_target(bm.halfedge(v), bm)) {
        if (g == Mesh::null_face()) continue;
        const Face_info& gi = faces[g.idx()];
        for (int c = 0; c < 4; ++c)
          if (gi.v[c] == v) {
            static const uint32_t CU[4] = {0, ONE, ONE, 0}, CV[4] = {0, 0, ONE, ONE};
            out.push_back({static_cast<uint32_t>(g.idx()), CU[c], CV[c]});
          }
      }
      return;
    }
    out.push_back({static_cast<uint32_t>(f), U, V});
    if ((k >> 62) == 1) {
      const Edge_index e(static_cast<Mesh::size_type>(edge));
      for (int side = 0; side < 2; ++side) {
        const Face_index g = bm.face(bm.halfedge(e, side));
        if (g == Mesh::null_face() || static_cast<int>(g.idx()) == f) continue;
        const Face_info& gi = faces[g.idx()];
        for (int kk = 0; kk < 4; ++kk)
          if (gi.e[kk] == e) {
            const bool forward = gi.v[kk].idx() < gi.v[(kk + 1) % 4].idx();
            const uint32_t s = forward ? epos : ONE - epos;
            uint32_t u = 0, vv = 0;
            switch (kk) {
            case 0: u = s; vv = 0; break;
            case 1: u = ONE; vv = s; break;
            case 2: u = ONE - s; vv = ONE; break;
            default: u = 0; vv = ONE - s; break;
            }
            out.push_back({static_cast<uint32_t>(g.idx()), u, vv});
          }
      }
    }
  }

  // All leaves touching the point (f, U, V), across base faces.
  void leaves_touching(int f, uint32_t U, uint32_t V, std::vector<int>& out) const {
    out.clear();
    aliases(f, U, V, alias_buf);
    for (const auto& a : alias_buf) leaves_at(static_cast<int>(a[0]), a[1], a[2], out);
  }
  mutable std::vector<std::array<uint32_t, 3>> alias_buf;
  mutable std::vector<int> touch_buf;

  std::array<Vec2, 4> quad_of(Cell& c) {
    const auto n = corner_nodes(c);
    return {pos[n[0]], pos[n[1]], pos[n[2]], pos[n[3]]};
  }

  // Refines leaves meeting areas below their level, then balances (strong 2:1).
  std::size_t subdivide(const Refinement_options& o) {
    std::deque<int> work;
    for (std::size_t ci = 0; ci < cells.size(); ++ci) if (cells[ci].child < 0) work.push_back(static_cast<int>(ci));
    struct Box { double x0, y0, x1, y1; };
    std::vector<Box> boxes;
    for (const auto& a : o.areas) {
      if (a.kind == Refinement_area::Kind::circle)
        boxes.push_back({a.centre.x - a.radius, a.centre.y - a.radius, a.centre.x + a.radius, a.centre.y + a.radius});
      else {
        Box b{1e300, 1e300, -1e300, -1e300};
        for (const auto& p : a.polygon) { b.x0 = std::min(b.x0, p.x); b.y0 = std::min(b.y0, p.y); b.x1 = std::max(b.x1, p.x); b.y1 = std::max(b.y1, p.y); }
        boxes.push_back(b);
      }
    }
    while (!work.empty()) {
      const int ci = work.front();
      work.pop_front();
      if (cells[ci].child >= 0) continue;
      const auto q = quad_of(cells[ci]);
      double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
      for (const auto& p : q) { x0 = std::min(x0, p.x); y0 = std::min(y0, p.y); x1 = std::max(x1, p.x); y1 = std::max(y1, p.y); }
      for (std::size_t a = 0; a < o.areas.size(); ++a) {
        if (cells[ci].level >= o.areas[a].level) continue;
        const Box& b = boxes[a];
        const double m = 1e-9 * (1 + std::abs(b.x1) + std::abs(b.y1));
        if (x1 < b.x0 - m || x0 > b.x1 + m || y1 < b.y0 - m || y0 > b.y1 + m) continue;
        if (!quad_meets_area(q, o.areas[a])) continue;
        split(ci);
        for (int k = 0; k < 4; ++k) work.push_back(cells[ci].child + k);
        break;
      }
    }
    return balance();
  }

  // Strong 2:1 balance as a ripple over the cells split since the last call: the children of a
  // split cell P have level(P) + 1, so every leaf touching P must have at least level(P). A leaf
  // touching a child also touches P, and a coarser leaf touching P contains a corner of P (its
  // edge holds P's whole edge), so P's corners are the only places to look.
  std::size_t balance() {
    std::size_t splits = 0;
    std::vector<int> touching;
    for (; balanced_upto < split_log.size(); ++balanced_upto) {
      const Cell c = cells[split_log[balanced_upto]];
      if (c.level == 0) continue;
      std::array<uint32_t, 4> U, V;
      corners(c, U, V);
      // The corner at the parent's centre is touched only by the parent's other children.
      const int at_parent_centre = (c.i & 1) ? ((c.j & 1) ? 0 : 3) : ((c.j & 1) ? 1 : 2);
      for (int k = 0; k < 4; ++k)
        for (bool again = k != at_parent_centre; again;) { // a split leaf's children may still be too coarse here
          again = false;
          leaves_touching(c.face, U[k], V[k], touching);
          for (int t : touching)
            if (cells[t].level < c.level && cells[t].child < 0) { // split() appends t to the log
              split(t);
              ++splits;
              again = true;
            }
        }
    }
    return splits;
  }
  std::vector<int> split_log;
  std::size_t balanced_upto = 0;

  std::vector<int> leaves() const {
    std::vector<int> out;
    for (std::size_t ci = 0; ci < cells.size(); ++ci) if (cells[ci].child < 0) out.push_back(static_cast<int>(ci));
    return out;
  }

  // Dyadic coordinates of the midpoint of edge k (corner k to k+1) of a cell.
  static std::array<uint32_t, 2> edge_mid(const Cell& c, int k) {
    static const uint32_t du[4] = {1, 2, 1, 0}, dv[4] = {0, 1, 2, 1};
    const uint32_t s = ONE >> c.level, h = s / 2;
    return {c.i * s + du[k] * h, c.j * s + dv[k] * h};
  }
  // Key of the midpoint of edge k of a cell: it identifies the edge.
  Key mid_key(const Cell& c, int k) const {
    const auto m = edge_mid(c, k);
    return key_of(c.face, m[0], m[1]);
  }
  Key corner_key(const Cell& c, int k) const {
    std::array<uint32_t, 4> U, V;
    corners(c, U, V);
    return key_of(c.face, U[k], V[k]);
  }


  // The leaf of the same level across edge k of cell ci, or -1.
  int same_level_across(int ci, int k) const {
    const Cell& c = cells[ci];
    const auto m = edge_mid(c, k);
    leaves_touching(c.face, m[0], m[1], touch_buf);
    for (int o : touch_buf) if (o != ci && cells[o].level == c.level) return o;
    return -1;
  }

  Across across(int ci, int k) const {
    const Cell& c = cells[ci];
    const auto m = edge_mid(c, k);
    std::vector<int>& t = touch_buf;
    leaves_touching(c.face, m[0], m[1], t);
    Across a = Across::boundary;
    for (int o : t) {
      if (o == ci) continue;
      const int l = cells[o].level;
      if (l > c.level) return Across::finer;
      a = l == c.level ? Across::same : Across::coarser;
    }
    return a;
  }
};

struct Template_choice { uint8_t kind = 0, corner = 0; }; // kind 0 none, 1 template 1 at corner, 2 template 2

} // namespace

Refined_mesh refine_locally(const Base_mesh& base, const Refinement_options& o) {
  const auto t0 = Clock::now();
  for (const auto& a : o.areas) {
    if (a.level < 0 || a.level > std::min(o.max_level, D - 1))
      throw Error("refinement area " + a.name + ": level " + std::to_string(a.level) + " must be within 0.." +
                  std::to_string(std::min(o.max_level, D - 1)));
    if (a.kind == Refinement_area::Kind::circle && !(a.radius > 0.0))
      throw Error("refinement area " + a.name + ": the radius must be positive");
    if (a.kind == Refinement_area::Kind::polygon) {
      if (a.polygon.size() < 3) throw Error("refinement area " + a.name + ": a polygon needs at least 3 vertices");
      if (detail::first_self_crossing(a.polygon).first >= 0)
        throw Error("refinement area " + a.name + ": the polygon is not simple");
    }
  }
  Refiner R(base);
  // Capacity for deep refinement up front: reserved pages that are never touched cost nothing,
  // while regrowing these arrays copies them and faults their pages twice.
  {
    const std::size_t nf = base.mesh.number_of_faces(), nv = base.mesh.number_of_vertices();
    R.cells.reserve(32 * nf + 1024);
    R.pos.reserve(32 * nv + 1024);
    R.origin.reserve(32 * nv + 1024);
  }
  R.node_of = Key_map(8 * base.mesh.number_of_vertices());
  Refined_mesh out;
  out.report.balance_splits = R.subdivide(o);

  // Templates, with a closure that refines a coarser neighbour whenever a template would split
  // its edge; then balance again and start over until nothing conflicts.
  std::vector<int> leaves;
  std::vector<Template_choice> choice;
  for (int pass = 0;; ++pass) {
    if (pass > 64) throw Error("internal: hanging-node removal did not converge");
    leaves = R.leaves();
    choice.assign(R.cells.size(), Template_choice{});
    int max_level = 0;
    for (int ci : leaves) max_level = std::max(max_level, R.cells[ci].level);
    std::vector<int> conflicts;
    std::vector<char> in_conflict(R.cells.size(), 0);
    std::vector<std::vector<int>> by_level(max_level + 1);
    for (int ci : leaves) by_level[R.cells[ci].level].push_back(ci);
    // Across-edge relations only where a decision needs them (transition candidates), memoized.
    Key_map acr_memo(1024);
    std::vector<std::array<Across, 4>> acr_store;
    auto acr = [&](int ci) -> const std::array<Across, 4>& {
      const auto ins = acr_memo.insert(static_cast<Key>(ci), static_cast<int>(acr_store.size()));
      if (ins.second) acr_store.push_back({R.across(ci, 0), R.across(ci, 1), R.across(ci, 2), R.across(ci, 3)});
      return acr_store[*ins.first];
    };
    Key_map split(1024), colour(1024), gindex(1024);
    for (int lvl = 0; lvl < max_level; ++lvl) {
      const auto& L = by_level[lvl];
      if (L.empty()) continue;
      split.clear(); colour.clear(); gindex.clear();
      // Gamma_lvl: edges of level-lvl leaves with finer leaves across; its graph for the
      // alternate activation (nodes by corner key, adjacency in compact arrays).
      std::vector<Key> gkey;
      std::vector<std::vector<int>> gadj;
      auto gnode = [&](Key k) {
        const auto ins = gindex.insert(k, static_cast<int>(gkey.size()));
        if (ins.second) { gkey.push_back(k); gadj.emplace_back(); }
        return *ins.first;
      };
      std::vector<int> touched;
      for (int ci : L) {
        bool t = false;
        for (int k = 0; k < 4; ++k) {
          // Finer across edge k iff the edge's midpoint is a node: only a split cell on the
          // other side can have made it (it is no corner of this leaf or of its ancestors'
          // children).
          if (!R.node_of.contains(R.mid_key(R.cells[ci], k))) continue;
          split.insert(R.mid_key(R.cells[ci], k), 1);
          const int p = gnode(R.corner_key(R.cells[ci], k)), q = gnode(R.corner_key(R.cells[ci], (k + 1) % 4));
          gadj[p].push_back(q);
          gadj[q].push_back(p);
          t = true;
        }
        if (t) touched.push_back(ci);
      }
      if (split.size() == 0) continue;
      // Alternate activation: BFS 2-colouring in key order (deterministic).
      std::vector<int> order(gkey.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
      std::sort(order.begin(), order.end(), [&](int x, int y) { return gkey[x] < gkey[y]; });
      std::vector<int> col(gkey.size(), -1);
      for (int s0 : order) {
        if (col[s0] >= 0) continue;
        std::deque<int> q{s0};
        col[s0] = 1;
        while (!q.empty()) {
          const int x = q.front();
          q.pop_front();
          auto nb = gadj[x];
          std::sort(nb.begin(), nb.end(), [&](int u, int w) { return gkey[u] < gkey[w]; });
          for (int y : nb) if (col[y] < 0) { col[y] = 1 - col[x]; q.push_back(y); }
        }
      }
      for (std::size_t i = 0; i < gkey.size(); ++i) colour.insert(gkey[i], col[i]);
      auto active = [&](int ci, int c) { const int* v = colour.find(R.corner_key(R.cells[ci], c)); return v && *v == 1; };
      // Transition elements: level-lvl leaves with a corner on Gamma; split the edges at their
      // active corners (coarser sides are left to the closure).
      for (int ci : L)
        for (int k = 0; k < 4; ++k) {
          if (!active(ci, k)) continue;
          bool any = false;
          for (int e : {(k + 3) % 4, k}) {
            if (acr(ci)[e] == Across::coarser) continue;
            split.insert(R.mid_key(R.cells[ci], e), 1);
            any = true;
          }
          if (any) touched.push_back(ci);
        }
      // Closure over the touched leaves and whatever the splits reach.
      std::deque<int> work(touched.begin(), touched.end());
      auto add_edge = [&](int ci, int e) {
        const Key mk = R.mid_key(R.cells[ci], e);
        if (split.contains(mk)) return;
        split.insert(mk, 1);
        if (acr(ci)[e] == Across::coarser) {
          // Splitting would put a node inside a coarser element's edge: refine that one.
          const Cell& c = R.cells[ci];
          const auto mid = Refiner::edge_mid(c, e);
          std::vector<int> t;
          R.leaves_touching(c.face, mid[0], mid[1], t);
          for (int x : t) if (R.cells[x].level < c.level && !in_conflict[x]) { in_conflict[x] = 1; conflicts.push_back(x); }
          return;
        }
        const int other = R.same_level_across(ci, e);
        if (other >= 0) work.push_back(other);
      };
      while (!work.empty()) {
        const int ci = work.front();
        work.pop_front();
        std::array<bool, 4> sp;
        int n = 0;
        for (int k = 0; k < 4; ++k) { sp[k] = split.contains(R.mid_key(R.cells[ci], k)); n += sp[k]; }
        if (n == 0 || n == 4) continue;
        if (n == 2) {
          bool adjacent = false;
          for (int k = 0; k < 4; ++k) if (sp[k] && sp[(k + 1) % 4]) adjacent = true;
          if (adjacent) continue;
        }
        if (n == 1) {
          int e = 0;
          for (int k = 0; k < 4; ++k) if (sp[k]) e = k;
          // Template 1 at one end of the split edge: prefer the active end, then the end whose
          // other edge lies on the boundary (no propagation), then one not facing a coarser leaf.
          const int c0 = e, c1 = (e + 1) % 4;
          const int other0 = (e + 3) % 4, other1 = (e + 1) % 4;
          int pick;
          if (active(ci, c0) != active(ci, c1)) pick = active(ci, c0) ? other0 : other1;
          else if (acr(ci)[other0] == Across::boundary) pick = other0;
          else if (acr(ci)[other1] == Across::boundary) pick = other1;
          else if (acr(ci)[other0] != Across::coarser) pick = other0;
          else pick = other1;
          add_edge(ci, pick);
        } else {
          for (int k = 0; k < 4; ++k) if (!sp[k]) add_edge(ci, k);
        }
        work.push_back(ci);
      }
      for (int ci : L) {
        std::array<bool, 4> sp;
        int n = 0;
        for (int k = 0; k < 4; ++k) { sp[k] = split.contains(R.mid_key(R.cells[ci], k)); n += sp[k]; }
        Template_choice tc;
        if (n == 4) tc.kind = 2;
        else if (n == 2)
          for (int k = 0; k < 4; ++k)
            if (sp[k] && sp[(k + 1) % 4]) { tc.kind = 1; tc.corner = (k + 1) % 4; }
        choice[ci] = tc;
      }
    }
    if (conflicts.empty()) break;
    for (int x : conflicts) if (R.cells[x].child < 0) { R.split(x); ++out.report.closure_splits; }
    out.report.balance_splits += R.balance();
  }

  // Counts of the subdivided mesh (hanging nodes included).
  {
    std::vector<char> seen(R.pos.size() + 4 * leaves.size(), 0);
    std::size_t nodes = 0;
    for (int ci : leaves)
      for (int n : R.corner_nodes(R.cells[ci])) {
        if (static_cast<std::size_t>(n) >= seen.size()) seen.resize(2 * n + 1, 0);
        if (!seen[n]) { seen[n] = 1; ++nodes; }
      }
    out.report.subdivided_elements = leaves.size();
    out.report.subdivided_nodes = nodes;
  }

  // Final elements, straight into the Surface_mesh: vertices are added when an element first
  // uses them (only nodes of final elements become vertices), element by element.
  Mesh& m = out.mesh;
  const Gear_maps M = add_gear_maps(m);
  std::size_t nfaces = 0, ntemplates = 0;
  for (int ci : leaves) {
    const int kind = choice[ci].kind;
    nfaces += kind == 0 ? 1 : kind == 1 ? 3 : 4;
    ntemplates += kind != 0;
  }
  const std::size_t nv_max = R.pos.size() + 2 * ntemplates;
  m.reserve(nv_max, nv_max + nfaces + 1, nfaces);
  detail::Quad_builder builder(m, nv_max, 2 * (nv_max + nfaces + 1));
  std::vector<int> vid(nv_max, -1);
  std::vector<int> order; // node of each vertex
  order.reserve(nv_max);
  using Dyadic = std::array<uint32_t, 2>;
  auto vertex = [&](int n, int face, const Dyadic& d) {
    if (static_cast<std::size_t>(n) >= vid.size()) vid.resize(2 * n + 1, -1);
    if (vid[n] < 0) {
      vid[n] = static_cast<int>(order.size());
      order.push_back(n);
      const Vertex_index v = m.add_vertex(Point_3(R.pos[n].x, R.pos[n].y, 0.0));
      R.node_maps(n, face, d[0], d[1], M.logical[v], M.boundary[v]);
    }
    return Vertex_index(static_cast<Mesh::size_type>(vid[n]));
  };
  auto emit = [&](const Cell& c, const std::array<int, 4>& n, const std::array<Dyadic, 4>& d, int level, int transition) {
    const std::array<Vec2, 4> pts{R.pos[n[0]], R.pos[n[1]], R.pos[n[2]], R.pos[n[3]]};
    const Face_index f = builder.add({vertex(n[0], c.face, d[0]), vertex(n[1], c.face, d[1]), vertex(n[2], c.face, d[2]),
                                      vertex(n[3], c.face, d[3])});
    if (f == Mesh::null_face()) throw Error("internal: refined element could not be added conformally");
    const Face_info& fi = R.faces[c.face];
    M.patch[f] = fi.patch;
    M.tooth[f] = fi.tooth;
    M.level[f] = level;
    M.transition[f] = transition;
    Corner_logical cl;
    for (int k = 0; k < 4; ++k) cl.uv[k] = R.logical_at(c.face, d[k][0], d[k][1]);
    M.corners[f] = cl;
    M.quality[f] = quad_oddy(pts);
    if (static_cast<std::size_t>(level) >= out.report.elements_by_level.size()) out.report.elements_by_level.resize(level + 1, 0);
    ++out.report.elements_by_level[level];
  };
  for (int ci : leaves) {
    const Cell c = R.cells[ci];
    std::array<uint32_t, 4> U, V;
    R.corners(c, U, V);
    const Template_choice tc = choice[ci];
    auto cor = [&](int k) { return Dyadic{U[k % 4], V[k % 4]}; };
    if (tc.kind == 0) {
      emit(c, c.nodes, {cor(0), cor(1), cor(2), cor(3)}, c.level, 0);
      continue;
    }
    const uint32_t h = (ONE >> c.level) / 2;
    const Dyadic O{U[0] + h, V[0] + h};
    auto mid = [&](int k) { const int k1 = (k + 1) % 4; return Dyadic{(U[k] + U[k1]) / 2, (V[k] + V[k1]) / 2}; };
    // Corners come from the leaf (one may be its parent's centre, which has no key); edge
    // midpoints and the centre by key, shared with the neighbours.
    auto make = [&](const std::array<Dyadic, 4>& d, int level, int transition) {
      std::array<int, 4> n;
      for (int k = 0; k < 4; ++k) {
        int corner = -1;
        for (int q = 0; q < 4; ++q) if (d[k] == cor(q)) corner = q;
        n[k] = corner >= 0 ? c.nodes[corner] : R.node(c.face, d[k][0], d[k][1]);
      }
      emit(c, n, d, level, transition);
    };
    if (tc.kind == 2) {
      ++out.report.template2;
      for (int k = 0; k < 4; ++k) make({cor(k), mid(k), O, mid((k + 3) % 4)}, c.level + 1, 2);
    } else {
      ++out.report.template1;
      const int k = tc.corner;
      ++out.report.template1_by_corner[k];
      make({cor(k), mid(k), O, mid((k + 3) % 4)}, c.level, 1);
      make({mid(k), cor(k + 1), cor(k + 2), O}, c.level, 1);
      make({O, cor(k + 2), cor(k + 3), mid((k + 3) % 4)}, c.level, 1);
    }
  }
  builder.finish();
  // Boundary tags from the base edges.
  for (Edge_index e : m.edges()) {
    if (!m.is_border(e)) continue;
    const int a = order[m.vertex(e, 0).idx()], b = order[m.vertex(e, 1).idx()];
    int be = R.origin[a] >= 0 ? R.origin[a] : R.origin[b];
    if (be < 0 && R.origin[a] <= -2 && R.origin[b] <= -2) { // both ends are base vertices: the base edge joining them
      const auto bh = R.bm.halfedge(Vertex_index(static_cast<Mesh::size_type>(Refiner::base_vertex_of(R.origin[a]))),
                                  Vertex_index(static_cast<Mesh::size_type>(Refiner::base_vertex_of(R.origin[b]))));
      if (bh != Mesh::null_halfedge()) be = static_cast<int>(R.bm.edge(bh).idx());
    }
    if (be >= 0) M.curve[e] = R.bmaps.curve[Edge_index(static_cast<Mesh::size_type>(be))];
  }
  for (Vertex_index v : m.vertices())
    if (!m.is_border(v, false)) M.boundary[v].curve = -1;
  out.report.new_elements_templates = m.number_of_faces() - out.report.subdivided_elements;
  out.report.new_nodes_templates = m.number_of_vertices() - out.report.subdivided_nodes;
  out.report.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

} // namespace gearquad
