// Internal: the flank geometry and the sweeps of the pair analysis (pair_analysis.h): flank
// views per tooth, touching pairs at a rotation, contact intervals over rotations, backlash,
// root finding, the messages' number formats. Shared by src/pair/analysis.cpp and
// src/pair/iso6336.cpp.
#pragma once
#include "gearquad/pair_analysis.h"
#include "gearquad/error.h"
#include "gearquad/hertz.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace gearquad::detail {

constexpr double invalid = -1e300;

inline std::string fmt(double v, int prec = 6) {
  std::ostringstream s;
  s.precision(prec);
  s << v;
  return s.str();
}
inline std::string mm(double v) { return fmt(v, 7) + " mm"; }
inline double deg(double r) { return r * 180.0 / pi; }

inline double wrap(double a) { // to (-pi, pi]
  a = std::fmod(a, 2 * pi);
  if (a > pi) a -= 2 * pi;
  if (a <= -pi) a += 2 * pi;
  return a;
}

// A rotation by a fixed angle, its cosine and sine computed once: the same arithmetic as
// rotate() (so the same bits), without a sincos per point.
struct Rotation {
  double c = 1.0, s = 0.0;
  explicit Rotation(double angle) : c(std::cos(angle)), s(std::sin(angle)) {}
  Vec2 operator()(const Vec2& p) const { return {c * p.x - s * p.y, s * p.x + c * p.y}; }
};

// A tooth's drive (right) profile, or its left profile mirrored (x -> -x) for the coast side;
// tip (t = 0) towards root (t = 1), radius decreasing.
struct Flank_view {
  const Curve* c = nullptr;
  double sx = 1.0;
  double r_tip = 0, r_root = 0;
  std::vector<double> tab; // radius at t = i / N
  std::vector<Vec2> pts;   // point at t = i / N
  std::vector<Vec2> scan;  // point at t = i / Mesh_geometry::scan_n (touch()'s first scan)
  double reach = 0;        // every point of the flank lies within this distance of one of pts
  static constexpr int N = 64;
  static constexpr std::size_t memo_size = 512;
  struct Memo { std::uint64_t key = 0; bool set = false; Curve_sample s; };
  mutable std::vector<Memo> memo_ = std::vector<Memo>(memo_size);

  Flank_view(const Curve& curve, bool mirror, int scan_n) : c(&curve), sx(mirror ? -1.0 : 1.0) {
    tab.resize(N + 1);
    pts.resize(N + 1);
    for (int i = 0; i <= N; ++i) {
      pts[i] = point(static_cast<double>(i) / N);
      tab[i] = norm(pts[i]);
    }
    scan.resize(scan_n + 1);
    for (int i = 0; i <= scan_n; ++i) scan[i] = point(static_cast<double>(i) / scan_n);
    r_tip = tab.front();
    r_root = tab.back();
    // t is the normalized arc length: a point is at most length / (2 N) from the nearest
    // sample; twice that covers a tabulated (not exact) arc length.
    reach = curve.length() / N;
    for (int i = 1; i <= N; ++i)
      if (!(tab[i] < tab[i - 1]))
        throw Error("pair analysis: a profile's radius does not fall monotonically from the tip to the root");
  }
  // c->sample(t), memoized by t's exact bits (a direct-mapped cache, the newest kept): the
  // sweeps come back to the same flank parameters (bisections from the same grid points, the
  // same pair at the same rotation in the loaded and unloaded sweeps). The same doubles.
  Curve_sample raw(double t) const {
    std::uint64_t k;
    std::memcpy(&k, &t, sizeof k);
    Memo& m = memo_[(k ^ (k >> 29) ^ (k >> 47)) & (memo_size - 1)];
    if (!m.set || m.key != k) {
      m.s = c->sample(t);
      m.key = k;
      m.set = true;
    }
    return m.s;
  }
  Curve_sample sample(double t) const {
    Curve_sample s = raw(t);
    s.point.x *= sx;
    s.tangent.x *= sx;
    return s;
  }
  Vec2 point(double t) const { return sample(t).point; }
  // t where |p(t)| = r, r in [r_root, r_tip]: table bracket, then safeguarded Newton.
  double t_at_radius(double r) const {
    int i = 0;
    {
      int lo = 0, hi = N; // tab decreasing: find i with tab[i] >= r >= tab[i+1]
      while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        (tab[mid] >= r ? lo : hi) = mid;
      }
      i = lo;
    }
    double a = static_cast<double>(i) / N, b = static_cast<double>(i + 1) / N;
    double t = a + (b - a) * (tab[i] - r) / std::max(1e-300, tab[i] - tab[i + 1]);
    const double L = c->length();
    for (int it = 0; it < 60; ++it) {
      const Curve_sample s = raw(t);
      const double rr = norm(s.point);
      const double f = rr - r;
      if (f > 0) a = t; else b = t;
      if (std::abs(f) < 1e-15 * std::max(1.0, r)) break;
      const double df = dot(s.point, s.tangent) / rr * L; // d|p|/dt < 0
      double tn = df < 0 ? t - f / df : 0.5 * (a + b);
      if (!(tn > a && tn < b)) tn = 0.5 * (a + b);
      if (std::abs(tn - t) < 1e-16) { t = tn; break; }
      t = tn;
    }
    return t;
  }
};

