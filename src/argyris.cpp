#include "gearquad/argyris.h"
#include "detail/quad_builder.h"
#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"

#include <cmath>

namespace gearquad {
namespace {

using BC = Boundary_curve;

// A block side: a chain of boundary pieces or a straight line, with its node parameters.
struct Side_curve {
  Curve curve;                 // the whole side, start to end
  std::vector<double> t;       // node parameters in [0, 1]
  // For boundary sides: the boundary curve and its parameter window per node.
  std::vector<Boundary_param> bp;
};

std::vector<double> uniform(int n) {
  std::vector<double> t(n + 1);
  for (int i = 0; i <= n; ++i) t[i] = static_cast<double>(i) / n;
  return t;
}

// A boundary side made of pieces of boundary curves, each with its own node count, so that the
// pieces' ends are nodes: {curve, t0, t1, n}.
struct Piece_spec { BC curve; double t0, t1; int n; };
Side_curve chain_side(const Tooth& t, const std::vector<Piece_spec>& pieces) {
  Side_curve s;
  std::vector<Curve> parts;
  std::vector<double> len;
  double total = 0;
  for (const auto& p : pieces) {
    parts.push_back(t.curve(p.curve).sub(p.t0, p.t1));
    len.push_back(parts.back().length());
    total += len.back();
  }
  s.curve = Curve::join(parts);
  double before = 0;
  s.t.push_back(0.0);
  s.bp.push_back({0, static_cast<int>(pieces[0].curve), pieces[0].t0});
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    for (int i = 1; i <= pieces[k].n; ++i) {
      const double u = static_cast<double>(i) / pieces[k].n;
      s.t.push_back((before + u * len[k]) / total);
      s.bp.push_back({0, static_cast<int>(pieces[k].curve), pieces[k].t0 + (pieces[k].t1 - pieces[k].t0) * u});
    }
    before += len[k];
  }
  s.t.back() = 1.0;
  return s;
}

Side_curve boundary_side(const Curve& c, BC bc, double t0, double t1, int n) {
  Side_curve s;
  s.curve = c.sub(t0, t1);
  s.t = uniform(n);
  for (double u : s.t) s.bp.push_back({0, static_cast<int>(bc), t0 + (t1 - t0) * u});
  return s;
}

Side_curve line_side(Vec2 a, Vec2 b, int n) {
  Side_curve s;
  s.curve = Curve::line(a, b);
  s.t = uniform(n);
  s.bp.assign(n + 1, Boundary_param{});
  return s;
}

} // namespace

