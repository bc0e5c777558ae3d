// The global phase of the smoothing (detail/smoothing_global.h): L-BFGS over the free nodes.
// Gauss-Seidel moves one node to its local optimum with its neighbours held, which removes the
// error between neighbours fast and the error spread over many elements slowly (the refined
// elements of the paper's example: f_O average 0.47 after 10 over-relaxed sweeps, 0.22 after the
// global phase). A quasi-Newton step moves every free node at once for one gradient of the
// objective (each face once, no Hessian): about a sixth of a sweep's instructions on the paper's
// example.
#include "detail/smoothing_global.h"
#include "gearquad/mesh_checks.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

namespace gearquad::detail {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

double pw(double v, int p) {
  double r = v;
  for (int k = 1; k < p; ++k) r *= v;
  return r;
}

// The face's term (f_O^p + its corners' values^p, smoothing.cpp's Node_faces::term) and its
// gradient g at the face's vertices (d(v^p)/dv of each corner, plus the largest corner's for the
// f_O term). inf when a corner does not turn left. fo: the face's f_O; sure: every corner turns
// left beyond the rounding bound of its cross product (else the exact test decides).
double face_term(const std::array<Vec2, 4>& q, int p, Vec2* g, double& fo, bool& sure) {
  double c[4];
  Vec2 fa[4], fb[4];
  int best = 0;
  sure = true;
  for (int k = 0; k < 4; ++k) {
    const Vec2 a = q[(k + 1) % 4] - q[k], b = q[(k + 3) % 4] - q[k];
    const double g11 = dot(a, a), g22 = dot(b, b), g12 = dot(a, b), J = cross(a, b);
    if (!(J > 0)) return inf;
    sure = sure && J > 1e-12 * (std::abs(a.x * b.y) + std::abs(a.y * b.x));
    const double N = (g11 - g22) * (g11 - g22) + 4 * g12 * g12;
    c[k] = N / (2 * J * J);
    if (c[k] > c[best]) best = k;
    const double i2 = 1.0 / (2 * J * J), i3 = N / (J * J * J);
    fa[k] = (a * (4 * (g11 - g22)) + b * (8 * g12)) * i2 - Vec2{b.y, -b.x} * i3;
    fb[k] = (b * (-4 * (g11 - g22)) + a * (8 * g12)) * i2 - Vec2{-a.y, a.x} * i3;
  }
  fo = c[best];
  double s = pw(fo, p);
  for (int k = 0; k < 4; ++k) s += pw(c[k], p);
  for (int k = 0; k < 4; ++k) g[k] = {0, 0};
  for (int k = 0; k < 4; ++k) {
    double w = p * pw(c[k], p - 1);
    if (k == best) w += p * pw(fo, p - 1);
    g[(k + 1) % 4] += fa[k] * w;
    g[(k + 3) % 4] += fb[k] * w;
    g[k] += -(fa[k] + fb[k]) * w;
  }
  return s;
}

// The variables: per moving node (x, y) / h, with h the node's shortest edge, so that the
// objective's curvature is about alike at every node whatever the element size (f_O is
// scale-free): the scaling is L-BFGS's preconditioner. Boundary nodes do not move here: where
// they slide, the sweeps place them (sliding them here too moved a pair's contact-flank nodes of
// gear 2 9 % closer, beyond the contact rule's margin: test_pipeline_contact.cpp).
struct Solver {
  explicit Solver(Global_problem& p) : P(p) {}
  Global_problem& P;
  std::vector<std::array<int, 4>> faces; // the faces at a moving node
  std::vector<int> nodes;                // the moving nodes
  std::vector<int> slot;                 // per node: its index in nodes, or -1
  std::vector<double> h;                 // per moving node: its length scale
  std::vector<Vec2> pos;                 // trial positions (the fixed nodes as P.pos)
  std::vector<Vec2> gx;                  // eval's gradient per moving node
  std::vector<int> doubtful, sharp;      // eval's faces for the exact test, and with f_O > 100
  int nvar = 0;

  std::array<Vec2, 4> quad(const std::array<int, 4>& v) const { return {pos[v[0]], pos[v[1]], pos[v[2]], pos[v[3]]}; }

