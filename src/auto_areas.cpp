#include "gearquad/auto_areas.h"
#include "gearquad/error.h"

#include <algorithm>

namespace gearquad {

Area_context area_context(const Contact_result& c, int gear) {
  Area_context ctx;
  for (const auto& cp : c.contacts) {
    const int k = gear == 1 ? cp.tooth1 : cp.tooth2;
    ctx.contacts.push_back({k, gear == 1 ? cp.t1 : cp.t2});
    if (std::find(ctx.teeth_in_contact.begin(), ctx.teeth_in_contact.end(), k) == ctx.teeth_in_contact.end())
      ctx.teeth_in_contact.push_back(k);
  }
  return ctx;
}

std::vector<Refinement_area> resolve_areas(const std::vector<Area_spec>& specs, const Section& s, const Area_context& ctx) {
  std::vector<Refinement_area> out;
  const std::vector<int> teeth = ctx.teeth_in_contact.empty() ? std::vector<int>{0} : ctx.teeth_in_contact;
  auto circle_at = [&](const Area_spec& a, int k, Boundary_curve c, double t, const std::string& suffix) {
    const Vec2 p = s.curve(k, c).point(t);
    const Vec2 n = rotate(s.tooth.outward_normal(c, t), s.rotation(k));
    Refinement_area r;
    r.kind = Refinement_area::Kind::circle;
    r.centre = p + n * a.offset;
    r.radius = a.radius;
    r.level = a.level;
    r.name = a.name + suffix;
    out.push_back(r);
  };
  for (const auto& a : specs) {
    if (a.base != Area_spec::Base::polygon && !(a.radius > 0.0))
      throw Error("refinement area " + a.name + ": radius must be positive");
    switch (a.base) {
    case Area_spec::Base::contact:
      if (ctx.contacts.empty())
        throw Error("refinement area " + a.name + ": base Q needs the contact point; give [pair] with gear2 and centre_distance");
      for (const auto& [k, t] : ctx.contacts)
        if (const auto i = s.index_of(k)) circle_at(a, *i, Boundary_curve::right_profile, t, "@" + std::to_string(*i));
      break;
    case Area_spec::Base::tension_fillet:
    case Area_spec::Base::compression_fillet: {
      const Flank f = a.base == Area_spec::Base::tension_fillet ? right_flank : left_flank;
      const double t = iso6336_fillet_t(s.tooth, f);
      for (int k : teeth)
        if (const auto i = s.index_of(k))
          circle_at(a, *i, f == right_flank ? Boundary_curve::right_fillet : Boundary_curve::left_fillet, t, "@" + std::to_string(*i));
      break;
    }
    case Area_spec::Base::curve_point: {
      // On a whole gear tooth k and k + z are one tooth (a mirrored job's tooth -k included).
      const auto k = s.index_of(a.tooth);
      if (!k) throw Error("refinement area " + a.name + ": tooth " + std::to_string(a.tooth) + " is not in the section");
      if (!(a.t >= 0.0 && a.t <= 1.0)) throw Error("refinement area " + a.name + ": t must be within [0, 1]");
      circle_at(a, *k, boundary_curve_from_string(a.curve), a.t, "");
      break;
    }
    case Area_spec::Base::point: {
      Refinement_area r;
      r.centre = a.centre;
      r.radius = a.radius;
      r.level = a.level;
      r.name = a.name;
      out.push_back(r);
      break;
    }
    case Area_spec::Base::polygon: {
      Refinement_area r;
      r.kind = Refinement_area::Kind::polygon;
      r.polygon = a.polygon;
      r.level = a.level;
      r.name = a.name;
      out.push_back(r);
      break;
    }
    }
  }
  return out;
}

} // namespace gearquad