struct Touch {
  bool valid = false;
  double value = invalid; // gear 2 rotation (beyond pi + pi/z2) at which the pair touches
  double t1 = 0, t2 = 0;
  bool interior = false;
  Vec2 world, normal;     // contact point and gear 1's flank normal there (pair frame)
};

// The drive side of one pair of flank views (the coast side passes mirrored views).
// touch() is memoized: the sweeps ask for the same pair at the same rotation many times (the
// loaded and the unloaded sweep follow the same positions, a binding check includes the pair
// itself). Not for concurrent use of one object.
struct Mesh_geometry {
  Flank_view F1, F2;
  int z1, z2;
  double a;
  double p1, p2, base2;
  Vec2 O2;
  static constexpr int scan_n = 48; // touch()'s first scan of gear 1's flank
  Mesh_geometry(const Curve& f1, const Curve& f2, bool mirror, int z1_, int z2_, double a_)
      : F1(f1, mirror, scan_n), F2(f2, mirror, 0), z1(z1_), z2(z2_), a(a_), p1(2 * pi / z1_), p2(2 * pi / z2_),
        base2(pi + pi / z2_), O2(0.0, a_) {}

  // The rotations of gear 1's flank k1 at phi and of gear 2's flank k2.
  Rotation rotation1(int k1, double phi) const { return Rotation(phi - k1 * p1); }
  Rotation rotation2(int k2) const { return Rotation(base2 - k2 * p2); }

  // theta1 - theta2 about O2 for gear 1's flank point t1 (gear 1 at phi): the rotation of
  // gear 2 that brings its flank k2 onto that point.
  double gap(const Rotation& R1, const Rotation& R2, double t1, double* t2 = nullptr) const {
    const Vec2 w = R1(F1.point(t1));
    const Vec2 d = w - O2;
    const double rho = norm(d);
    if (rho > F2.r_tip || rho < F2.r_root) return invalid;
    const double tt = F2.t_at_radius(rho);
    if (t2) *t2 = tt;
    const Vec2 q = R2(F2.point(tt));
    return wrap(std::atan2(d.y, d.x) - std::atan2(q.y, q.x));
  }

