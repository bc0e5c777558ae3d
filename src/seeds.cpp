#include "gearquad/seeds.h"
#include "gearquad/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace gearquad {
namespace {

std::vector<double> from_sizes(const std::vector<double>& h) {
  std::vector<double> t(h.size() + 1, 0.0);
  double total = 0;
  for (double v : h) total += v;
  for (std::size_t i = 0; i < h.size(); ++i) t[i + 1] = t[i] + h[i] / total;
  t.back() = 1.0;
  return t;
}

std::vector<double> uniform(int n) {
  std::vector<double> t(n + 1);
  for (int i = 0; i <= n; ++i) t[i] = static_cast<double>(i) / n;
  return t;
}

// Continuous number of segments of a geometric progression growing from size a to size b
// over length L (ratio q = (L - a) / (L - b) between consecutive segments).
double gp_count(double L, double a, double b) {
  if (std::abs(b - a) <= 1e-12 * std::max(a, b)) return L / a;
  if (L <= std::max(a, b)) return 1.0;
  const double q = (L - a) / (L - b);
  return 1.0 + std::log(b / a) / std::log(q);
}

// n segments whose sizes run from ~a to ~b in geometric progression, scaled to fill the curve.
std::vector<double> gp_between(int n, double a, double b) {
  if (n == 1) return {0.0, 1.0};
  const double q = std::pow(b / a, 1.0 / (n - 1));
  std::vector<double> h(n);
  for (int k = 0; k < n; ++k) h[k] = std::pow(q, k);
  return from_sizes(h);
}

// n segments with consecutive ratio q, scaled to the curve.
std::vector<double> gp_ratio(int n, double q) {
  std::vector<double> h(n);
  for (int k = 0; k < n; ++k) h[k] = std::pow(q, k);
  return from_sizes(h);
}

// n segments starting with size h0 whose geometric sizes fill exactly L. A curve too short for
// n segments of h0 is divided uniformly: a progression shrinking away from its smallest
// neighbour would put slivers at the far end (down to 1e-6 of the curve at nseg = 1 with the
// paper's counts).
std::vector<double> gp_first(int n, double h0, double L) {
  if (n == 1) return {0.0, 1.0};
  if (!(n * h0 < L)) return uniform(n);
  auto sum = [&](double q) { double s = 0, p = 1; for (int k = 0; k < n; ++k) { s += p; p *= q; } return h0 * s; };
  double lo = 0.0, hi = std::log(1e6); // log of the ratio: it grows, as n h0 < L
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (sum(std::exp(mid)) < L ? lo : hi) = mid;
  }
  return gp_ratio(n, std::exp(0.5 * (lo + hi)));
}

std::vector<double> reversed_params(const std::vector<double>& t) {
  std::vector<double> r(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) r[i] = 1.0 - t[t.size() - 1 - i];
  r.front() = 0.0; r.back() = 1.0;
  return r;
}

struct Scheme {
  const Decomposition& d;
  Seeds s;
  std::array<double, 24> L{};
  explicit Scheme(const Decomposition& dd) : d(dd) {
    for (int c = 1; c <= 23; ++c) L[c] = d.curves[c].length();
  }
  bool seeded(int c) const { return !s.t[c].empty(); }
  // Size of curve c's segment that touches point p.
  double elem(int c, int p) const {
    const auto& t = s.t[c];
    if (d.ends[c][0] == p) return (t[1] - t[0]) * L[c];
    if (d.ends[c][1] == p) return (t[t.size() - 1] - t[t.size() - 2]) * L[c];
    throw Error("internal: curve c" + std::to_string(c) + " does not end at point " + point_name(p));
  }
  // Smallest segment of the seeded curves touching either end of c; returns {size, at_end}.
  std::pair<double, bool> smallest_adjacent(int c) const {
    double best = std::numeric_limits<double>::infinity();
    bool at_end = false;
    for (int e = 0; e < 2; ++e) {
      const int p = d.ends[c][e];
      for (int o = 1; o <= 23; ++o) {
        if (o == c || !seeded(o) || (d.ends[o][0] != p && d.ends[o][1] != p)) continue;
        const double h = elem(o, p);
        if (h < best) { best = h; at_end = e == 1; }
      }
    }
    return {best, at_end};
  }
  void set_first_smallest(int c, int n) {
    const auto [h0, at_end] = smallest_adjacent(c);
    const auto t = gp_first(n, h0, L[c]);
    s.t[c] = at_end ? reversed_params(t) : t;
  }
};

constexpr int max_curve_divisions = 100000000;

