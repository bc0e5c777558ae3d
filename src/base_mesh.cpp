#include "gearquad/base_mesh.h"
#include "detail/quad_builder.h"
#include "detail/refiner.h"
#include "detail/side_work.h"
#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/quality.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <type_traits>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace gearquad {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Vec2 side_point(const Decomposition& d, const Patch_side& s, double u) {
  return d.curves[s.curve].point(s.reversed ? 1.0 - u : u);
}

// Seeds of a side in the side's own direction (xi or eta increasing).
std::vector<double> side_params(const Seeds& s, const Patch_side& ps) {
  const auto& t = s.t[ps.curve];
  if (!ps.reversed) return t;
  std::vector<double> r(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) r[i] = 1.0 - t[t.size() - 1 - i];
  return r;
}

// The mesh of one tooth in its local frame, with local node ids.
struct Tooth_template {
  std::vector<Vec2> pos;
  std::vector<Logical> logical;
  std::vector<Boundary_param> bparam;
  std::array<std::vector<int>, 24> curve_nodes; // all n+1 nodes along c, in c's direction
  struct Quad { std::array<int, 4> v; int patch; Corner_logical uv; };
  std::vector<Quad> quads;

  int add(Vec2 p, Logical l, Boundary_param b = {}) {
    pos.push_back(p); logical.push_back(l); bparam.push_back(b);
    return static_cast<int>(pos.size()) - 1;
  }
};

// patch_point for the template's grid: where opposite sides carry the same seeds (most of the
// area: patches A, B, G, H at the automatic seeding) xi is the same double down a column and eta
// along a row, so the bottom/top side points are kept per column and the left/right ones per
// row, reused when the argument is bitwise the one they were made for. The same doubles as
// patch_point, which is patch_point_of_sides of the same side points.
class Patch_point_memo {
public:
  Patch_point_memo(const Decomposition& d, int patch, int nx, int ny)
      : d_(d), patch_(patch), col_(static_cast<std::size_t>(nx) + 1), row_(static_cast<std::size_t>(ny) + 1) {}
  Vec2 point(int i, int j, double xi, double eta) {
    const std::array<Vec2, 2>& bt = sides(col_[static_cast<std::size_t>(i)], true, xi);
    const std::array<Vec2, 2>& lr = sides(row_[static_cast<std::size_t>(j)], false, eta);
    return detail::patch_point_of_sides(d_, patch_, xi, eta, bt[0], bt[1], lr[0], lr[1]);
  }

private:
  struct Slot { bool set = false; std::uint64_t key = 0; std::array<Vec2, 2> p; };
  const std::array<Vec2, 2>& sides(Slot& s, bool xi_sides, double u) {
    std::uint64_t k;
    std::memcpy(&k, &u, sizeof k);
    if (!s.set || s.key != k) {
      detail::patch_side_points(d_, patch_, xi_sides, u, s.p);
      s.set = true;
      s.key = k;
    }
    return s.p;
  }
  const Decomposition& d_;
  int patch_;
  std::vector<Slot> col_, row_;
};

