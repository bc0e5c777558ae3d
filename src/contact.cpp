#include "gearquad/contact.h"
#include "gearquad/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace gearquad {
namespace {


double wrap(double a) { // to (-pi, pi]
  while (a > pi) a -= 2 * pi;
  while (a <= -pi) a += 2 * pi;
  return a;
}

// t on the profile where |p| = r (the profile's radius falls monotonically from the tip).
// 100 bisection steps on [0, 1]; the steps after the bracket stops changing repeat themselves,
// so the loop ends there with the same result.
double t_at_radius(const Curve& c, double r) {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    double& side = norm(c.point(mid)) > r ? lo : hi;
    if (side == mid) break;
    side = mid;
  }
  return 0.5 * (lo + hi);
}

// t_at_radius with memory: the bisection's midpoints depend only on the decisions before them,
// and |p(mid)| only on mid, so a call replays the previous call's path (its radii kept) until
// its own midpoints leave it, and the result is bit for bit t_at_radius's. Calls for nearby
// radii (along a flank, in a converging bisection) share most of their path.
class Radius_solver {
public:
  explicit Radius_solver(const Curve& c) : c_(c) { mids_.reserve(128); radii_.reserve(128); }
  double operator()(double r) {
    if (r == last_r_) return last_t_;
    double lo = 0.0, hi = 1.0;
    std::size_t j = 0;
    for (int i = 0; i < 100; ++i, ++j) {
      const double mid = 0.5 * (lo + hi);
      double rad;
      if (j < mids_.size() && mids_[j] == mid) {
        rad = radii_[j];
      } else {
        mids_.resize(j);
        radii_.resize(j);
        rad = norm(c_.point(mid));
        mids_.push_back(mid);
        radii_.push_back(rad);
      }
      double& side = rad > r ? lo : hi;
      if (side == mid) break;
      side = mid;
    }
    last_r_ = r;
    last_t_ = 0.5 * (lo + hi);
    return last_t_;
  }

private:
  const Curve& c_;
  std::vector<double> mids_, radii_;
  double last_r_ = std::numeric_limits<double>::quiet_NaN(), last_t_ = 0.0;
};

// rotate(p, angle) with the angle's cosine and sine computed once (the same expressions).
struct Rotation {
  double c = 1.0, s = 0.0;
  explicit Rotation(double angle) : c(std::cos(angle)), s(std::sin(angle)) {}
  Vec2 operator()(const Vec2& p) const { return {c * p.x - s * p.y, s * p.x + c * p.y}; }
};

struct Pair_eval {
  double value = -1e300; // theta1 - theta2 at the binding radius (rad, about O2)
  double t1 = 0, t2 = 0;
  bool overlap = false;
};

} // namespace

Gear_pose gear1_pose(const Contact_result& c) { return {{0.0, 0.0}, c.rotation1}; }
Gear_pose gear2_pose(const Tooth& g2, double a, const Contact_result& c) {
  return {{0.0, a}, pi + pi / g2.teeth + c.rotation2};
}