int round_count(double n) { return std::max(1, static_cast<int>(std::lround(n))); }

std::string show(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// Elements of one tooth from the counts of its curve groups: patches A n18 x n15 (II x IV),
// B n19 x n6 (III x IV), C n20 x n16 (II x nseg), D n21 x n7 (III x nseg), E n22 x n20
// (nseg x II), F n23 x n10 (nseg x III), G n13 x n17 and H n14 x n12 (nseg x V). In double:
// the counts may be far beyond int before they are refused.
double elements_of(double nseg, double II, double III, double IV, double V) {
  return II * IV + III * IV + nseg * (2 * II + 2 * III + 2 * V);
}

// Refuses one tooth of more than max_elements, before the seeds are allocated. `at_least`: some
// counts are not known yet (taken as 1), so the estimate is a lower bound.
void check_tooth_size(double elements, const Seeding_options& o, bool at_least, const std::string& counts) {
  if (!(elements <= o.max_elements))
    throw Error("mesh: " + counts + " give " + (at_least ? "at least " : "") + show(elements) +
                " base elements per tooth, more than the limit of " + show(o.max_elements) +
                " (about 1.6 kB each through the pipeline); lower mesh.nseg or the counts");
}

// A progression's count capped so that the curve's segments are on average no shorter than the
// element size h across its patch over max_aspect: the count the geometry needs. Without the cap
// a progression from a tiny segment (a narrow top land's) to a small one (a small fillet's) along
// a long profile takes hundreds of segments (n3 = 347 at nseg 6 on one gear): its count grows
// as L ln(b/a) / b.
double aspect_capped(double n, double L, double h, double max_aspect) {
  if (!(h > 0) || std::isnan(n)) return n;
  return std::min(n, std::max(1.0, std::ceil(max_aspect * L / h)));
}

// A count rounded from a progression (as round_count), refused before it is converted to int
// when it is not a number or beyond the element limit.
double progression_count(double n, const char* what) {
  if (std::isnan(n)) throw Error(std::string("mesh: the automatic count of ") + what + " is not a number (degenerate curves)");
  return std::max(1.0, std::round(n));
}

// IV's count for patch A (profile c3, top land c4, base c18) or B (c6, c5, c19). The profile's
// progression alone (from the top land's segment at the tip to the fillet's at the base) counts
// the rows that keep the elements beside the profile square; the patch's other side, the axis
// c15, runs from the top land's segment at Q9 to the base's at Q10, which are several times
// larger where the patch is graded across (a small fillet beside a long axis segment c16): the
// profile's count alone then gives a band of flat elements along the axis (data/asymmetric.toml:
// 35 rows against 7 wanted there, f_O 17 in the base mesh). The geometric mean of the two counts
// makes the worst aspect ratio on either side the same, and the smallest that one count can give.
double profile_and_axis_count(const Scheme& S, int profile, int land, int base, double a, double b) {
  const double n_profile = gp_count(S.L[profile], a, b);
  const double n_axis = gp_count(S.L[15], S.elem(land, 9), S.elem(base, 10));
  if (!(n_profile > 0 && n_axis > 0)) return n_profile; // degenerate curves: refused by the caller
  return std::sqrt(n_profile * n_axis);
}

// The divisions as given (validated against R1-R8).
Seeds explicit_seeds(const Seeding_options& o, bool shared) {
  Seeds s;
  std::array<int, 24> n{};
  for (int c = 1; c <= 23; ++c) n[c] = o.divisions[c].n;
  const std::string bad = check_requirements(n, shared);
  if (!bad.empty()) throw Error("mesh divisions: " + bad);
  for (int c = 1; c <= 23; ++c) {
    const auto& cd = o.divisions[c];
    if (cd.distribution == Distribution::geometric && !(std::isfinite(cd.ratio) && cd.ratio > 0))
      throw Error("mesh divisions: n" + std::to_string(c) + " ratio = " + show(cd.ratio) +
                  ": the last over the first segment size must be a positive number");
  }
  double e = 0;
  for (const Patch& p : patches()) e += static_cast<double>(n[p.sides[0].curve]) * n[p.sides[1].curve];
  check_tooth_size(e, o, false, "the divisions");
  for (int c = 1; c <= 23; ++c) {
    const auto& cd = o.divisions[c];
    s.t[c] = cd.distribution == Distribution::uniform ? uniform(cd.n) : geometric_parameters(cd.n, cd.ratio);
  }
  if (shared && (s.t[9] != s.t[10] || s.t[11] != s.t[12]))
    throw Error("mesh divisions: R8 needs the same distribution on c9 and c10 and on c11 and c12 "
                "(neighbouring teeth share their rim sides)");
  return s;
}

// Operation V (c11, c17, c12) after II-IV.
void seed_rim_rows(Scheme& S, const Seeding_options& o, bool shared, int nII, int nIII, int nIV) {
  Seeds& s = S.s;
  const auto& given = o.counts_per_nseg;
  const int nseg = o.nseg;
  const double D = nseg;
  // V: rim sides below Q14/Q15 and the axis below Q13 with one count. Patches G and H: c11, c17,
  // c12 against c13/c22 and c14/c23 across them. A given count keeps §3.3's V-U (uniform rows).
  // The scheme's own counts grade them (V-GP) from the
  // segment across the patch at the top (c22/c23) to that at the rim (c13/c14): on small pinions
  // G and H taper five to one towards the rim, and uniform rows leave the rim's elements long
  // and thin (random sample: f_O max 99th percentile 35 -> 28, largest 48 -> 36).
  const double hG = (S.L[13] + S.L[22]) / (2 * D), hH = (S.L[14] + S.L[23]) / (2 * D);
  const bool graded = given.V == 0;
  const double top11 = S.elem(22, 14), bot11 = S.elem(13, 7), top12 = S.elem(23, 15), bot12 = S.elem(14, 8);
  const double top17 = 0.5 * (S.elem(22, 13) + S.elem(23, 13)), bot17 = 0.5 * (S.elem(13, 16) + S.elem(14, 16));
  double dV = given.V * D;
  if (graded) {
    const double n11 = aspect_capped(gp_count(S.L[11], top11, bot11), S.L[11], hG, o.max_aspect);
    const double n12 = aspect_capped(gp_count(S.L[12], top12, bot12), S.L[12], hH, o.max_aspect);
    const double n17 = aspect_capped(gp_count(S.L[17], top17, bot17), S.L[17], 0.5 * (hG + hH), o.max_aspect);
    dV = progression_count((n11 + n12 + n17) / 3.0, "V (c11, c17, c12)");
  }
  check_tooth_size(elements_of(D, nII, nIII, nIV, dV), o, false,
                   "nseg = " + std::to_string(nseg) + " and the counts of operations II-V");
  const int nV = static_cast<int>(dV);
  if (graded) {
    s.t[11] = gp_between(nV, top11, bot11);
    s.t[12] = gp_between(nV, top12, bot12);
    if (shared) s.t[11] = s.t[12] = gp_between(nV, 0.5 * (top11 + top12), 0.5 * (bot11 + bot12)); // R8
    s.t[17] = gp_between(nV, top17, bot17);
  } else {
    for (int c : {11, 17, 12}) s.t[c] = uniform(nV);
  }
}

} // namespace