Tooth_template build_template(const Decomposition& d, const Seeds& s) {
  Tooth_template T;
  std::size_t total = 16;
  for (int c = 1; c <= 23; ++c) total += s.t[c].size();
  for (const Patch& p : patches()) total += static_cast<std::size_t>(s.n(p.sides[0].curve) + 1) * (s.n(p.sides[1].curve) + 1);
  T.pos.reserve(total); T.logical.reserve(total); T.bparam.reserve(total);
  std::array<int, 17> point_id{};
  for (int i = 1; i <= 16; ++i) {
    Boundary_param b;
    // Corner points on the boundary: record the first boundary curve through them.
    for (int c = 1; c <= 14 && b.curve < 0; ++c)
      for (int e = 0; e < 2; ++e)
        if (d.ends[c][e] == i) {
          const auto& ob = d.on_boundary[c];
          b = {0, ob.curve, e == 0 ? ob.t0 : ob.t1};
          break;
        }
    point_id[i] = T.add(d.points[i], {}, b);
  }
  for (int c = 1; c <= 23; ++c) {
    const auto& t = s.t[c];
    auto& nodes = T.curve_nodes[c];
    nodes.resize(t.size());
    nodes.front() = point_id[d.ends[c][0]];
    nodes.back() = point_id[d.ends[c][1]];
    const auto& ob = d.on_boundary[c];
    for (std::size_t j = 1; j + 1 < t.size(); ++j) {
      Boundary_param b;
      if (c <= 14) b = {0, ob.curve, ob.t0 + (ob.t1 - ob.t0) * t[j]};
      nodes[j] = T.add(d.curves[c].point(t[j]), {}, b);
    }
  }
  for (int pi = 0; pi < 8; ++pi) {
    const Patch& P = patches()[pi];
    const auto sb = side_params(s, P.sides[side_bottom]), st = side_params(s, P.sides[side_top]);
    const auto sl = side_params(s, P.sides[side_left]), sr = side_params(s, P.sides[side_right]);
    const int nx = static_cast<int>(sb.size()) - 1, ny = static_cast<int>(sl.size()) - 1;
    auto side_node = [&](int side, int k) {
      const Patch_side& ps = P.sides[side];
      const auto& nodes = T.curve_nodes[ps.curve];
      const int n = static_cast<int>(nodes.size()) - 1;
      return nodes[ps.reversed ? n - k : k];
    };
    Patch_point_memo sides(d, pi, nx, ny);
    std::vector<int> id(static_cast<std::size_t>(nx + 1) * (ny + 1));
    std::vector<std::array<double, 2>> uv(id.size());
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const std::size_t k = static_cast<std::size_t>(j) * (nx + 1) + i;
        double xi, eta;
        int node = -1;
        if (j == 0) { xi = sb[i]; eta = 0; node = side_node(side_bottom, i); }
        else if (j == ny) { xi = st[i]; eta = 1; node = side_node(side_top, i); }
        else if (i == 0) { xi = 0; eta = sl[j]; node = side_node(side_left, j); }
        else if (i == nx) { xi = 1; eta = sr[j]; node = side_node(side_right, j); }
        else {
          // Bilinear grid of the transferred seeds (Fig. 4c): the crossing of the lines
          // joining opposite seeds.
          const double db = st[i] - sb[i], dl = sr[j] - sl[j];
          xi = (sb[i] + sl[j] * db) / (1.0 - dl * db);
          eta = sl[j] + xi * dl;
        }
        if (node < 0) node = T.add(sides.point(i, j, xi, eta), {0, pi, xi, eta});
        else if (T.logical[node].patch < 0) T.logical[node] = {0, pi, xi, eta};
        id[k] = node;
        uv[k] = {xi, eta};
      }
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t a = static_cast<std::size_t>(j) * (nx + 1) + i, b = a + 1, c = b + nx + 1, e = a + nx + 1;
        T.quads.push_back({{id[a], id[b], id[c], id[e]}, pi, {{uv[a], uv[b], uv[c], uv[e]}}});
      }
  }
  return T;
}

const char* patch_letter = "ABCDEFGH";

// The section's vertex and face counts before the template is built (the vertices counted
// per tooth, so an upper bound when neighbouring teeth share their rim sides).
struct Size_bound { std::size_t vertices = 0, faces = 0; };
Size_bound size_bound(const Seeds& s, int teeth) {
  auto divisions = [&](int c) { return static_cast<std::size_t>(std::max(0, s.n(c))); };
  std::size_t nodes = 16, quads = 0;
  for (int c = 1; c <= 23; ++c) nodes += divisions(c) > 0 ? divisions(c) - 1 : 0;
  for (const Patch& P : patches()) {
    const std::size_t nx = divisions(P.sides[side_bottom].curve), ny = divisions(P.sides[side_left].curve);
    nodes += nx > 0 && ny > 0 ? (nx - 1) * (ny - 1) : 0;
    quads += nx * ny;
  }
  return {nodes * teeth, quads * teeth};
}

} // namespace

namespace detail {

void patch_side_points(const Decomposition& d, int patch, bool xi_sides, double u, std::array<Vec2, 2>& out) {
  const Patch& P = patches()[patch];
  if (xi_sides) out = {side_point(d, P.sides[side_bottom], u), side_point(d, P.sides[side_top], u)};
  else out = {side_point(d, P.sides[side_left], u), side_point(d, P.sides[side_right], u)};
}

Vec2 patch_point_of_sides(const Decomposition& d, int patch, double xi, double eta, const Vec2& B, const Vec2& T,
                          const Vec2& L, const Vec2& R) {
  const Patch& P = patches()[patch];
  const Vec2 &X00 = d.points[P.corners[0]], &X10 = d.points[P.corners[1]];
  const Vec2 &X11 = d.points[P.corners[2]], &X01 = d.points[P.corners[3]];
  return B * (1 - eta) + T * eta + L * (1 - xi) + R * xi -
         (X00 * ((1 - xi) * (1 - eta)) + X10 * (xi * (1 - eta)) + X11 * (xi * eta) + X01 * ((1 - xi) * eta));
}

} // namespace detail