  // Derivative of gap() along gear 1's flank (per unit arc length), from the tangents: exact
  // to first order, so its sign is reliable where the gap itself is flat (at its maximum).
  double dgap(const Rotation& R1, const Rotation& R2, double t1) const {
    const Curve_sample s1 = F1.sample(t1);
    const Vec2 w = R1(s1.point), dw = R1(s1.tangent);
    const Vec2 u = w - O2;
    const double rho = norm(u);
    const double t2 = F2.t_at_radius(std::clamp(rho, F2.r_root, F2.r_tip));
    const Curve_sample s2 = F2.sample(t2);
    const Vec2 q = R2(s2.point), dq = R2(s2.tangent);
    const double dth1 = cross(u, dw) / (rho * rho), drho = dot(u, dw) / rho;
    const double dth2_drho = (cross(q, dq) / (rho * rho)) / (dot(q, dq) / rho);
    return dth1 - dth2_drho * drho;
  }
  bool valid_at(const Rotation& R1, double t1) const { return valid_point(R1, F1.point(t1)); }
  bool valid_point(const Rotation& R1, const Vec2& p1) const {
    const double rho = norm(R1(p1) - O2);
    return rho <= F2.r_tip && rho >= F2.r_root;
  }
  // False only when no point of gear 1's flank (rotated by R1) can lie within gear 2's flank
  // radii: from the flank's samples and their reach, with a margin far above rounding.
  bool may_overlap(const Rotation& R1) const {
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (const Vec2& p : F1.pts) {
      const double rho = norm(R1(p) - O2);
      lo = std::min(lo, rho);
      hi = std::max(hi, rho);
    }
    const double margin = F1.reach + 1e-9 * (a + F2.r_tip);
    return !(lo - margin > F2.r_tip || hi + margin < F2.r_root);
  }

  // Where gear 2's flank k2 touches gear 1's flank k1 (gear 1 at phi): the maximum of the gap
  // over the part of gear 1's flank that lies within gear 2's flank radii. Interior when the
  // tangents are parallel strictly inside both flanks (sign change of dgap), else an edge.
  Touch touch(int k1, int k2, double phi) const {
    const Touch_key key{k1, k2, phi};
    const auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    const Touch r = touch_uncached(k1, k2, phi);
    cache_.emplace(key, r);
    return r;
  }