  void setup() {
    slot.assign(P.pos.size(), -1);
    std::vector<double> hv(P.pos.size(), inf);
    for (const auto& q : P.faces)
      for (int k = 0; k < 4; ++k) {
        const double e = norm(P.pos[q[(k + 1) % 4]] - P.pos[q[k]]);
        hv[q[k]] = std::min(hv[q[k]], e);
        hv[q[(k + 1) % 4]] = std::min(hv[q[(k + 1) % 4]], e);
      }
    for (std::size_t v = 0; v < P.pos.size(); ++v) {
      if (!P.moves[v] || !(hv[v] > 0) || !std::isfinite(hv[v])) continue;
      slot[v] = static_cast<int>(nodes.size());
      nodes.push_back(static_cast<int>(v));
      h.push_back(hv[v]);
    }
    nvar = 2 * static_cast<int>(nodes.size());
    for (const auto& q : P.faces)
      if (slot[q[0]] >= 0 || slot[q[1]] >= 0 || slot[q[2]] >= 0 || slot[q[3]] >= 0) faces.push_back(q);
    pos = P.pos;
    gx.assign(nodes.size(), Vec2{0, 0});
  }
  std::vector<double> variables() const {
    std::vector<double> z(nvar);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      z[2 * i] = P.pos[nodes[i]].x / h[i];
      z[2 * i + 1] = P.pos[nodes[i]].y / h[i];
    }
    return z;
  }
  // Trial positions for variables z.
  void place(const std::vector<double>& z) {
    for (std::size_t i = 0; i < nodes.size(); ++i) pos[nodes[i]] = {z[2 * i] * h[i], z[2 * i + 1] * h[i]};
  }
  // The objective at the trial positions and its gradient gz in the variables; lists the faces
  // for the exact orientation test and the shape floor (f_O <= 100: far above both floors, as
  // smoothing.cpp's shape_ok).
  double eval(std::vector<double>& gz) {
    std::fill(gx.begin(), gx.end(), Vec2{0, 0});
    doubtful.clear();
    sharp.clear();
    double s = 0;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      Vec2 g[4];
      double fo = 0;
      bool sure = true;
      s += face_term(quad(faces[f]), P.power, g, fo, sure);
      if (!std::isfinite(s)) return inf;
      if (!sure) doubtful.push_back(static_cast<int>(f));
      if (fo > 100.0) sharp.push_back(static_cast<int>(f));
      for (int k = 0; k < 4; ++k) if (slot[faces[f][k]] >= 0) gx[slot[faces[f][k]]] += g[k];
    }
    gz.resize(nvar);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      gz[2 * i] = gx[i].x * h[i];
      gz[2 * i + 1] = gx[i].y * h[i];
    }
    return s;
  }
};

double dotv(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

struct Lbfgs {
  struct Pair { std::vector<double> s, y; double rho; };
  std::deque<Pair> mem;
  std::size_t m = 6; // 3 and 12 measured: 3 worse (the paper's example 0.404 against 0.373), 12 alike
  // d = -H g by the two-loop recursion.
  void direction(const std::vector<double>& g, std::vector<double>& d) const {
    d = g;
    std::vector<double> al(mem.size());
    for (int i = static_cast<int>(mem.size()) - 1; i >= 0; --i) {
      al[i] = mem[i].rho * dotv(mem[i].s, d);
      for (std::size_t j = 0; j < d.size(); ++j) d[j] -= al[i] * mem[i].y[j];
    }
    const double gamma = mem.empty() ? 1.0 : dotv(mem.back().s, mem.back().y) / dotv(mem.back().y, mem.back().y);
    for (double& x : d) x *= gamma;
    for (std::size_t i = 0; i < mem.size(); ++i) {
      const double b = mem[i].rho * dotv(mem[i].y, d);
      for (std::size_t j = 0; j < d.size(); ++j) d[j] += mem[i].s[j] * (al[i] - b);
    }
    for (double& x : d) x = -x;
  }
  // The pair s = zn - z, y = gn - g. Its dot products are summed as dotv sums them, before the
  // pair is stored, so that a full memory hands its oldest pair's vectors on to the new one (one
  // pair less at the peak: 32 MB at 10^6 elements) instead of making two more.
  void update(const std::vector<double>& zn, const std::vector<double>& z, const std::vector<double>& gn,
              const std::vector<double>& g) {
    const std::size_t n = z.size();
    double sy = 0, ss = 0, yy = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double sj = zn[j] - z[j], yj = gn[j] - g[j];
      sy += sj * yj;
      ss += sj * sj;
      yy += yj * yj;
    }
    if (!(sy > 1e-12 * std::sqrt(ss * yy))) return; // keeps H positive definite
    Pair p;
    if (mem.size() >= m) {
      p = std::move(mem.front());
      mem.pop_front();
    }
    p.s.resize(n);
    p.y.resize(n);
    for (std::size_t j = 0; j < n; ++j) { p.s[j] = zn[j] - z[j]; p.y[j] = gn[j] - g[j]; }
    p.rho = 1.0 / sy;
    mem.push_back(std::move(p));
  }
};

