#include "gearquad/section.h"
#include "gearquad/error.h"

namespace gearquad {


double Section::rotation(int k) const { return -k * 2.0 * pi / tooth.teeth; }

Curve Section::curve(int k, Boundary_curve c) const {
  return k == 0 ? tooth.curve(c) : tooth.curve(c).rotated(rotation(k));
}

Vec2 Section::point(int k, int i) const { return k == 0 ? tooth.P[i] : rotate(tooth.P[i], rotation(k)); }

std::optional<int> Section::index_of(int k) const {
  if (full_gear) return ((k % tooth.teeth) + tooth.teeth) % tooth.teeth;
  if (indices.empty() || k < indices.front() || k > indices.back()) return std::nullopt;
  return k;
}

Section make_section(const Tooth& tooth, int n) {
  if (n < 1 || n > tooth.teeth)
    throw Error("section teeth = " + std::to_string(n) + ": use 1 to z = " + std::to_string(tooth.teeth));
  Section s;
  s.tooth = tooth;
  s.full_gear = n == tooth.teeth;
  const int first = s.full_gear ? 0 : -((n - 1) / 2);
  for (int i = 0; i < n; ++i) s.indices.push_back(first + i);
  return s;
}

} // namespace gearquad
