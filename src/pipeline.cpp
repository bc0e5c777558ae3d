#include "gearquad/pipeline.h"
#include "gearquad/argyris.h"
#include "gearquad/error.h"
#include "gearquad/pair_analysis.h"

#include <algorithm>

namespace gearquad {


std::optional<Contact_result> job_contact(const Job& job, const Tooth& g1, const Tooth& g2) {
  if (job.gears.size() < 2 || !(job.centre_distance > 0.0)) return std::nullopt;
  const double rot = job.refinement.at_pitch_point ? rotation_at_pitch_point(g1, g2, job.centre_distance)
                                                   : job.refinement.rotation_deg * pi / 180.0;
  return tooth_contact_analysis(g1, g2, job.centre_distance, rot);
}

std::optional<Contact_result> job_contact(const Job& job) {
  if (job.gears.size() < 2 || !(job.centre_distance > 0.0)) return std::nullopt;
  return job_contact(job, make_tooth(job, 1), make_tooth(job, 2));
}

Mesh_run run_mesh(const Job& job, const Tooth& tooth, const std::optional<Contact_result>& contact,
                  const Run_options& o) {
  const Section section = make_section(tooth, o.teeth > 0 ? o.teeth : job.section_teeth);
  Seeding_options seeding = job.seeding;
  if (o.nseg > 0) { seeding.nseg = o.nseg; seeding.explicit_divisions = false; }
  Mesh_run run;
  try {
    run.base = make_base_mesh(section, seeding);
    run.contact = contact;
    if (o.refine && job.refinement.enabled()) {
      const Area_context ctx = run.contact ? area_context(*run.contact, o.gear) : Area_context{};
      run.areas = resolve_areas(job.refinement.areas, section, ctx);
      Refinement_options ro;
      ro.areas = run.areas;
      ro.max_level = job.refinement.max_level;
      run.refined = refine_locally(run.base, ro);
    }
    if (o.smooth && job.smoothing_enabled) run.smoothing = smooth_oddy(run.mesh(), section, job.smoothing);
    run.quality = compute_quality(run.mesh());
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.find(tooth.description) != std::string::npos) throw;
    throw Error(what + " (" + tooth.description + ")");
  }
  return run;
}

Mesh_run run_mesh(const Job& job, const Run_options& o) {
  const Tooth tooth = make_tooth(job, o.gear);
  std::optional<Contact_result> contact;
  if (job.gears.size() >= 2 && job.centre_distance > 0.0) {
    const Tooth other = make_tooth(job, o.gear == 1 ? 2 : 1);
    contact = o.gear == 1 ? job_contact(job, tooth, other) : job_contact(job, other, tooth);
  }
  return run_mesh(job, tooth, contact, o);
}

Fe_model make_pair_model(const Job& job, const Model_options& o) {
  if (job.gears.size() < 2 || !(job.centre_distance > 0.0))
    throw Error("the job '" + job.path + "' describes no pair: give [gear2] and [pair] centre_distance");
  if (!(job.torque > 0.0)) throw Error("job key 'pair.torque' must be positive (N m on gear 1)");
  if (!(job.youngs_modulus > 0.0) || !(job.poisson_ratio > -1.0 && job.poisson_ratio < 0.5))
    throw Error("job keys 'material.youngs_modulus' and 'material.poisson_ratio' must describe an elastic solid");
  if (o.method != "proposed" && o.method != "argyris") throw Error("method '" + o.method + "': use proposed or argyris");
  const std::array<Tooth, 2> teeth{make_tooth(job, 1), make_tooth(job, 2)};
  // The pair checks first (interference, no contact, unreachable centre distance are errors with
  // the range that works); their contact analysis is the model's.
  Pair_analysis_options po;
  po.at_pitch_point = job.refinement.at_pitch_point;
  po.rotation1 = job.refinement.rotation_deg * pi / 180.0;
  const Pair_analysis pair = analyse_pair(teeth[0], teeth[1], job.centre_distance, po);
  std::optional<Contact_result> contact = Contact_result{pair.rotation1, pair.rotation2, {}};
  for (const Pair_contact& pc : pair.contacts) contact->contacts.push_back(pc.point);
  if (contact->contacts.empty()) throw Error("the tooth contact analysis found no contact at this position");
  // The model's own contact refinement goes on top of the job's areas.
  Job mj = job;
  if (job.model.contact_level > 0 && job.model.contact_radius > 0) {
    Area_spec a;
    a.name = "model_contact";
    a.base = Area_spec::Base::contact;
    a.radius = job.model.contact_radius;
    a.level = job.model.contact_level;
    mj.refinement.areas.push_back(a);
  }
  std::array<Pair_gear, 2> gears;
  for (int g = 0; g < 2; ++g) {
    Run_options ro;
    ro.gear = g + 1;
    ro.nseg = o.nseg;
    ro.refine = o.refine;
    ro.smooth = o.smooth;
    Mesh_run run = run_mesh(mj, teeth[g], contact, ro);
    gears[g].section = run.base.section;
    if (o.method == "argyris") {
      Argyris_options ao;
      ao.elements_per_tooth = std::max<std::size_t>(8, run.mesh().number_of_faces() / run.base.section.size());
      gears[g].mesh = argyris_mesh(run.base.section, ao);
    } else {
      gears[g].mesh = std::move(run.mesh());
    }
  }
  Pair_data data;
  data.centre_distance = job.centre_distance;
  data.torque = job.torque * 1000.0;
  data.youngs_modulus = job.youngs_modulus;
  data.poisson_ratio = job.poisson_ratio;
  data.facewidth = job.gears[0].facewidth;
  Fe_model m = make_pair_model(std::move(gears[0]), std::move(gears[1]), *contact, data, o);
  m.pair = pair;
  return m;
}

} // namespace gearquad