// The largest step along d with no node moving more than 0.3 of its shortest edge.
double step_cap(const Solver& S, const std::vector<double>& d) {
  double alpha = 1.0;
  constexpr double cap = 0.3; // 0.1 and 1.0 measured: alike on bench/quality.py's set
  for (std::size_t i = 0; i < S.nodes.size(); ++i) {
    const double step = std::sqrt(d[2 * i] * d[2 * i] + d[2 * i + 1] * d[2 * i + 1]);
    if (step * alpha > cap) alpha = cap / step;
  }
  return alpha;
}

// The trial positions keep every face positive and the shape floor (faces above it at the start
// stay above it, those below it get no worse).
bool valid(const Solver& S, const std::vector<char>& above, const std::vector<Quad_shape>& shape0) {
  for (int f : S.doubtful)
    if (!quad_is_positive(S.quad(S.faces[f]))) return false;
  for (int f : S.sharp) {
    const Quad_shape sh = quad_shape(S.quad(S.faces[f]));
    if (above[f] ? !(sh.scaled_jacobian >= scaled_jacobian_floor && sh.edge_ratio >= edge_ratio_floor)
                 : !(sh.scaled_jacobian >= shape0[f].scaled_jacobian && sh.edge_ratio >= shape0[f].edge_ratio))
      return false;
  }
  return true;
}

} // namespace

Global_result smooth_global(Global_problem& P, int max_iterations, double rel_tolerance) {
  Global_result res;
  Solver S(P);
  S.setup();
  if (S.nvar == 0 || max_iterations <= 0) return res;
  std::vector<char> above(S.faces.size());
  std::vector<Quad_shape> shape0(S.faces.size());
  for (std::size_t f = 0; f < S.faces.size(); ++f) {
    shape0[f] = quad_shape(S.quad(S.faces[f]));
    above[f] = shape0[f].scaled_jacobian >= scaled_jacobian_floor && shape0[f].edge_ratio >= edge_ratio_floor;
  }
  std::vector<double> z = S.variables(), g, gn, d, zn(S.nvar);
  double F = S.eval(g);
  res.objective_before = res.objective_after = F;
  if (!std::isfinite(F)) return res;
  Lbfgs L;
  std::deque<double> history{F}; // the objective over the last iterations (the stopping test)
  for (int it = 0; it < max_iterations; ++it) {
    L.direction(g, d);
    double gd = dotv(g, d);
    if (!(gd < 0)) { L.mem.clear(); for (int j = 0; j < S.nvar; ++j) d[j] = -g[j]; gd = dotv(g, d); }
    if (!(gd < 0)) break;
    double alpha = step_cap(S, d), Fn = inf;
    bool accepted = false;
    for (int ls = 0; ls < 30 && !accepted; ++ls, alpha *= 0.5) { // Armijo backtracking
      for (int j = 0; j < S.nvar; ++j) zn[j] = z[j] + alpha * d[j];
      S.place(zn);
      Fn = S.eval(gn);
      accepted = Fn <= F + 1e-4 * alpha * gd && valid(S, above, shape0);
    }
    if (!accepted) break;
    L.update(zn, z, gn, g);
    std::swap(z, zn);
    std::swap(g, gn);
    F = Fn;
    for (int v : S.nodes) P.pos[v] = S.pos[v];
    ++res.iterations;
    res.objective_after = F;
    // Stop when the last 10 steps together lowered the objective by less than the tolerance.
    history.push_back(F);
    if (history.size() > 11) history.pop_front();
    if (history.size() == 11 && history.front() - F < rel_tolerance * F) break;
  }
  return res;
}

} // namespace gearquad::detail