  // The pairs that mesh (k1 + k2 = c) and bind: c from the pair nearest the conjugate estimate.
  int find_partner_sum(double phi) const {
    const double psi0 = -phi * z1 / z2;
    const int K = 3;
    double bestv = invalid;
    int c = 0;
    bool found = false;
    for (int k1 = -K; k1 <= K; ++k1)
      for (int k2 = -K; k2 <= K; ++k2) {
        const Touch t = touch(k1, k2, phi);
        if (!t.valid || std::abs(wrap(t.value - psi0)) >= 0.5 * p2) continue;
        if (t.value > bestv) { bestv = t.value; c = k1 + k2; found = true; }
      }
    if (!found) throw Error("no flank pair meshes");
    return c;
  }
  // Gear 2's rotation with the drive flanks touching: the largest touch value of the pairs.
  double binding(int c, double phi, int K = 3) const {
    double v = invalid;
    const int j0 = static_cast<int>(std::lround(-phi / p1)); // gear 1's tooth nearest the line of centres
    for (int j = j0 - K; j <= j0 + K; ++j) v = std::max(v, touch(j, c - j, phi).value);
    return v;
  }
  // Pair (k1, c - k1) touches on both profiles at phi (the pair alone), and, when `binding`,
  // no other pair holds gear 2 off it by more than tol.
  bool in_contact(int k1, int c, double phi, double tol, bool binding_only) const {
    const Touch t = touch(k1, c - k1, phi);
    if (!t.valid || !t.interior) return false;
    if (!binding_only) return true;
    // t.value >= binding(c, phi) - tol, pair by pair (rounding is monotone, so the same answer;
    // binding's max skips NaN values, so does this), stopping at the first pair that holds off.
    if (std::isnan(t.value)) return false;
    const int j0 = static_cast<int>(std::lround(-phi / p1));
    for (int j = j0 - 3; j <= j0 + 3; ++j) {
      const double v = touch(j, c - j, phi).value;
      if (!std::isnan(v) && !(t.value >= v - tol)) return false;
    }
    return true;
  }

private:
  struct Touch_key {
    int k1, k2;
    double phi;
    bool operator==(const Touch_key& o) const { return k1 == o.k1 && k2 == o.k2 && std::memcmp(&phi, &o.phi, sizeof phi) == 0; }
  };
  struct Touch_hash {
    std::size_t operator()(const Touch_key& k) const {
      std::uint64_t b;
      std::memcpy(&b, &k.phi, sizeof b);
      return std::hash<std::uint64_t>()(b ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.k1)) << 40) ^
                                        (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.k2)) << 20));
    }
  };
  mutable std::unordered_map<Touch_key, Touch, Touch_hash> cache_;

  // The bisections below stop once the midpoint equals an end: from there on every step would
  // assign an end to itself (the ends keep their sides), so the result is the same.
  Touch touch_uncached(int k1, int k2, double phi) const {
    Touch r;
    const Rotation R1 = rotation1(k1, phi);
    if (!may_overlap(R1)) return r; // every sample below would be outside gear 2's flank radii
    const Rotation R2 = rotation2(k2);
    constexpr int n = scan_n;
    std::array<bool, n + 1> ok{};
    int runs = 0, first = -1;
    for (int i = 0; i <= n; ++i) {
      ok[i] = valid_point(R1, F1.scan[i]); // = valid_at(R1, i / n): the same point, made once
      if (ok[i] && (i == 0 || !ok[i - 1])) ++runs;
      if (ok[i] && first < 0) first = i;
    }
    if (first < 0) return r;
    // The best sample only selects the valid run to refine: with one run, any of its samples.
    int best = first;
    if (runs > 1) {
      double bestv = invalid;
      for (int i = 0; i <= n; ++i) {
        if (!ok[i]) continue; // gap() is `invalid` there, never the best
        const double v = gap(R1, R2, static_cast<double>(i) / n);
        if (v > bestv) { bestv = v; best = i; }
      }
    }
    // The valid run of samples around the best one, its ends refined by bisection.
    int ia = best, ib = best;
    while (ia > 0 && ok[ia - 1]) --ia;
    while (ib < n && ok[ib + 1]) ++ib;
    auto refine_end = [&](double in, double out) {
      for (int it = 0; it < 56; ++it) {
        const double mid = 0.5 * (in + out);
        if (mid == in || mid == out) break;
        (valid_at(R1, mid) ? in : out) = mid;
      }
      return in;
    };
    const double ta = ia > 0 ? refine_end(ia / static_cast<double>(n), (ia - 1.0) / n) : 0.0;
    const double tb = ib < n ? refine_end(ib / static_cast<double>(n), (ib + 1.0) / n) : 1.0;
    const double da = dgap(R1, R2, ta), db = dgap(R1, R2, tb);
    double t1;
    bool root = false;
    if (da <= 0.0 && db >= 0.0) {
      t1 = gap(R1, R2, ta) >= gap(R1, R2, tb) ? ta : tb; // not unimodal here: the better end
    } else if (da <= 0.0) {
      t1 = ta;
    } else if (db >= 0.0) {
      t1 = tb;
    } else {
      double lo = ta, hi = tb;
      const bool ends_known = da > 0.0; // not NaN: then dgap(lo) > 0 and !(dgap(hi) > 0) throughout
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (ends_known && (mid == lo || mid == hi)) break;
        (dgap(R1, R2, mid) > 0.0 ? lo : hi) = mid;
      }
      t1 = 0.5 * (lo + hi);
      root = true;
    }
    r.t1 = t1;
    r.value = gap(R1, R2, t1, &r.t2);
    if (r.value <= invalid) return r;
    r.valid = true;
    r.interior = root && t1 > 0.0 && t1 < 1.0 && r.t2 > 0.0 && r.t2 < 1.0;
    const Curve_sample s = F1.sample(t1);
    r.world = R1(s.point);
    r.normal = R1(perp_left(s.tangent));
    return r;
  }
};

struct Pair_views {
  Mesh_geometry drive, coast;
  Pair_views(const Tooth& g1, const Tooth& g2, double a)
      : drive(g1.curve(Boundary_curve::right_profile), g2.curve(Boundary_curve::right_profile), false, g1.teeth, g2.teeth, a),
        coast(g1.curve(Boundary_curve::left_profile), g2.curve(Boundary_curve::left_profile), true, g1.teeth, g2.teeth, a) {}
  const Mesh_geometry& side(Mesh_side s) const { return s == drive_side ? drive : coast; }
};