Contact_result tooth_contact_analysis(const Tooth& g1, const Tooth& g2, double a, double rotation1, double tol) {
  if (!(a > 0.0)) throw Error("centre_distance must be positive for a tooth contact analysis");
  if (g1.tip_radius + g2.root_radius > a || g2.tip_radius + g1.root_radius > a)
    throw Error("centre_distance = " + std::to_string(a) + " mm: the tip of one gear reaches below the other's root circle");
  if (g1.tip_radius + g2.tip_radius <= a)
    throw Error("centre_distance = " + std::to_string(a) + " mm: the tip circles do not overlap, the gears do not mesh");
  const Curve& F1 = g1.curve(Boundary_curve::right_profile);
  const Curve& F2 = g2.curve(Boundary_curve::right_profile);
  const double r2_lo = norm(F2.end()), r2_hi = norm(F2.start());
  const Vec2 O2{0.0, a};
  const double pitch1 = 2 * pi / g1.teeth, pitch2 = 2 * pi / g2.teeth;
  const double psi0 = -rotation1 * g1.teeth / g2.teeth; // conjugate estimate
  const double base2 = pi + pi / g2.teeth;

  // Everything below computes exactly what the plain algorithm computes (a scan of 201 points
  // of gear 1's flank per tooth pair, then a bisection on the tangents' cross product, or a
  // golden-section search when there is no sign change, then the gap at the point found), with
  // the work shared: the rotations' cosines and sines once per tooth, the scan's points, radii
  // and gear 2 parameters once per tooth of gear 1 (they do not depend on gear 2's tooth), the
  // radius bisections replayed (Radius_solver), loops ended once their state stops changing,
  // and the golden-section search only when its result is used.
  const int K = 3;
  std::vector<Rotation> rot1, rot2;
  for (int k = -K; k <= K; ++k) {
    rot1.emplace_back(rotation1 - k * pitch1);
    rot2.emplace_back(base2 - k * pitch2);
  }
  Radius_solver radius2(F2);
  const int n = 200;
  std::vector<Vec2> f1_scan(n + 1);
  for (int i = 0; i <= n; ++i) f1_scan[i] = F1.point(static_cast<double>(i) / n);

  // theta (about O2, gear 2 at psi = 0) of gear 2's flank k2 at its point p2.
  auto theta2_of = [&](int k2, const Vec2& p2) {
    const Vec2 w = O2 + rot2[k2 + K](p2);
    return std::atan2(w.y - O2.y, w.x - O2.x);
  };
  // The gap at gear 1's point p1 (flank k1); t2 and gear 2's sample there on request.
  auto eval_p1 = [&](int k1, int k2, const Vec2& p1, double* t2, Curve_sample* s2) {
    const Vec2 w = rot1[k1 + K](p1);
    const double rho = norm(w - O2);
    if (rho < r2_lo || rho > r2_hi) return -1e300;
    const double th1 = std::atan2(w.y - O2.y, w.x - O2.x);
    const double t = radius2(rho);
    if (t2) *t2 = t;
    Curve_sample cs;
    if (s2) { *s2 = F2.sample(t); cs = *s2; } else cs.point = F2.point(t);
    return wrap(th1 - theta2_of(k2, cs.point));
  };
  auto eval_at = [&](int k1, int k2, double t1, double* t2) { return eval_p1(k1, k2, F1.point(t1), t2, nullptr); };

  struct Scan_point { bool in = false; double th1 = 0; Vec2 p2; };
  std::vector<Scan_point> scan(n + 1);
  auto evaluate = [&](int k1, int k2) {
    Pair_eval pe;
    int best = -1;
    for (int i = 0; i <= n; ++i) {
      const Scan_point& sp = scan[i];
      if (!sp.in) continue;
      const double v = wrap(sp.th1 - theta2_of(k2, sp.p2));
      if (v > -1e299) pe.overlap = true;
      if (v > pe.value) { pe.value = v; best = i; }
    }
    if (!pe.overlap) return pe;
    // The maximum is flat, so refine where the two flanks' tangents are parallel (a sign
    // change, found to rounding by bisection) inside the bracket around it.
    auto tangent_cross = [&](double t1, bool& ok) {
      const Curve_sample s1 = F1.sample(t1);
      const Vec2 w = rot1[k1 + K](s1.point);
      const double rho = norm(w - O2);
      ok = rho >= r2_lo && rho <= r2_hi;
      if (!ok) return 0.0;
      const Vec2 d1 = rot1[k1 + K](s1.tangent);
      // Gear 2 turned by the gap at this point, i.e. as it would stand touching here.
      Curve_sample s2;
      const double v = eval_p1(k1, k2, s1.point, nullptr, &s2);
      const Vec2 d2 = rotate(s2.tangent, base2 - k2 * pitch2 + v);
      return cross(d1, d2);
    };
    double a0 = std::max(0.0, (best - 1.0) / n), b0 = std::min(1.0, (best + 1.0) / n);
    bool oka, okb;
    double fa = tangent_cross(a0, oka), fb = tangent_cross(b0, okb);
    if (oka && okb && fa * fb < 0) {
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (a0 + b0);
        bool okm;
        const double fm = tangent_cross(mid, okm);
        if ((fm < 0) == (fa < 0)) {
          if (a0 == mid && fa == fm) break; // the state repeats from here on
          a0 = mid; fa = fm;
        } else {
          if (b0 == mid) break;
          b0 = mid;
        }
      }
      pe.t1 = 0.5 * (a0 + b0);
    } else {
      double lo = std::max(0.0, (best - 1.0) / n), hi = std::min(1.0, (best + 1.0) / n);
      for (int it = 0; it < 100; ++it) { // golden section on the unimodal gap
        const double x1 = lo + 0.381966 * (hi - lo), x2 = lo + 0.618034 * (hi - lo);
        if (eval_at(k1, k2, x1, nullptr) > eval_at(k1, k2, x2, nullptr)) {
          if (hi == x2) break;
          hi = x2;
        } else {
          if (lo == x1) break;
          lo = x1;
        }
      }
      pe.t1 = 0.5 * (lo + hi);
    }
    pe.value = eval_at(k1, k2, pe.t1, &pe.t2);
    return pe;
  };

  struct Cand { int k1, k2; Pair_eval e; };
  std::vector<Cand> cands;
  for (int k1 = -K; k1 <= K; ++k1) {
    for (int i = 0; i <= n; ++i) {
      Scan_point& sp = scan[i];
      const Vec2 w = rot1[k1 + K](f1_scan[i]);
      const double rho = norm(w - O2);
      sp.in = !(rho < r2_lo || rho > r2_hi);
      if (!sp.in) continue;
      sp.th1 = std::atan2(w.y - O2.y, w.x - O2.x);
      sp.p2 = F2.point(radius2(rho));
    }
    for (int k2 = -K; k2 <= K; ++k2) {
      const Pair_eval e = evaluate(k1, k2);
      // Only the tooth of gear 2 just ahead of gear 1's tooth binds (within half a pitch).
      if (e.overlap && e.value > -1e299 && std::abs(wrap(e.value - psi0)) < 0.5 * pitch2) cands.push_back({k1, k2, e});
    }
  }
  if (cands.empty()) throw Error("tooth contact analysis: no flank pair meshes at this rotation of gear 1");
  double psi = -1e300;
  for (const auto& c : cands) psi = std::max(psi, c.e.value);
  Contact_result r;
  r.rotation1 = rotation1;
  r.rotation2 = psi;
  const Gear_pose p1 = gear1_pose(r), p2 = gear2_pose(g2, a, r);
  for (const auto& c : cands) {
    if (c.e.value < psi - tol) continue;
    Contact_point cp;
    cp.tooth1 = c.k1;
    cp.tooth2 = c.k2;
    cp.t1 = c.e.t1;
    cp.t2 = c.e.t2;
    cp.world = rotate(F1.point(c.e.t1), rotation1 - c.k1 * pitch1);
    // Local frames of tooth 0: undo the gear's pose and the tooth's index rotation.
    cp.local1 = to_local(p1, cp.world);
    cp.local2 = to_local(p2, cp.world);
    cp.radius1 = norm(cp.local1);
    cp.radius2 = norm(cp.local2);
    r.contacts.push_back(cp);
  }
  std::sort(r.contacts.begin(), r.contacts.end(), [](const Contact_point& x, const Contact_point& y) { return x.tooth1 < y.tooth1; });
  return r;
}