double base_elements_per_tooth(const Seeds& s) {
  double e = 0;
  for (const Patch& p : patches()) e += static_cast<double>(s.n(p.sides[0].curve)) * s.n(p.sides[1].curve);
  return e;
}

void check_base_mesh_size(const Seeds& s, int teeth, const Seeding_options& o) {
  const double per = base_elements_per_tooth(s);
  const double total = per * teeth;
  if (!(total <= o.max_elements))
    throw Error("mesh: " + show(per) + " base elements per tooth x " + std::to_string(teeth) + " teeth = " + show(total) +
                " elements, more than the limit of " + show(o.max_elements) +
                " (about 1.6 kB each through the pipeline); lower mesh.nseg or the section's teeth");
}

std::vector<double> geometric_parameters(int n, double ratio) {
  if (n < 1) throw Error("a curve needs at least one division");
  if (n > max_curve_divisions)
    throw Error(std::to_string(n) + " divisions on one curve: more than the limit of " +
                std::to_string(max_curve_divisions) + " (the seeds alone would take " + show(8.0 * (n + 1.0)) + " bytes)");
  if (!(std::isfinite(ratio) && ratio > 0))
    throw Error("geometric division ratio = " + show(ratio) + ": the last over the first segment size must be a positive number");
  if (n == 1 || ratio == 1.0) return uniform(n);
  return gp_ratio(n, std::pow(ratio, 1.0 / (n - 1)));
}