Vec2 patch_point(const Decomposition& d, int patch, double xi, double eta) {
  const Patch& P = patches()[patch];
  const Vec2 B = side_point(d, P.sides[side_bottom], xi), T = side_point(d, P.sides[side_top], xi);
  const Vec2 L = side_point(d, P.sides[side_left], eta), R = side_point(d, P.sides[side_right], eta);
  return detail::patch_point_of_sides(d, patch, xi, eta, B, T, L, R);
}

Gear_model make_gear_model(const Section& section, const Seeding_options& options, Base_mesh_report* report) {
  const auto t0 = Clock::now();
  const auto& k = options.counts_per_nseg;
  const bool automatic = !options.explicit_divisions && k.II == 0 && k.III == 0 && k.IV == 0 && k.V == 0;
  Decomposition d = automatic ? decompose_tooth_automatic(section.tooth) : decompose_tooth(section.tooth);
  const double t_decomposition = since(t0);
  Gear_model out = make_gear_model(section, std::move(d), options, report);
  if (report) report->seconds_decomposition = t_decomposition;
  return out;
}

Gear_model make_gear_model(const Section& section, Decomposition decomposition, const Seeding_options& options,
                           Base_mesh_report* report) {
  Gear_model out;
  out.section = section;
  out.decomposition = std::move(decomposition);
  const auto t0 = Clock::now();
  out.seeds = seed_curves(out.decomposition, options, section.size() > 1);
  check_base_mesh_size(out.seeds, section.size(), options); // the whole section, before anything is allocated
  if (report) {
    report->seconds_decomposition = 0;
    report->seconds_seeding = since(t0);
    for (int c = 1; c <= 23; ++c) report->divisions[c] = out.seeds.n(c);
    report->nseg = options.explicit_divisions ? 0 : options.nseg;
  }
  return out;
}

namespace {
std::string fold_text(char patch, int tooth, Vec2 near) {
  return std::string("patch ") + patch + " of tooth " + std::to_string(tooth) + " folds: an element near (" +
         std::to_string(near.x) + ", " + std::to_string(near.y) + ") has a non-positive corner Jacobian";
}
} // namespace

Patch_fold_error::Patch_fold_error(char patch, int tooth, Vec2 near, const std::string& gear_description)
    : Error(fold_text(patch, tooth, near) + "; " + gear_description + ". Try another nseg or explicit divisions"),
      patch_(patch), tooth_(tooth), near_(near), fold_(fold_text(patch, tooth, near)) {}

Base_mesh make_base_mesh(const Section& section, const Seeding_options& options) {
  Base_mesh out;
  static_cast<Gear_model&>(out) = make_gear_model(section, options, &out.report);
  out.mesh = make_base_mesh(static_cast<const Gear_model&>(out), &out.report);
  return out;
}