double rotation_at_pitch_point(const Tooth& g1, const Tooth& g2, double a) {
  const double r1 = a * g1.teeth / (g1.teeth + g2.teeth);
  const Curve& F1 = g1.curve(Boundary_curve::right_profile);
  if (r1 > norm(F1.start()) || r1 < norm(F1.end()))
    throw Error("the operating pitch circle (r = " + std::to_string(r1) + " mm) misses gear 1's involute profile");
  return polar_y(F1.point(t_at_radius(F1, r1)));
}

double iso6336_fillet_t(const Tooth& t, Flank flank) {
  const Curve& f = t.curve(flank == right_flank ? Boundary_curve::right_fillet : Boundary_curve::left_fillet);
  const double sgn = flank == right_flank ? 1.0 : -1.0;
  const double target = 30.0 * pi / 180.0;
  // Angle between the tangent (running down the fillet) and -Y_L grows from the profile's
  // steep direction towards 90 deg at the root.
  auto ang = [&](double u) { const Vec2 d = f.tangent(u); return std::atan2(sgn * d.x, -d.y); };
  const double hi0 = f.junctions().empty() ? 1.0 : f.junctions().front();
  double lo = 0.0, hi = hi0;
  if (ang(lo) >= target) return 0.0;
  if (ang(hi) < target) return hi;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ang(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

} // namespace gearquad
