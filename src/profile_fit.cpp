// Smoothing fit of measured profile points; see detail/profile_fit.h.
#include "detail/profile_fit.h"

#include <algorithm>
#include <cmath>

namespace gearquad::detail {
namespace {

// Solves the symmetric positive definite pentadiagonal system A x = b (A given by its diagonal
// d, first and second super-diagonals e and f) by banded LDL^T, for two right-hand sides.
void solve_pentadiagonal(std::vector<double> d, std::vector<double> e, std::vector<double> f, std::vector<Vec2>& b) {
  const std::size_t n = d.size();
  // Factor in place: L has unit diagonal, sub-diagonals l1 (in e) and l2 (in f).
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= 1) d[i] -= e[i - 1] * e[i - 1] * d[i - 1];
    if (i >= 2) d[i] -= f[i - 2] * f[i - 2] * d[i - 2];
    if (i + 1 < n) {
      double a = e[i];
      if (i >= 1) a -= e[i - 1] * f[i - 1] * d[i - 1];
      e[i] = a / d[i];
    }
    if (i + 2 < n) f[i] /= d[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= 1) b[i] = b[i] - e[i - 1] * b[i - 1];
    if (i >= 2) b[i] = b[i] - f[i - 2] * b[i - 2];
  }
  for (std::size_t i = 0; i < n; ++i) b[i] = b[i] / d[i];
  for (std::size_t k = n; k-- > 0;) {
    if (k + 1 < n) b[k] = b[k] - e[k] * b[k + 1];
    if (k + 2 < n) b[k] = b[k] - f[k] * b[k + 2];
  }
}

struct Second_difference {
  // Row i (interior point i, 1..n-2): a f_{i-1} + b f_i + c f_{i+1}, weight w (its length share).
  std::vector<double> a, b, c, w;
};

Second_difference second_differences(const std::vector<Vec2>& p) {
  const std::size_t n = p.size();
  Second_difference s;
  s.a.assign(n, 0); s.b.assign(n, 0); s.c.assign(n, 0); s.w.assign(n, 0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = norm(p[i] - p[i - 1]), h1 = norm(p[i + 1] - p[i]);
    s.a[i] = 2.0 / (h0 * (h0 + h1));
    s.c[i] = 2.0 / (h1 * (h0 + h1));
    s.b[i] = -(s.a[i] + s.c[i]);
    s.w[i] = 0.5 * (h0 + h1);
  }
  return s;
}

// The fit for one lambda: (I + lambda D^T W D) f = p on the interior unknowns, ends fixed.
std::vector<Vec2> fit_for(const std::vector<Vec2>& p, const Second_difference& s, double lambda) {
  const std::size_t n = p.size();
  // Full n x n pentadiagonal M = lambda D^T W D (rows 1..n-2 of D), then the ends move to the
  // right-hand side.
  std::vector<double> d(n, 0.0), e(n, 0.0), f(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double r[3] = {s.a[i], s.b[i], s.c[i]};
    const double w = lambda * s.w[i];
    for (int u = 0; u < 3; ++u) {
      d[i - 1 + u] += w * r[u] * r[u];
      if (u < 2) e[i - 1 + u] += w * r[u] * r[u + 1];
    }
    f[i - 1] += w * r[0] * r[2];
  }
  const std::size_t m = n - 2;
  std::vector<double> D(m), E(m, 0.0), F(m, 0.0);
  std::vector<Vec2> rhs(m);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = k + 1;
    D[k] = 1.0 + d[i];
    if (k + 1 < m) E[k] = e[i];
    if (k + 2 < m) F[k] = f[i];
    rhs[k] = p[i];
  }
  // Couplings of the interior to the fixed ends: M(1,0), M(2,0), M(n-2,n-1), M(n-3,n-1).
  rhs[0] = rhs[0] - e[0] * p[0];
  if (m >= 2) rhs[1] = rhs[1] - f[0] * p[0];
  rhs[m - 1] = rhs[m - 1] - e[n - 2] * p[n - 1];
  if (m >= 2) rhs[m - 2] = rhs[m - 2] - f[n - 3] * p[n - 1];
  solve_pentadiagonal(D, E, F, rhs);
  std::vector<Vec2> out(p);
  for (std::size_t k = 0; k < m; ++k) out[k + 1] = rhs[k];
  return out;
}

// RMS of the given points' distances from the fitted polyline, measured normal to it: the
// noise along the curve only respaces the points, and counting it would over-smooth.
double rms_normal(const std::vector<Vec2>& f, const std::vector<Vec2>& p) {
  double s = 0;
  const std::size_t n = f.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 t = f[std::min(i + 1, n - 1)] - f[i > 0 ? i - 1 : 0];
    const double d = cross(p[i] - f[i], t) / norm(t);
    s += d * d;
  }
  return std::sqrt(s / static_cast<double>(n));
}

} // namespace

Profile_fit fit_profile_points(const std::vector<Vec2>& p, double rms_target) {
  Profile_fit r;
  r.points = p;
  if (p.size() < 3 || !(rms_target > 0)) return r;
  const Second_difference s = second_differences(p);
  double length = 0;
  for (std::size_t i = 1; i < p.size(); ++i) length += norm(p[i] - p[i - 1]);
  // The penalty scales with lambda / length^3 (second differences are 1/length^2 per length):
  // bisect log(lambda) over 30 decades around that scale; the RMS grows monotonically with it.
  double lo = std::log(length * length * length) - 40.0, hi = lo + 70.0;
  if (rms_normal(fit_for(p, s, std::exp(hi)), p) <= rms_target) {
    r.points = fit_for(p, s, std::exp(hi));
  } else {
    for (int it = 0; it < 60 && hi - lo > 1e-3; ++it) {
      const double mid = 0.5 * (lo + hi);
      (rms_normal(fit_for(p, s, std::exp(mid)), p) > rms_target ? hi : lo) = mid;
    }
    r.points = fit_for(p, s, std::exp(lo));
  }
  r.rms = rms_normal(r.points, p);
  for (std::size_t i = 0; i < p.size(); ++i) r.max = std::max(r.max, norm(r.points[i] - p[i]));
  return r;
}

} // namespace gearquad::detail
