// The mirror image of a job (job.h): a pair driven through its left flanks is run as its mirror
// image driven through the right flanks, so every later stage has one sense of rotation.
#include "gearquad/job.h"
#include "gearquad/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace gearquad {
namespace {

Vec2 mirror(const Vec2& p) { return {-p.x, p.y}; }

// Curve names under x -> -x, and whether the parameter runs the other way: the boundary's curves
// (geometry.h) run tip to root / profile to rim on both sides, the top land and the bottom rim
// left to right.
std::pair<std::string, bool> mirrored_curve(const std::string& name) {
  static const std::pair<const char*, const char*> swap[] = {
      {"left_fillet", "right_fillet"}, {"left_profile", "right_profile"}, {"left_rim_side", "right_rim_side"}};
  for (const auto& [a, b] : swap) {
    if (name == a) return {b, false};
    if (name == b) return {a, false};
  }
  if (name == "top_land" || name == "bottom_rim") return {name, true};
  // An unknown name stays as it is: resolve_areas names it with the list of curves.
  return {name, false};
}

Area_spec mirrored_area(Area_spec a) {
  using B = Area_spec::Base;
  switch (a.base) {
  case B::contact: case B::tension_fillet: case B::compression_fillet:
    break; // at the contact and the loaded / other fillet: the mirror's roles are the same
  case B::curve_point: {
    const auto [name, reversed] = mirrored_curve(a.curve);
    a.curve = name;
    if (reversed) a.t = 1.0 - a.t;
    a.tooth = -a.tooth; // tooth k is tooth 0 turned by -k 2 pi / z: the mirror turns the other way
    break;
  }
  case B::point: a.centre = mirror(a.centre); break;
  case B::polygon:
    for (Vec2& p : a.polygon) p = mirror(p);
    std::reverse(a.polygon.begin(), a.polygon.end()); // keep its orientation
    break;
  }
  return a;
}

} // namespace

Profile_points mirrored_profile_points(const Profile_points& in) {
  Profile_points out;
  out.source = in.source;
  // left_fillet, left_profile, top_land, right_profile, right_fillet: index k takes 4 - k.
  for (int k = 0; k < 5; ++k) {
    Profile_points::Curve_points c = in.curves[4 - k];
    for (Vec2& p : c.points) p = mirror(p);
    if (k == 2) {
      std::reverse(c.points.begin(), c.points.end());
      std::reverse(c.line.begin(), c.line.end());
    }
    out.curves[k] = std::move(c);
  }
  return out;
}

Job mirror_job(const Job& job) {
  Job m = job;
  for (Gear_spec& g : m.gears) {
    if (g.from_points) g.mirror_points = !g.mirror_points;
    else std::swap(g.rack.flank[left_flank], g.rack.flank[right_flank]);
  }
  // The side-specific counts: IIa (c18) is the left side's, IIIa (c19) the right side's.
  std::swap(m.seeding.counts_per_nseg.II, m.seeding.counts_per_nseg.III);
  if (job.seeding.explicit_divisions)
    throw Error("[pair] driving_flanks = \"left\" with explicit mesh.divisions: the divisions are given per side of the "
                "decomposition (Fig. 3) and are not mirrored here; give the job of the mirrored pair with its divisions "
                "mirrored by hand, or use mesh.counts_per_nseg / the automatic counts");
  m.refinement.rotation_deg = -job.refinement.rotation_deg;
  for (Area_spec& a : m.refinement.areas) a = mirrored_area(a);
  m.driving_flanks = job.driving_flanks == left_flank ? right_flank : left_flank;
  m.mirrored = !job.mirrored;
  return m;
}

Job driving_frame_job(const Job& job) { return job.driving_flanks == left_flank ? mirror_job(job) : job; }

const char* driving_flanks_name(Flank f) { return f == left_flank ? "left" : "right"; }

Flank parse_driving_flanks(const std::string& value, const std::string& what) {
  if (value == "right") return right_flank;
  if (value == "left") return left_flank;
  throw Error(what + " = '" + value + "': use \"right\" (gear 1 drives through its right flanks, x > 0 of tooth 0 on +y: "
              "it turns clockwise) or \"left\" (through its left flanks: counter-clockwise)");
}

double driving_pressure_angle_deg(const Job& job, int gear) {
  if (gear < 1 || gear > static_cast<int>(job.gears.size()) || job.gears[gear - 1].from_points)
    return std::numeric_limits<double>::quiet_NaN();
  return job.gears[gear - 1].rack.flank[job.driving_flanks].pressure_angle_deg;
}

} // namespace gearquad
