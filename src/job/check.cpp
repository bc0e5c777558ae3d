// check_job (job.h): the checks of a job's values, for jobs read from files and built in code.
#include "detail/job_values.h"

namespace gearquad {
using namespace detail;

void check_job(const Job& job) {
  for (std::size_t k = 0; k < job.gears.size(); ++k) {
    const Gear_spec& g = job.gears[k];
    const std::string w = "gear" + std::to_string(k + 1) + ".";
    check_number(g.facewidth, w + "facewidth", positive(max_length, "mm"));
    if (g.from_points) {
      check_int(g.profile.teeth, w + "teeth", 1, max_teeth);
      check_number(g.profile.rim_inner_radius, w + "rim_inner_radius", at_least_zero(max_length, "mm"), "0 picks the default");
      continue;
    }
    const Rack_gear_params& r = g.rack;
    check_number(r.module, w + "module", positive(1e4, "mm"));
    check_int(r.teeth, w + "teeth", 1, max_teeth);
    for (int f = 0; f < 2; ++f) {
      const std::string i = "[" + std::to_string(f) + "]";
      check_number(r.flank[f].pressure_angle_deg, w + "pressure_angle" + i, {0.0, 90.0, true, true, "deg"});
      check_number(r.flank[f].fillet_radius_coef, w + "fillet_radius_coef" + i, at_least_zero(100.0, "x module"));
    }
    check_number(r.addendum_coef, w + "addendum_coef", positive(100.0, "x module"));
    check_number(r.dedendum_coef, w + "dedendum_coef", positive(100.0, "x module"));
    check_number(r.profile_shift, w + "profile_shift", symmetric(100.0, "x module"));
    check_number(r.thinning, w + "thinning", at_least_zero(max_length, "mm"));
    check_number(r.rim_inner_radius, w + "rim_inner_radius", at_least_zero(max_length, "mm"), "0 picks the default");
    check_number(r.min_rim_thickness_coef, w + "min_rim_thickness_coef", at_least_zero(100.0, "x module"));
  }
  check_int(job.section_teeth, "section.teeth", 1, max_teeth);
  check_number(job.centre_distance, "pair.centre_distance", at_least_zero(max_length, "mm"), "0 when there is no pair");
  check_number(job.torque, "pair.torque", symmetric(1e9, "N m"));
  if (job.driving_flanks != left_flank && job.driving_flanks != right_flank) // a Job built in code
    throw Error("job key 'pair.driving_flanks' = " + std::to_string(static_cast<int>(job.driving_flanks)) +
                ": use right_flank or left_flank (\"right\" or \"left\" in the job file)");
  check_number(job.youngs_modulus, "material.youngs_modulus", positive(1e7, "MPa"));
  check_number(job.poisson_ratio, "material.poisson_ratio", {-1.0, 0.5, true, true, ""}, "plane strain needs -1 < nu < 0.5");
  const Seeding_options& so = job.seeding;
  if (so.explicit_divisions) {
    for (int c = 1; c <= 23; ++c) {
      const std::string name = "mesh.divisions.n" + std::to_string(c);
      check_int(so.divisions[c].n, name, 1, max_count, "a curve needs at least 1 division");
      if (so.divisions[c].distribution == Distribution::geometric)
        check_number(so.divisions[c].ratio, name + ".ratio", {1e-6, 1e6, false, false, ""});
    }
  } else {
    check_int(so.nseg, "mesh.nseg", 1, max_count);
    const auto& k = so.counts_per_nseg;
    for (auto [key, n] : {std::pair<const char*, int>{"II", k.II}, {"III", k.III}, {"IV", k.IV}, {"V", k.V}})
      check_int(n, std::string("mesh.counts_per_nseg.") + key, 0, max_count, "0 for the progression's count");
  }
  const Refinement_spec& rs = job.refinement;
  check_number(rs.rotation_deg, "refinement.rotation", symmetric(360.0, "deg"));
  check_int(rs.max_level, "refinement.max_level", 0, 19);
  for (std::size_t i = 0; i < rs.areas.size(); ++i) {
    const Area_spec& a = rs.areas[i];
    const std::string w = "refinement.area[" + std::to_string(i) + "].";
    check_number(a.offset, w + "offset", symmetric(max_length, "mm"));
    if (a.base != Area_spec::Base::polygon) check_number(a.radius, w + "radius", positive(max_length, "mm"));
    check_int(a.level, w + "level", 0, max_area_level, level_why);
    check_number(a.t, w + "t", {0.0, 1.0, false, false, ""}, "t runs from 0 to 1 along the curve");
    check_int(a.tooth, w + "tooth", -max_teeth, max_teeth);
    check_number(a.centre.x, w + "centre[0]", symmetric(max_length, "mm"));
    check_number(a.centre.y, w + "centre[1]", symmetric(max_length, "mm"));
    if (a.polygon.size() > max_polygon_points)
      throw Error("job key '" + w + "polygon' has " + std::to_string(a.polygon.size()) + " points, more than " +
                  std::to_string(max_polygon_points) + "; give fewer points");
    for (std::size_t j = 0; j < a.polygon.size(); ++j) {
      check_number(a.polygon[j].x, w + "polygon[" + std::to_string(j) + "][0]", symmetric(max_length, "mm"));
      check_number(a.polygon[j].y, w + "polygon[" + std::to_string(j) + "][1]", symmetric(max_length, "mm"));
    }
  }
  check_int(job.smoothing.sweeps, "smoothing.sweeps", 0, max_sweeps, "each sweep moves every free node once; the paper uses 10");
  check_number(job.smoothing.tolerance, "smoothing.tolerance", at_least_zero(1.0, ""), "a fraction of the element size");
  check_int(job.smoothing.global_steps, "smoothing.global_steps", 0, max_sweeps, "L-BFGS steps after the sweeps; 0 turns the global phase off");
  check_number(job.smoothing.global_tolerance, "smoothing.global_tolerance", at_least_zero(1.0, ""), "a fraction of the objective over ten steps");
  if (!(job.smoothing.relaxation == 0.0 || (job.smoothing.relaxation >= 1.0 && job.smoothing.relaxation < 2.0)))
    throw Error("job key 'smoothing.relaxation' = " + show(job.smoothing.relaxation) +
                ": use 0 (automatic: 1.7 with power >= 2, 1 with power 1) or a value within [1, 2)");
  const Model_spec& m = job.model;
  check_number(m.penalty, "model.penalty", positive(1e15, "MPa/mm"));
  check_number(m.overlap, "model.overlap", at_least_zero(1.0, "mm"));
  check_number(m.friction, "model.friction", at_least_zero(10.0, ""));
  check_number(m.contact_radius, "model.contact_radius", at_least_zero(max_length, "mm"));
  check_int(m.contact_level, "model.contact_level", 0, max_area_level, level_why);
  check_int(m.contact_elements, "model.contact_elements", 0, 100, "elements across the contact width; 0 turns it off");
}


} // namespace gearquad
