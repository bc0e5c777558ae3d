#include "gearquad/pipeline.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/argyris.h"
#include "gearquad/error.h"
#include "gearquad/hertz.h"
#include "gearquad/pair_analysis.h"
#include "detail/side_work.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

namespace gearquad {

double contact_element_size(double half_width, double curvature1, double curvature2, int contact_elements) {
  if (!(half_width > 0) || contact_elements <= 0)
    throw Error("contact_element_size: give a positive Hertz half-width and contact_elements (got " +
                std::to_string(half_width) + " mm, " + std::to_string(contact_elements) + ")");
  const double k = curvature1 + curvature2, k_max = std::max(std::abs(curvature1), std::abs(curvature2));
  if (!(k > 0))
    throw Error("contact_element_size: conforming flanks (curvatures " + std::to_string(curvature1) + " and " +
                std::to_string(curvature2) + " 1/mm, sum <= 0) have no Hertz width");
  // Straight element faces on a flank of radius R miss it by up to h^2 / (8 R); against the
  // contact's own gap x^2 / (2 R_eff) that ripples the pressure by about pi R_eff / (4 n R) of p0
  // (n = 2 b / h). Equal convex flanks (R_eff / R = 1/2) are the reference: n is scaled by
  // (R_eff / min|R|) / (1/2) where the flanks are more tightly curved than that.
  const double ratio = k_max / k; // R_eff / min |R|
  const double factor = std::max(1.0, ratio / 0.5);
  return 2 * half_width / contact_elements / factor;
}

double flank_node_spacing(const Mesh& mesh, int tooth, double t) {
  const Gear_maps M = gear_maps(mesh, "flank_node_spacing");
  std::vector<std::pair<double, Vec2>> nodes;
  for (Vertex_index v : mesh.vertices()) {
    const Boundary_param b = M.boundary[v];
    if (b.curve == static_cast<int>(Boundary_curve::right_profile) && b.tooth == tooth)
      nodes.push_back({b.t, {mesh.point(v).x(), mesh.point(v).y()}});
  }
  std::sort(nodes.begin(), nodes.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (nodes.size() < 2) return 0.0;
  for (std::size_t i = 1; i < nodes.size(); ++i)
    if (t <= nodes[i].first) return norm(nodes[i].second - nodes[i - 1].second);
  return norm(nodes.back().second - nodes[nodes.size() - 2].second);
}

namespace {

// The automatic circle's radius in Hertz half-widths at the whole load T / lever1 on the pair:
// no share of it is wider than that b (b grows as the square root of the load), so the widest
// possible contact lies inside the circle, and so does the depth of the shear maximum under it
// (0.78 b); the other half b keeps the transition to the coarser levels, which lies outside the
// circle, away from the contact edge. (3 b before: three times the elements for the same
// pressures, README "Contact resolved automatically".)
constexpr double contact_radius_factor = 1.5;

// Whether gear 2's flank spacing at `level` is more than sqrt(2) times gear 1's, i.e. a finer
// gear 2 level is nearer gear 1's spacing in ratio (compared squared).
bool master_too_coarse(const std::array<double, 2>& base_size, const std::array<int, 2>& level) {
  if (!(base_size[0] > 0.0 && base_size[1] > 0.0)) return false; // a flank without nodes there: nothing to match
  const double h1 = base_size[0] / std::ldexp(1.0, level[0]), h2 = base_size[1] / std::ldexp(1.0, level[1]);
  return h2 * h2 > 2 * h1 * h1;
}

// The automatic contact refinement at one contact (Model_options::contact_elements): Hertz's
// half-width from the torque's normal load T / lever1 shared equally by the pairs in contact
// (for the element size) and from the whole load (for the radius, contact_radius_factor b),
// target flank element size h = contact_element_size (2 b / contact_elements, smaller on
// tightly curved flanks), and per gear the level ceil(log2(h_base / h)) from the base mesh's
// flank spacing h_base at the contact (at most 10).
struct Contact_refinement {
  int tooth1 = 0, tooth2 = 0;
  std::array<Vec2, 2> local;          // the contact point in each gear's frame
  double half_width_shared = 0, half_width_whole = 0, target_size = 0, radius = 0;
  std::array<double, 2> base_size{};  // flank spacing of each base mesh at the contact, mm
  std::array<int, 2> level{};
  bool capped = false;                // the level was limited to 10
};

std::vector<Contact_refinement> contact_refinement(const Job& job, const std::array<Base_mesh, 2>& base,
                                                   const Pair_analysis& pair, const Model_options& o) {
  std::vector<Contact_refinement> out;
  if (o.contact_elements <= 0 || pair.contacts.empty()) return out;
  const Elastic_material mat{job.youngs_modulus, job.poisson_ratio};
  const double e_star = contact_modulus(mat, mat);
  const double facewidth = job.gears[0].facewidth, torque = job.torque * 1000.0;
  const int max_level = std::min(10, job.refinement.max_level);
  const double n_contacts = static_cast<double>(pair.contacts.size());
  for (const Pair_contact& pc : pair.contacts) {
    Contact_refinement cr;
    cr.tooth1 = pc.point.tooth1;
    cr.tooth2 = pc.point.tooth2;
    cr.local = {pc.point.local1, pc.point.local2};
    const double whole = torque / pc.lever1; // the whole normal load on this pair
    try {
      // Size from the load shared equally among the pairs in contact; radius from the whole load.
      cr.half_width_shared = hertz_line_contact(whole / n_contacts / facewidth, pc.curvature1, pc.curvature2, e_star).half_width;
      cr.half_width_whole = hertz_line_contact(whole / facewidth, pc.curvature1, pc.curvature2, e_star).half_width;
    } catch (const Error&) {
      continue; // conforming or edge contact: no Hertz width to resolve
    }
    cr.target_size = contact_element_size(cr.half_width_shared, pc.curvature1, pc.curvature2, o.contact_elements);
    cr.radius = job.model.contact_radius > 0 ? job.model.contact_radius
                                              : std::max(contact_radius_factor * cr.half_width_whole, 4.0 * cr.target_size);
    for (int g = 0; g < 2; ++g) {
      const int tooth = g == 0 ? cr.tooth1 : cr.tooth2;
      cr.base_size[g] = flank_node_spacing(base[g].mesh, tooth, g == 0 ? pc.point.t1 : pc.point.t2);
      int level = job.model.contact_level;
      if (level <= 0)
        level = cr.base_size[g] > cr.target_size ? static_cast<int>(std::ceil(std::log2(cr.base_size[g] / cr.target_size))) : 0;
      if (level > max_level) {
        cr.capped = true;
        level = max_level;
      }
      cr.level[g] = level;
    }
    // Gear 2 carries the master surface, whose straight faces set the pressure error (issue 10's
    // measurements): its level is raised to the one whose spacing is nearest gear 1's (in ratio,
    // i.e. no coarser than sqrt(2) times it) when its own is coarser. Not beyond: a master just
    // under half the slave's spacing (large_module, undercut_pinion: ratios 1.93 / 1.96) measured
    // +1.65 % / +0.80 % against Hertz where the nearest level gives +0.77 % / +0.28 %.
    auto coarser = [&] { return master_too_coarse(cr.base_size, cr.level); };
    if (job.model.contact_level <= 0)
      while (cr.level[1] < max_level && coarser()) ++cr.level[1];
    if (cr.level[1] == max_level && coarser()) cr.capped = true;
    out.push_back(cr);
  }
  return out;
}

} // namespace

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

namespace {

// Errors of a gear's stages name the gear (its parameters), once.
[[noreturn]] void rethrow_for(const Tooth& tooth, const Error& e) {
  const std::string what = e.what();
  if (what.find(tooth.description) != std::string::npos) throw;
  throw Error(what + " (" + tooth.description + ")");
}

// A stage of run_mesh, timed for Run_options::progress.
template <class F> auto stage(const Stage_progress& progress, const char* name, F&& f) {
  if (!progress) return f();
  progress(name, -1.0, "");
  const auto t0 = std::chrono::steady_clock::now();
  auto r = f();
  progress(name, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), "");
  return r;
}

void report(const Stage_progress& progress, const char* name, double seconds, const std::string& detail) {
  if (progress) progress(name, seconds, detail);
}

} // namespace

// Where the counts of an nseg fold a patch (one element across a curved patch at nseg 1), the
// next finer nseg, at most twice, with a warning; explicit divisions are the user's own.
constexpr int fold_retries = 2;

Base_mesh run_base_mesh(const Job& job, const Tooth& tooth, const Run_options& o) {
  Seeding_options seeding = job.seeding;
  if (o.nseg > 0) { seeding.nseg = o.nseg; seeding.explicit_divisions = false; }
  Section section;
  try {
    section = make_section(tooth, o.teeth > 0 ? o.teeth : job.section_teeth);
  } catch (const Error& e) {
    rethrow_for(tooth, e);
  }
  const int asked = seeding.nseg;
  std::string folded, fold; // the message and the fold (without its advice) at the nseg asked
  Base_mesh base;
  bool decomposed = false; // the decomposition does not depend on nseg: a retry re-seeds only
  double seconds_decomposition = 0;
  for (;;) {
    try {
      if (o.progress) o.progress("base mesh", -1.0, "");
      Gear_model& model = base;
      model = decomposed ? make_gear_model(section, std::move(base.decomposition), seeding, &base.report)
                         : make_gear_model(section, seeding, &base.report);
      if (!decomposed) seconds_decomposition = base.report.seconds_decomposition;
      base.report.seconds_decomposition = seconds_decomposition;
      decomposed = true;
      base.mesh = make_base_mesh(static_cast<const Gear_model&>(base), &base.report);
      const Base_mesh_report& br = base.report;
      report(o.progress, "base mesh", br.seconds_decomposition + br.seconds_seeding + br.seconds_meshing,
             std::to_string(br.elements) + " elements");
      if (seeding.nseg != asked) {
        base.report.warnings.push_back("nseg " + std::to_string(asked) + " folds the base mesh (" + fold + "); meshed at nseg " +
                                       std::to_string(seeding.nseg) + " instead");
      }
      return base;
    } catch (const Patch_fold_error& e) {
      if (seeding.nseg == asked) { folded = e.what(); fold = e.fold(); }
      if (seeding.explicit_divisions) rethrow_for(tooth, e);
      if (seeding.nseg == asked + fold_retries) throw Patch_fold_error(folded + "; nseg " + std::to_string(asked + 1) + " to " +
                                                                    std::to_string(seeding.nseg) + " fold too");
      ++seeding.nseg;
    } catch (const Error& e) {
      if (seeding.nseg == asked) rethrow_for(tooth, e);
      throw Patch_fold_error(folded + "; nseg " + std::to_string(seeding.nseg) + " fails too: " + e.what());
    }
  }
}

Mesh_run run_mesh(const Job& job, const Tooth& tooth, Base_mesh base, const std::optional<Contact_result>& contact,
                  const Run_options& o) {
  Mesh_run run;
  run.base = std::move(base);
  const Section& section = run.base.section;
  try {
    run.contact = contact;
    if (o.refine && job.refinement.enabled()) {
      const Area_context ctx = run.contact ? area_context(*run.contact, o.gear) : Area_context{};
      run.areas = resolve_areas(job.refinement.areas, section, ctx);
      Refinement_options ro;
      ro.areas = run.areas;
      ro.max_level = job.refinement.max_level;
      if (o.progress) o.progress("refinement", -1.0, "");
      run.refined = refine_locally(run.base, ro);
      report(o.progress, "refinement", run.refined->report.seconds, std::to_string(run.refined->mesh.number_of_faces()) + " elements");
    }
    if (o.smooth && job.smoothing_enabled) {
      if (o.progress) o.progress("smoothing", -1.0, "");
      run.smoothing = smooth_oddy(run.mesh(), section, job.smoothing);
      report(o.progress, "smoothing", run.smoothing->seconds, std::to_string(run.smoothing->sweeps_done) + " sweeps");
    }
    run.quality = stage(o.progress, "quality", [&] { return compute_quality(run.mesh()); });
  } catch (const Error& e) {
    rethrow_for(tooth, e);
  }
  return run;
}

Mesh_run run_mesh(const Job& job, const Tooth& tooth, const std::optional<Contact_result>& contact,
                  const Run_options& o) {
  return run_mesh(job, tooth, run_base_mesh(job, tooth, o), contact, o);
}

Mesh_run run_mesh(const Job& job_in, const Run_options& o) {
  // A left-driving pair is meshed in the frame the model stages use: its mirror image (job.h).
  const Job job = driving_frame_job(job_in);
  const Tooth tooth = make_tooth(job, o.gear);
  if (job.gears.size() < 2 || !(job.centre_distance > 0.0)) return run_mesh(job, tooth, std::nullopt, o);
  // The pair's contact (for the areas at Q) does not depend on the base mesh: found on a second
  // thread beside it (detail/side_work.h); its error, as before, comes first.
  std::optional<Contact_result> contact;
  detail::Side_work contact_work({}, [&](const Stage_progress&) {
    const Tooth other = make_tooth(job, o.gear == 1 ? 2 : 1);
    contact = o.gear == 1 ? job_contact(job, tooth, other) : job_contact(job, other, tooth);
  });
  Base_mesh base;
  try {
    base = run_base_mesh(job, tooth, o);
  } catch (...) {
    contact_work.join(); // the contact's error first, as when it ran before the base mesh
    throw;
  }
  contact_work.join();
  return run_mesh(job, tooth, std::move(base), contact, o);
}

namespace {

// The phases of make_pair_model(Job).

void check_pair_job(const Job& job, const Model_options& o) {
  if (job.gears.size() < 2 || !(job.centre_distance > 0.0))
    throw Error("the job '" + job.path + "' describes no pair: give [gear2] and [pair] centre_distance");
  if (!(job.torque > 0.0)) throw Error("job key 'pair.torque' must be positive (N m on gear 1)");
  if (!(job.youngs_modulus > 0.0) || !(job.poisson_ratio > -1.0 && job.poisson_ratio < 0.5))
    throw Error("job keys 'material.youngs_modulus' and 'material.poisson_ratio' must describe an elastic solid");
  if (o.method != "proposed" && o.method != "argyris") throw Error("method '" + o.method + "': use proposed or argyris");
}

// Each gear's stages with the model's options; `progress` prefixes the stage names "gear k: ".
Run_options gear_run_options(int gear, const Model_options& o, const Stage_progress& progress) {
  Run_options r;
  r.gear = gear;
  r.nseg = o.nseg;
  r.refine = o.refine;
  r.smooth = o.smooth;
  if (progress) {
    const std::string prefix = "gear " + std::to_string(gear) + ": ";
    r.progress = [progress, prefix](const std::string& s, double secs, const std::string& d) { progress(prefix + s, secs, d); };
  }
  return r;
}

// The pair at the model's position and every contact of the model: the pair analysis's touching
// pairs (the pair checks: interference, no contact, unreachable centre distance are errors with
// the range that works), then the flank pairs open within o.open_contact_gap, found once here
// (Pair_data::open_contacts_included) and refined as the touching ones.
struct Model_position {
  Pair_analysis pair;     ///< with the open contacts appended
  Contact_result contact; ///< the contacts of the deck
};

Model_position analyse_model_position(const Job& job, const std::array<Tooth, 2>& teeth, const Stage_progress& progress) {
  Pair_analysis_options po;
  po.at_pitch_point = job.refinement.at_pitch_point;
  po.rotation1 = job.refinement.rotation_deg * pi / 180.0;
  Model_position m;
  m.pair = stage(progress, "pair analysis", [&] { return analyse_pair(teeth[0], teeth[1], job.centre_distance, po); });
  m.contact = Contact_result{m.pair.rotation1, m.pair.rotation2, {}};
  for (const Pair_contact& pc : m.pair.contacts) m.contact.contacts.push_back(pc.point);
  if (m.contact.contacts.empty()) throw Error("the tooth contact analysis found no contact at this position");
  return m;
}

// The touching pairs in the sections' own indices (contacts_in_sections), before anything is
// meshed for them; the error says where tooth 0 meshes.
void contacts_in_sections(Model_position& m, const std::array<Base_mesh, 2>& base) {
  try {
    m.contact = contacts_in_sections(base[0].section, base[1].section, m.contact);
  } catch (const Error& e) {
    bool tooth0 = false; // tooth 0's own pair touches too: only more teeth hold the load path
    for (const Contact_point& p : m.contact.contacts) tooth0 = tooth0 || (p.tooth1 == 0 && p.tooth2 == 0);
    if (tooth0) throw;
    const Side_analysis& d = m.pair.side[drive_side];
    char range[160];
    std::snprintf(range, sizeof range, ", or a position where tooth 0 meshes ([refinement] rotation, gear-1 rotations from %.6g to %.6g deg)",
                  d.contact_start_rotation1 * 180.0 / pi, d.contact_end_rotation1 * 180.0 / pi);
    throw Error(e.what() + std::string(range));
  }
  for (std::size_t i = 0; i < m.pair.contacts.size(); ++i) m.pair.contacts[i].point = m.contact.contacts[i];
}

void add_open_contacts(Model_position& m, const std::array<Base_mesh, 2>& base, double centre_distance, const Model_options& o) {
  for (const Pair_contact& pc : open_flank_contacts(base[0].section, base[1].section, centre_distance, m.contact, o.open_contact_gap)) {
    m.pair.contacts.push_back(pc);
    m.contact.contacts.push_back(pc.point);
  }
}

// The model's own contact refinement on top of the job's areas, per gear: the job's circle at Q
// when [model] gives both contact_level and contact_radius, else the automatic one at every
// contact (a warning in `warnings` where it needs more than 10 levels).
std::array<Job, 2> model_contact_jobs(const Job& job, const std::array<Base_mesh, 2>& base, const Pair_analysis& pair,
                                      const Model_options& o, std::vector<std::string>& warnings) {
  std::array<Job, 2> mj{job, job};
  if (job.model.contact_level > 0 && job.model.contact_radius > 0) {
    Area_spec a;
    a.name = "model_contact";
    a.base = Area_spec::Base::contact;
    a.radius = job.model.contact_radius;
    a.level = job.model.contact_level;
    for (Job& j : mj) j.refinement.areas.push_back(a);
    return mj;
  }
  if (!o.refine || o.method != "proposed") return mj;
  for (const Contact_refinement& cr : contact_refinement(job, base, pair, o)) {
    for (int g = 0; g < 2; ++g) {
      if (cr.level[g] <= 0) continue;
      Area_spec a;
      a.name = "model_contact_t" + std::to_string(cr.tooth1) + "_" + std::to_string(cr.tooth2);
      a.base = Area_spec::Base::point;
      a.centre = cr.local[g];
      a.radius = cr.radius;
      a.level = cr.level[g];
      mj[g].refinement.areas.push_back(a);
    }
    if (cr.capped)
      warnings.push_back("the contact of teeth " + std::to_string(cr.tooth1) + "/" + std::to_string(cr.tooth2) +
                         " needs more than 10 levels for " + std::to_string(o.contact_elements) +
                         " elements across it; refined by 10 (a finer [mesh] nseg resolves it)");
  }
  return mj;
}

// One gear of the model from its run: the shape floor of `gearquad mesh` (with the stage that
// broke it), the model's contact areas kept, the mesh (or an Argyris mesh of about as many elements).
Pair_gear model_gear(Mesh_run& run, int gear, const Model_options& o, std::vector<Refinement_area>& contact_areas) {
  if (o.method == "proposed") {
    const Shape_floor shape = check_shape_floor(run.mesh());
    if (shape.below) {
      const bool base_ok = run.refined && check_shape_floor(run.base.mesh).below == 0;
      throw Error("gear " + std::to_string(gear) + " of the model: " + shape.problem + "; " +
                  (base_ok ? "the base mesh is above the floor and the refinement or smoothing made it "
                             "(a smaller [model] contact_elements, or --no-smooth, may mesh it)"
                           : "the base mesh's counts make it: try another mesh.nseg, leave out mesh.counts_per_nseg, or give mesh.divisions"));
    }
  }
  for (const Refinement_area& a : run.areas)
    if (a.name.rfind("model_contact", 0) == 0) contact_areas.push_back(a);
  Pair_gear pg;
  pg.section = run.base.section;
  if (o.method == "argyris") {
    Argyris_options ao;
    ao.elements_per_tooth = std::max<std::size_t>(8, run.mesh().number_of_faces() / run.base.section.size());
    pg.mesh = argyris_mesh(run.base.section, ao);
  } else {
    pg.mesh = std::move(run.mesh());
  }
  return pg;
}

} // namespace

Pair_data job_pair_data(const Job& job) {
  Pair_data data;
  data.centre_distance = job.centre_distance;
  data.torque = job.torque * 1000.0;
  data.youngs_modulus = job.youngs_modulus;
  data.poisson_ratio = job.poisson_ratio;
  data.facewidth = job.gears[0].facewidth;
  return data;
}

Fe_model make_pair_model(const Job& job_in, const Model_options& o, const Stage_progress& progress) {
  // A left-driving job is modelled as its mirror image driven clockwise (job.h); idempotent.
  const Job job = driving_frame_job(job_in);
  check_pair_job(job, o);
  // Gear 2's tooth beside gear 1's; gear 1's error first, as one after the other.
  std::array<Tooth, 2> teeth;
  {
    detail::Side_work tooth2({}, [&](const Stage_progress&) { teeth[1] = make_tooth(job, 2); });
    teeth[0] = make_tooth(job, 1);
    tooth2.join();
  }
  // Both base meshes once: the contact refinement measures them, run_mesh goes on from them.
  // They do not depend on the pair analysis: made beside it (detail/side_work.h).
  std::array<Base_mesh, 2> base;
  detail::Side_work bases(progress, [&](const Stage_progress& p) {
    for (int g = 0; g < 2; ++g) base[g] = run_base_mesh(job, teeth[g], gear_run_options(g + 1, o, p));
  });
  Model_position pos = analyse_model_position(job, teeth, progress);
  bases.join();
  contacts_in_sections(pos, base);
  add_open_contacts(pos, base, job.centre_distance, o);
  Pair_analysis pair_out = pos.pair;
  for (int g = 0; g < 2; ++g)
    for (const std::string& w : base[g].report.warnings) pair_out.warnings.push_back("gear " + std::to_string(g + 1) + ": " + w);
  const std::array<Job, 2> mj = model_contact_jobs(job, base, pos.pair, o, pair_out.warnings);
  // Gear 2 beside gear 1; its errors and reports come after gear 1's, as one after the other.
  const std::optional<Contact_result> contact = pos.contact;
  std::array<Mesh_run, 2> runs;
  detail::Side_work gear2(progress, [&](const Stage_progress& p) {
    runs[1] = run_mesh(mj[1], teeth[1], std::move(base[1]), contact, gear_run_options(2, o, p));
  });
  runs[0] = run_mesh(mj[0], teeth[0], std::move(base[0]), contact, gear_run_options(1, o, progress));
  std::array<Pair_gear, 2> gears;
  std::array<std::vector<Refinement_area>, 2> contact_areas;
  gears[0] = model_gear(runs[0], 1, o, contact_areas[0]);
  gear2.join();
  gears[1] = model_gear(runs[1], 2, o, contact_areas[1]);
  Pair_data data = job_pair_data(job);
  data.open_contacts_included = true; // add_open_contacts
  Fe_model m = make_pair_model(std::move(gears[0]), std::move(gears[1]), *contact, data, o);
  m.pair = pair_out;
  m.contact_areas = std::move(contact_areas);
  return m;
}

} // namespace gearquad