struct Sweep { bool found = false; double lo = 0, hi = 0; int k1 = 0, c = 0; };

// The interval of gear-1 rotations (in this side's frame) over which one tooth pair touches on
// its profiles, starting from phi0; tol < 0: the pair alone, else binding within tol (rad).
inline Sweep contact_interval(const Mesh_geometry& g, double phi0, double tol = -1.0) {
  const bool binding_only = tol >= 0.0;
  Sweep s;
  for (int i = 0;; ++i) { // the meshing pairs, from the first position where any pair meshes
    try {
      s.c = g.find_partner_sum(phi0 + i * g.p1 / 8.0);
      break;
    } catch (const Error&) {
      if (i == 7) throw;
    }
  }
  const double h = g.p1 / 32.0;
  // A position with tooth 0 of gear 1 in contact, nearest phi0.
  double start = 0;
  bool ok = false;
  for (int i = 0; i <= 48 && !ok; ++i)
    for (int sg : {1, -1}) {
      const double phi = phi0 + sg * i * h;
      if (g.in_contact(0, s.c, phi, tol, binding_only)) { start = phi; ok = true; break; }
      if (i == 0) break;
    }
  if (!ok) {
    // A contact interval narrower than the scan step: between a position where the pair would
    // touch with an edge on the entering side (gear 1's root end or gear 2's tip) and one on the
    // leaving side (or where it no longer overlaps), the pair touches on both profiles, if
    // anywhere; bisect for it.
    // With phi increasing (against the drive) a pair meets: no overlap, the leaving edge (gear
    // 1's tip or gear 2's root end), contact on both profiles, the entering edge (gear 1's root
    // end or gear 2's tip), no overlap: an order -1 / 0 / +1 to bisect on, no overlap counting
    // as the end of the bracket it is on.
    auto order = [&](double phi, int none) {
      const Touch t = g.touch(0, s.c, phi);
      if (!t.valid) return none;
      if (t.interior) return 0;
      return t.t1 <= 0.0 || t.t2 >= 1.0 ? -1 : 1;
    };
    for (int i = -48; i < 48 && !ok; ++i) {
      double a = phi0 + i * h, b = a + h;
      const bool a_none = !g.touch(0, s.c, a).valid, b_none = !g.touch(0, s.c, b).valid;
      if (a_none && b_none) continue;
      const int none = a_none ? -1 : 1; // which end the non-overlapping positions are on
      const int oa = order(a, -1), ob = order(b, 1);
      if (!(oa < 0 && ob > 0)) continue;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (a + b);
        const int om = order(mid, none);
        if (om == 0) {
          if (g.in_contact(0, s.c, mid, tol, binding_only)) { start = mid; ok = true; }
          break;
        }
        (om < 0 ? a : b) = mid;
      }
    }
    if (!ok) return s;
  }
  s.found = true;
  s.k1 = 0;
  auto edge = [&](double dir) {
    double in = start, out = start;
    const double step = g.p1 / 16.0;
    for (int i = 1; i <= 16 * 4; ++i) {
      out = start + dir * i * step;
      if (!g.in_contact(0, s.c, out, tol, binding_only)) break;
      in = out;
    }
    for (int it = 0; it < 48; ++it) { // in is in contact, out not (or equal to in): stop as in touch()
      const double mid = 0.5 * (in + out);
      if (mid == in || mid == out) break;
      (g.in_contact(0, s.c, mid, tol, binding_only) ? in : out) = mid;
    }
    return 0.5 * (in + out);
  };
  s.lo = edge(-1.0);
  s.hi = edge(+1.0);
  return s;
}

inline double pitch_rotation_or(const Tooth& g1, const Tooth& g2, double a, double fallback) {
  try { return rotation_at_pitch_point(g1, g2, a); } catch (const Error&) { return fallback; }
}

struct Backlash { double angle = 0, lever = 0; };