std::string check_requirements(const std::array<int, 24>& n, bool shared) {
  struct Req { const char* name; std::vector<int> c; };
  const Req reqs[] = {{"R1", {8, 23, 14}},     {"R2", {1, 22, 13}},     {"R3", {2, 16, 7}},
                      {"R4", {4, 18, 20, 9}},  {"R5", {5, 19, 21, 10}}, {"R6", {3, 15, 6}},
                      {"R7", {11, 17, 12}}};
  for (int c = 1; c <= 23; ++c)
    if (n[c] < 1) return "n" + std::to_string(c) + " = " + std::to_string(n[c]) + ": every curve needs at least 1 division";
  auto fail = [&](const char* name, const std::vector<int>& cs, const char* why) {
    std::string lhs, rhs;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      lhs += (i ? " = n" : "n") + std::to_string(cs[i]);
      rhs += (i ? ", " : "") + std::to_string(n[cs[i]]);
    }
    return std::string(name) + " needs " + lhs + ", got " + rhs + why;
  };
  for (const auto& r : reqs)
    for (int c : r.c)
      if (n[c] != n[r.c[0]]) return fail(r.name, r.c, "");
  if (shared && n[9] != n[10])
    return fail("R8", {9, 10}, " (neighbouring teeth share their rim sides)");
  return {};
}