Mesh make_base_mesh(const Gear_model& model, Base_mesh_report* report) {
  const Section& section = model.section;
  const Decomposition& d = model.decomposition;
  const Seeds& s = model.seeds;
  const auto t0 = Clock::now();
  const int N = section.size();
  Mesh m;
  Gear_maps M = add_gear_maps(m);
  // The mesh's arrays (about 240 MB at 10^6 elements, the kernel zeroing every new page on its
  // first touch) are touched on a second thread while the template and the node tables are
  // built, then emptied with their capacity kept: the vertices and faces below are pushed into
  // pages already there. Only a size bound is known here; a larger mesh reserves anew below.
  std::optional<detail::Side_work> prefault;
  if (const Size_bound b = size_bound(s, N); b.faces >= 50000 && detail::Side_work::parallel())
    prefault.emplace(Stage_progress{}, [&m, b](const Stage_progress&) {
      m.resize(static_cast<Mesh::size_type>(b.vertices), static_cast<Mesh::size_type>(b.vertices + b.faces + 1),
               static_cast<Mesh::size_type>(b.faces));
      m.resize(0, 0, 0);
    });
  Tooth_template T = build_template(d, s);
  const std::size_t nt = T.pos.size();
  std::vector<std::vector<int>> gid(N, std::vector<int>(nt, -1));
  int next = 0;
  for (int i = 0; i < N; ++i) {
    auto& g = gid[i];
    if (i > 0)
      for (auto pair : {std::pair<int, int>{9, 10}, {11, 12}})
        for (std::size_t j = 0; j < T.curve_nodes[pair.first].size(); ++j)
          g[T.curve_nodes[pair.first][j]] = gid[i - 1][T.curve_nodes[pair.second][j]];
    if (section.full_gear && i == N - 1 && N > 1)
      for (auto pair : {std::pair<int, int>{10, 9}, {12, 11}})
        for (std::size_t j = 0; j < T.curve_nodes[pair.first].size(); ++j)
          g[T.curve_nodes[pair.first][j]] = gid[0][T.curve_nodes[pair.second][j]];
    for (std::size_t k = 0; k < nt; ++k)
      if (g[k] < 0) g[k] = next++;
  }
  const std::size_t nf = T.quads.size() * N;
  if (prefault) prefault->join();
  // Maps first, then reserve, so that every property array is sized once (E = V + F - 1 for a disk).
  m.reserve(next, next + nf + 1, nf);
  std::vector<char> made(next, 0);
  std::vector<Vec2> gpos(next);
  std::vector<Logical> glog(next);
  std::vector<Boundary_param> gb(next);
  for (int i = 0; i < N; ++i) {
    const int k = section.indices[i];
    const double rot = section.rotation(k), c = std::cos(rot), sn = std::sin(rot);
    for (std::size_t n = 0; n < nt; ++n) {
      const int g = gid[i][n];
      if (made[g]) continue;
      made[g] = 1;
      gpos[g] = k == 0 ? T.pos[n] : Vec2{c * T.pos[n].x - sn * T.pos[n].y, sn * T.pos[n].x + c * T.pos[n].y};
      glog[g] = T.logical[n];
      glog[g].tooth = k;
      gb[g] = T.bparam[n];
      gb[g].tooth = k;
    }
  }
  // Vertices are added in id order, so that Vertex_index(g) is node g.
  for (int g = 0; g < next; ++g) {
    const Vertex_index v = m.add_vertex(Point_3(gpos[g].x, gpos[g].y, 0.0));
    M.logical[v] = glog[g];
    M.boundary[v] = gb[g];
  }
  // The node tables are in the mesh now: free them (and the template's nodes) before the
  // faces are built, where the memory peaks. The faces read their corners back from the mesh's
  // points, which hold the same doubles.
  auto release = [](auto& v) { std::decay_t<decltype(v)>().swap(v); };
  release(made); release(gpos); release(glog); release(gb);
  release(T.pos); release(T.logical); release(T.bparam);
  auto xy_of = [&](int g) { const Point_3& p = m.point(Vertex_index(g)); return Vec2{p.x(), p.y()}; };
  {
  detail::Quad_builder builder(m, next, 2 * (static_cast<std::size_t>(next) + nf + 1), nf); // the reserved bounds
  for (int i = 0; i < N; ++i) {
    const int k = section.indices[i];
    for (const auto& q : T.quads) {
      const auto& g = gid[i];
      const std::array<Vec2, 4> pts{xy_of(g[q.v[0]]), xy_of(g[q.v[1]]), xy_of(g[q.v[2]]), xy_of(g[q.v[3]])};
      if (!quad_is_positive(pts))
        throw Patch_fold_error(patch_letter[q.patch], k, pts[0], section.tooth.description);
      const Face_index f = builder.add({Vertex_index(g[q.v[0]]), Vertex_index(g[q.v[1]]), Vertex_index(g[q.v[2]]),
                                        Vertex_index(g[q.v[3]])});
      if (f == Mesh::null_face())
        throw Error(std::string("internal: patch ") + patch_letter[q.patch] + " of tooth " + std::to_string(k) +
                    " could not be merged conformally");
      M.patch[f] = q.patch;
      M.tooth[f] = k;
      M.corners[f] = q.uv;
      M.quality[f] = quad_oddy(pts);
    }
  }
  release(T.quads);
  builder.finish();
  } // the builder's tables go here
  // Tag boundary edges with their curve; vertices no longer on the boundary (shared rim
  // sides) lose their boundary parameter.
  for (int i = 0; i < N; ++i) {
    const int k = section.indices[i];
    for (int c = 1; c <= 14; ++c) {
      const auto& nodes = T.curve_nodes[c];
      for (std::size_t j = 0; j + 1 < nodes.size(); ++j) {
        const auto h = m.halfedge(Vertex_index(gid[i][nodes[j]]), Vertex_index(gid[i][nodes[j + 1]]));
        if (h == Mesh::null_halfedge()) throw Error("internal: missing boundary edge on c" + std::to_string(c));
        if (m.is_border(m.edge(h))) M.curve[m.edge(h)] = {k, d.on_boundary[c].curve};
      }
    }
  }
  for (Vertex_index v : m.vertices())
    if (!m.is_border(v, false)) M.boundary[v] = {M.boundary[v].tooth, -1, 0.0};
  if (report) {
    report->seconds_meshing = since(t0);
    report->nodes = m.number_of_vertices();
    report->elements = m.number_of_faces();
    std::size_t nb = 0;
    for (Edge_index e : m.edges()) nb += m.is_border(e);
    report->boundary_edges = nb;
  }
  return m;
}

} // namespace gearquad