// `sums`: the meshing pairs' index sums (drive, coast) when known (they do not change with the
// centre distance), else found here.
inline Backlash backlash_at(const Pair_views& v, double phi, std::array<int, 2>* sums = nullptr, bool known = false) {
  const int cd = known ? (*sums)[0] : v.drive.find_partner_sum(phi), cc = known ? (*sums)[1] : v.coast.find_partner_sum(-phi);
  if (sums) *sums = {cd, cc};
  const double r2d = v.drive.binding(cd, phi);
  // Coast: the mirrored pair at -phi; its gear 2 rotation r' is -r in the real pair.
  double bestv = invalid;
  Touch bt;
  const int j0 = static_cast<int>(std::lround(phi / v.coast.p1));
  for (int j = j0 - 3; j <= j0 + 3; ++j) {
    const Touch t = v.coast.touch(j, cc - j, -phi);
    if (t.value > bestv) { bestv = t.value; bt = t; }
  }
  if (r2d <= invalid || bestv <= invalid) throw Error("no flank pair meshes");
  const double r2c = -bestv;
  const double p2 = v.drive.p2;
  double d = std::fmod(r2c - r2d, p2);
  // The coast touch is known modulo the pitch; interference beyond a quarter pitch cannot
  // occur above the tip/root limit, while a large backlash may exceed half a pitch.
  if (d > 0.75 * p2) d -= p2;
  if (d <= -0.25 * p2) d += p2;
  Backlash b;
  b.angle = d;
  b.lever = std::abs(cross(bt.world - v.coast.O2, normalized(bt.normal)));
  return b;
}

inline void check_teeth(const Tooth& g1, const Tooth& g2, double a) {
  if (!(a > 0.0)) throw Error("centre_distance = " + mm(a) + ": must be positive");
  if (g1.teeth < 1 || g2.teeth < 1) throw Error("pair analysis: both gears need their number of teeth");
}

inline double tip_root_limit(const Tooth& g1, const Tooth& g2) {
  return std::max(g1.tip_radius + g2.root_radius, g2.tip_radius + g1.root_radius);
}

inline std::string range_text(const Centre_distance_range& r) {
  std::string s;
  if (std::isnan(r.max_contact_ratio_one))
    s = "no centre distance gives a contact ratio of at least 1 (it is " + fmt(r.contact_ratio_at_min, 4) + " at " + mm(r.min) + ")";
  else
    s = "centre distances from " + mm(r.min) + " to " + mm(r.max_contact_ratio_one) + " mesh with a contact ratio of at least 1";
  if (!std::isnan(r.max_meshing))
    s += "; from " + mm(r.min) + " to " + mm(r.max_meshing) + " the active profiles meet at all";
  s += " (the tip circles overlap up to " + mm(r.max_tips) + ", the tips reach the other root circle below " + mm(r.tip_root_limit) + ")";
  return s;
}

// Root of f(x) = target for f increasing on [lo, hi]; f may be NaN (undefined) towards hi,
// which counts as above the target. Illinois regula falsi while both ends are defined,
// bisection otherwise and every eighth step.
template <class F> inline double solve_increasing(F f, double lo, double hi, double target, double xtol) {
  double flo = f(lo) - target, fhi = f(hi) - target;
  if (flo >= 0.0) return lo;
  if (fhi < 0.0) return hi;
  int side = 0;
  for (int it = 0; it < 200 && hi - lo > xtol; ++it) {
    double x = 0.5 * (lo + hi);
    if (std::isfinite(flo) && std::isfinite(fhi) && it % 8 != 7) {
      const double xs = lo - flo * (hi - lo) / (fhi - flo);
      if (xs > lo && xs < hi) x = xs;
    }
    const double fx = f(x) - target;
    if (fx < 0.0) {
      lo = x; flo = fx;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else { // above, or undefined
      hi = x; fhi = fx;
      if (side == 1) flo *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

inline double involute_ratio(double ra1, double rb1, double ra2, double rb2, double a, double alpha_w, double pb) {
  return (std::sqrt(ra1 * ra1 - rb1 * rb1) + std::sqrt(ra2 * ra2 - rb2 * rb2) - a * std::sin(alpha_w)) / pb;
}

} // namespace gearquad::detail