Seeds seed_curves(const Decomposition& d, const Seeding_options& o, bool shared) {
  if (!(o.max_elements > 0)) throw Error("mesh: max_elements = " + show(o.max_elements) + ": must be positive");
  if (!(o.max_aspect >= 1 && std::isfinite(o.max_aspect)))
    throw Error("mesh: max_aspect = " + show(o.max_aspect) + ": must be a finite number of at least 1");
  Scheme S(d);
  Seeds& s = S.s;
  if (o.explicit_divisions) return explicit_seeds(o, shared);
  if (o.nseg < 1) throw Error("nseg = " + std::to_string(o.nseg) + ": use at least 1");
  const auto& given = o.counts_per_nseg;
  for (auto [name, k] : {std::pair<const char*, int>{"II", given.II}, {"III", given.III}, {"IV", given.IV}, {"V", given.V}})
    if (k < 0)
      throw Error(std::string("mesh: counts_per_nseg ") + name + " = " + std::to_string(k) +
                  ": give at least 1, or 0 for the progression's count");
  const int nseg = o.nseg;
  // The sizes are checked in double before anything is allocated: a count given per nseg may
  // overflow int, and a progression's count may be huge on degenerate curves.
  const double D = nseg;
  auto given_or_1 = [&](int k) { return k > 0 ? k * D : 1.0; };
  check_tooth_size(elements_of(D, given_or_1(given.II), given_or_1(given.III), given_or_1(given.IV), given_or_1(given.V)),
                   o, !(given.II > 0 && given.III > 0 && given.IV > 0 && given.V > 0), "nseg = " + std::to_string(nseg) +
                   " and counts_per_nseg");
  // I-U: R1, R2, R3 curves uniformly in nseg segments.
  for (int c : {8, 23, 14, 1, 22, 13, 2, 16, 7}) s.t[c] = uniform(nseg);
  // IIa / IIIa: counts from the progressions along c18 and c19.
  const double a18 = S.elem(2, 3), b18 = S.elem(16, 10);
  const double a19 = S.elem(16, 10), b19 = S.elem(7, 4);
  // Patches C and D: c18 and c19 against c2, c16 and c7 (nseg segments each) across them.
  const double hC = (S.L[2] + S.L[16]) / (2 * D), hD = (S.L[7] + S.L[16]) / (2 * D);
  // Patches C and E both take n_II across (c18, c20 and c9), D and F n_III (c19, c21, c10): the
  // count is the mean of the three progressions, each from the fillet's segment at one end to the
  // segment of the axis or rim side curve at the other. c18's alone (§3.3) leaves c20 and c9, which
  // are longer on most teeth, two steps from a fillet segment to one five times larger (the
  // cycloidal tooth: base f_O 14 in patch E). On the random sample this lowers the 99th percentile
  // of f_O max from 49 to 35 (README, "Mesh quality").
  const double n2c = aspect_capped(
      (gp_count(S.L[18], a18, b18) + gp_count(S.L[20], S.elem(2, 11), 0.5 * (S.elem(16, 13) + S.elem(22, 13))) +
       gp_count(S.L[9], S.elem(1, 5), S.elem(22, 14))) / 3.0,
      S.L[18], hC, o.max_aspect);
  const double n3c = aspect_capped(
      (gp_count(S.L[19], a19, b19) + gp_count(S.L[21], 0.5 * (S.elem(16, 13) + S.elem(23, 13)), S.elem(7, 12)) +
       gp_count(S.L[10], S.elem(8, 6), S.elem(23, 15))) / 3.0,
      S.L[19], hD, o.max_aspect);
  const double dII = given.II > 0 ? given.II * D : progression_count(n2c, "IIa (c18)");
  const double dIII = given.III > 0 ? given.III * D : progression_count(n3c, "IIIa (c19)");
  const std::string so_far = "nseg = " + std::to_string(nseg) + " and the counts of operations II and III";
  check_tooth_size(elements_of(D, dII, dIII, given_or_1(given.IV), given_or_1(given.V)), o, true, so_far);
  int nII = static_cast<int>(dII);
  int nIII = static_cast<int>(dIII);
  if (shared && nII != nIII) {
    if (given.II > 0 && given.III > 0)
      throw Error("mesh: counts_per_nseg II = " + std::to_string(given.II) + " and III = " + std::to_string(given.III) +
                  " differ, but neighbouring teeth share their rim sides (R8 needs n9 = n10): give equal counts");
    nII = nIII = given.II > 0 ? nII : given.III > 0 ? nIII : round_count(0.5 * (n2c + n3c)); // R8
  }
  s.t[18] = gp_between(nII, a18, b18);
  s.t[19] = gp_between(nIII, a19, b19);
  const double qII = nII > 1 ? std::pow(b18 / a18, 1.0 / (nII - 1)) : 1.0;
  const double qIII = nIII > 1 ? std::pow(b19 / a19, 1.0 / (nIII - 1)) : 1.0;
  // IIb / IIIb: c9, c20 and c21, c10 from their smallest adjacent segment.
  // With the scheme's own counts, c20 and c21 run from the fillet's segment to the mean of the
  // segments at Q13 (c16, c22, c23): from the fillet's alone their progression overshoots
  // there (shifted pinion: 4.2 mm against 2.8 at Q13; on the benchmark's 11 other teeth f_O max
  // 8.8 -> 7.5). The given counts keep §3.3's IIb (the paper's meshes).
  const double at_q13 = (S.elem(16, 13) + S.elem(22, 13) + S.elem(23, 13)) / 3.0;
  S.set_first_smallest(9, nII);
  if (given.II == 0) s.t[20] = gp_between(nII, 0.5 * (S.elem(1, 11) + S.elem(2, 11)), at_q13);
  else S.set_first_smallest(20, nII);
  if (given.III == 0) s.t[21] = gp_between(nIII, at_q13, 0.5 * (S.elem(7, 12) + S.elem(8, 12)));
  else S.set_first_smallest(21, nIII);
  S.set_first_smallest(10, nIII);
  if (shared) { // R8: both rim sides take the finer of the two progressions
    const bool nine = s.t[9][1] <= s.t[10][1];
    s.t[nine ? 10 : 9] = s.t[nine ? 9 : 10];
  }
  // IIc / IIIc: the top land halves with the same counts and ratios.
  s.t[4] = gp_ratio(nII, qII);
  s.t[5] = gp_ratio(nIII, qIII);
  // IV-GP: profiles and the axis segment c15 with the averaged count.
  const double a3 = S.elem(4, 1), b3 = S.elem(2, 3);
  const double a6 = S.elem(5, 2), b6 = S.elem(7, 4);
  // Patches A and B: the profiles against c18/c4 and c19/c5 across them.
  const double hA = (S.L[18] + S.L[4]) / (2 * nII), hB = (S.L[19] + S.L[5]) / (2 * nIII);
  const double n3 = aspect_capped(profile_and_axis_count(S, 3, 4, 18, a3, b3), S.L[3], hA, o.max_aspect);
  const double n6 = aspect_capped(profile_and_axis_count(S, 6, 5, 19, a6, b6), S.L[6], hB, o.max_aspect);
  const double dIV = given.IV > 0 ? given.IV * D : progression_count(0.5 * (n3 + n6), "IV (c3, c6)");
  check_tooth_size(elements_of(D, nII, nIII, dIV, given_or_1(given.V)), o, !(given.V > 0),
                   "nseg = " + std::to_string(nseg) + " and the counts of operations II, III and IV");
  const int nIV = static_cast<int>(dIV);
  s.t[3] = gp_between(nIV, a3, b3);
  s.t[6] = gp_between(nIV, a6, b6);
  s.t[15] = gp_between(nIV, 0.5 * (S.elem(4, 9) + S.elem(5, 9)), S.elem(16, 10));
  seed_rim_rows(S, o, shared, nII, nIII, nIV);

  std::array<int, 24> n{};
  for (int c = 1; c <= 23; ++c) n[c] = s.n(c);
  const std::string bad = check_requirements(n, shared);
  if (!bad.empty()) throw Error("internal: the automatic seeding broke " + bad);
  return s;
}

} // namespace gearquad