Mesh argyris_mesh(const Section& section, const Argyris_options& o0) {
  const Tooth& t = section.tooth;
  Argyris_options o = o0;
  const Vec2 P1 = t.P[1], P2 = t.P[2], P3 = t.P[3], P4 = t.P[4], P7 = t.P[7], P8 = t.P[8];
  const Vec2 Q9 = t.curve(BC::top_land).point(0.5), Q16 = t.curve(BC::bottom_rim).point(0.5);
  // The auxiliary line from P3 (P4) meets the centreline at M, between their heights.
  const Vec2 M{0.0, 0.5 * (P3.y + P4.y)};
  const double Lp = 0.5 * (t.curve(BC::left_profile).length() + t.curve(BC::right_profile).length());
  const double Lf = 0.5 * (t.curve(BC::left_fillet).length() + t.curve(BC::right_fillet).length());
  const double Lr = t.curve(BC::left_rim_side).length();
  if (o.along <= 0 || o.across <= 0 || o.rim <= 0) {
    if (o.elements_per_tooth == 0) throw Error("argyris mesh: give along, across and rim, or elements_per_tooth");
    // One element size h over the tooth: along = profile/h, across = half width/h,
    // rim = (fillet + rim side)/h; elements = 2 across (along + rim).
    const double width = 0.5 * (norm(P3 - M) + norm(Q9 - P1));
    const double h = std::sqrt(2 * width * (Lp + Lf + Lr) / static_cast<double>(o.elements_per_tooth));
    o.along = std::max(2, static_cast<int>(std::lround(Lp / h)));
    o.across = std::max(2, static_cast<int>(std::lround(width / h)));
    o.rim = std::max(2, static_cast<int>(std::lround((Lf + Lr) / h)));
  }
  const int na = o.along, nc = o.across, nl = o.rim;
  // The lower side runs up the rim side then up the fillet, P5 (P6) a node in between.
  const int n_side = std::clamp(static_cast<int>(std::lround(nl * Lr / (Lr + Lf))), 1, std::max(1, nl - 1));
  const int n_fil = nl - n_side;
  if (n_fil < 1) throw Error("argyris mesh: rim needs at least 2 elements");
  enum { FL, FR, CT, TL, TR, BL, BR, LL, LR, CR, ML, MR, NSIDE };
  std::array<Side_curve, NSIDE> S;
  S[FL] = chain_side(t, {{BC::left_profile, 0.0, 1.0, na}});   // P1 -> P3
  S[FR] = chain_side(t, {{BC::right_profile, 0.0, 1.0, na}});  // P2 -> P4
  S[CT] = line_side(Q9, M, na);
  S[TL] = boundary_side(t.curve(BC::top_land), BC::top_land, 0.0, 0.5, nc); // P1 -> Q9
  S[TR] = boundary_side(t.curve(BC::top_land), BC::top_land, 0.5, 1.0, nc); // Q9 -> P2
  S[BL] = line_side(P3, M, nc);
  S[BR] = line_side(M, P4, nc);
  S[LL] = chain_side(t, {{BC::left_rim_side, 1.0, 0.0, n_side}, {BC::left_fillet, 1.0, 0.0, n_fil}});   // P7 -> P5 -> P3
  S[LR] = chain_side(t, {{BC::right_rim_side, 1.0, 0.0, n_side}, {BC::right_fillet, 1.0, 0.0, n_fil}}); // P8 -> P6 -> P4
  S[CR] = line_side(M, Q16, nl);
  S[ML] = boundary_side(t.curve(BC::bottom_rim), BC::bottom_rim, 0.0, 0.5, nc);  // P7 -> Q16
  S[MR] = boundary_side(t.curve(BC::bottom_rim), BC::bottom_rim, 0.5, 1.0, nc);  // Q16 -> P8
  // Blocks: sides bottom, right, top, left as (side, reversed) in computational orientation.
  struct Bside { int s; bool rev; };
  struct Block { std::array<Bside, 4> side; };
  const Block blocks[4] = {
      {{{{BL, false}, {CT, true}, {TL, false}, {FL, true}}}},   // P3 M Q9 P1
      {{{{BR, false}, {FR, true}, {TR, false}, {CT, true}}}},   // M P4 P2 Q9
      {{{{ML, false}, {CR, true}, {BL, false}, {LL, false}}}},  // P7 Q16 M P3
      {{{{MR, false}, {LR, false}, {BR, false}, {CR, true}}}},  // Q16 P8 P4 M
  };
  // Node ids of one tooth: side nodes shared by key (side, index), corners merged by position
  // identity of the side ends (every side end is one of the nine points).
  const std::array<Vec2, 9> corner_pts{P1, P2, P3, P4, P7, P8, Q9, M, Q16};
  auto corner_of = [&](const Vec2& p) {
    for (int i = 0; i < 9; ++i) if (norm(p - corner_pts[i]) < 1e-12) return i;
    return -1;
  };
  std::vector<Vec2> pos;
  std::vector<Boundary_param> bparam;
  std::array<int, 9> cid;
  for (int i = 0; i < 9; ++i) { cid[i] = static_cast<int>(pos.size()); pos.push_back(corner_pts[i]); bparam.push_back({}); }
  // Corner boundary parameters (first curve through them).
  bparam[cid[0]] = {0, int(BC::top_land), 0.0};
  bparam[cid[1]] = {0, int(BC::top_land), 1.0};
  bparam[cid[2]] = {0, int(BC::left_profile), 1.0};
  bparam[cid[3]] = {0, int(BC::right_profile), 1.0};
  bparam[cid[4]] = {0, int(BC::bottom_rim), 0.0};
  bparam[cid[5]] = {0, int(BC::bottom_rim), 1.0};
  bparam[cid[6]] = {0, int(BC::top_land), 0.5};
  bparam[cid[8]] = {0, int(BC::bottom_rim), 0.5};
  std::array<std::vector<int>, NSIDE> side_nodes;
  for (int s = 0; s < NSIDE; ++s) {
    const int n = static_cast<int>(S[s].t.size()) - 1;
    side_nodes[s].resize(n + 1);
    const int c0 = corner_of(S[s].curve.start()), c1 = corner_of(S[s].curve.end());
    if (c0 < 0 || c1 < 0) throw Error("internal: argyris side does not end at its points");
    side_nodes[s][0] = cid[c0];
    side_nodes[s][n] = cid[c1];
    for (int j = 1; j < n; ++j) {
      side_nodes[s][j] = static_cast<int>(pos.size());
      pos.push_back(S[s].curve.point(S[s].t[j]));
      Boundary_param b = S[s].bp[j];
      bparam.push_back(b);
    }
  }
  struct Q { std::array<int, 4> v; int block; };
  std::vector<Q> quads;
  for (int b = 0; b < 4; ++b) {
    const Block& B = blocks[b];
    auto par = [&](int k, int i) {
      const Side_curve& sc = S[B.side[k].s];
      const int n = static_cast<int>(sc.t.size()) - 1;
      return B.side[k].rev ? 1.0 - sc.t[n - i] : sc.t[i];
    };
    auto pt = [&](int k, double u) { const Side_curve& sc = S[B.side[k].s]; return sc.curve.point(B.side[k].rev ? 1.0 - u : u); };
    auto sn = [&](int k, int i) {
      const auto& nodes = side_nodes[B.side[k].s];
      const int n = static_cast<int>(nodes.size()) - 1;
      return nodes[B.side[k].rev ? n - i : i];
    };
    const int nx = static_cast<int>(S[B.side[0].s].t.size()) - 1, ny = static_cast<int>(S[B.side[1].s].t.size()) - 1;
    const Vec2 X00 = pt(0, 0), X10 = pt(0, 1), X01 = pt(2, 0), X11 = pt(2, 1);
    std::vector<int> id((nx + 1) * (ny + 1));
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        int node;
        if (j == 0) node = sn(0, i);
        else if (j == ny) node = sn(2, i);
        else if (i == 0) node = sn(3, j);
        else if (i == nx) node = sn(1, j);
        else {
          const double sb = par(0, i), st = par(2, i), sl = par(3, j), sr = par(1, j);
          const double db = st - sb, dl = sr - sl;
          const double xi = (sb + sl * db) / (1.0 - dl * db), eta = sl + xi * dl;
          const Vec2 p = pt(0, xi) * (1 - eta) + pt(2, xi) * eta + pt(3, eta) * (1 - xi) + pt(1, eta) * xi -
                         (X00 * ((1 - xi) * (1 - eta)) + X10 * (xi * (1 - eta)) + X11 * (xi * eta) + X01 * ((1 - xi) * eta));
          node = static_cast<int>(pos.size());
          pos.push_back(p);
          bparam.push_back({});
        }
        id[j * (nx + 1) + i] = node;
      }
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int a = j * (nx + 1) + i;
        quads.push_back({{id[a], id[a + 1], id[a + nx + 2], id[a + nx + 1]}, b});
      }
  }
  // Assemble the section: tooth k+1's left rim side is tooth k's right rim side.
  const int N = section.size();
  const std::size_t nt = pos.size();
  std::vector<std::vector<int>> gid(N, std::vector<int>(nt, -1));
  int next = 0;
  for (int i = 0; i < N; ++i) {
    // The rim sides are the first n_side segments of LL and LR.
    if (i > 0)
      for (int j = 0; j <= n_side; ++j) gid[i][side_nodes[LL][j]] = gid[i - 1][side_nodes[LR][j]];
    if (section.full_gear && i == N - 1 && N > 1)
      for (int j = 0; j <= n_side; ++j) gid[i][side_nodes[LR][j]] = gid[0][side_nodes[LL][j]];
    for (std::size_t k = 0; k < nt; ++k) if (gid[i][k] < 0) gid[i][k] = next++;
  }
  Mesh m;
  Gear_maps MM = add_gear_maps(m);
  std::vector<Vec2> gpos(next);
  std::vector<Boundary_param> gb(next);
  std::vector<char> made(next, 0);
  for (int i = 0; i < N; ++i) {
    const int k = section.indices[i];
    for (std::size_t n = 0; n < nt; ++n) {
      const int g = gid[i][n];
      if (made[g]) continue;
      made[g] = 1;
      gpos[g] = rotate(pos[n], section.rotation(k));
      gb[g] = bparam[n];
      gb[g].tooth = k;
    }
  }
  m.reserve(next, next + quads.size() * N + 1, quads.size() * N);
  for (int g = 0; g < next; ++g) {
    const Vertex_index v = m.add_vertex(Point_3(gpos[g].x, gpos[g].y, 0));
    MM.boundary[v] = gb[g];
  }
  detail::Quad_builder builder(m, next, 2 * (next + quads.size() * N + 1));
  for (int i = 0; i < N; ++i)
    for (const auto& q : quads) {
      const auto& g = gid[i];
      const std::array<Vec2, 4> p{gpos[g[q.v[0]]], gpos[g[q.v[1]]], gpos[g[q.v[2]]], gpos[g[q.v[3]]]};
      if (!quad_is_positive(p)) throw Error("argyris mesh: an element folds (block " + std::to_string(q.block) + "); change the element counts");
      const Face_index f = builder.add({Vertex_index(g[q.v[0]]), Vertex_index(g[q.v[1]]), Vertex_index(g[q.v[2]]), Vertex_index(g[q.v[3]])});
      if (f == Mesh::null_face()) throw Error("internal: argyris blocks do not merge");
      MM.patch[f] = q.block;
      MM.tooth[f] = section.indices[i];
    }
  builder.finish();
  // Boundary edges: edge (j, j+1) of a boundary side lies on the curve of node j+1.
  for (int i = 0; i < N; ++i)
    for (int sd : {FL, FR, TL, TR, LL, LR, ML, MR}) {
      const auto& nodes = side_nodes[sd];
      for (std::size_t j = 0; j + 1 < nodes.size(); ++j) {
        const auto h = m.halfedge(Vertex_index(gid[i][nodes[j]]), Vertex_index(gid[i][nodes[j + 1]]));
        if (h == Mesh::null_halfedge() || !m.is_border(m.edge(h))) continue;
        MM.curve[m.edge(h)] = {section.indices[i], S[sd].bp[j + 1].curve};
      }
    }
  for (Vertex_index v : m.vertices())
    if (!m.is_border(v, false)) MM.boundary[v].curve = -1;
  return m;
}

} // namespace gearquad
