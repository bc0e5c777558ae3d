// The automatic contact refinement's element size rule (contact_element_size, pipeline.h):
// unit level, no CalculiX.
#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/fe_model.h"
#include "gearquad/hertz.h"
#include "gearquad/pair_analysis.h"
#include "gearquad/job.h"
#include "gearquad/mesh.h"
#include "gearquad/pipeline.h"

#include <algorithm>
#include <cmath>
#include <vector>

using namespace gearquad;
using Catch::Matchers::WithinRel;

TEST_CASE("contact rule: a convex-concave contact gets more elements than an involute one of the same Hertz width", "[contact_rule]") {
  const double b = 0.11;
  // The paper's involute pair at the pitch point (equal convex flanks, R = 10.26 mm): the
  // reference, 2 b / n exactly.
  const double involute = contact_element_size(b, 1 / 10.26, 1 / 10.26, 12);
  CHECK_THAT(involute, WithinRel(2 * b / 12, 1e-12));
  // The cycloidal pair's contacts (data/pairs/cycloidal.toml): convex 6.01 mm on concave
  // -10.81 mm, and concave -7.89 mm under convex 4.34 mm.
  for (const auto& [k1, k2] : {std::pair{1 / 6.01, -1 / 10.81}, std::pair{-1 / 7.89, 1 / 4.34}}) {
    const double cycloidal = contact_element_size(b, k1, k2, 12);
    const double r_eff = 1 / (k1 + k2), r_min = 1 / std::max(std::abs(k1), std::abs(k2));
    CHECK(cycloidal < involute / 4); // R_eff / min|R| = 2.25 and 2.22: n scaled by 4.5 and 4.4
    CHECK_THAT(2 * b / cycloidal, WithinRel(12 * 2 * r_eff / r_min, 1e-12));
  }
  // A small involute pinion on a large wheel (small_pinion_z8: 2.87 / 53.75 mm) is between.
  const double pinion = contact_element_size(b, 1 / 2.87, 1 / 53.75, 12);
  CHECK(pinion < involute);
  CHECK(pinion > involute / 2);
  // Equal convex flanks have the smallest ratio (1/2) any convex pair can have: unequal ones
  // (20 / 30 mm: R_eff / min|R| = 0.6) get n scaled by 1.2; a flat flank against a convex one by 2.
  CHECK_THAT(contact_element_size(b, 1 / 20.0, 1 / 30.0, 12), WithinRel(2 * b / (12 * 1.2), 1e-12));
  CHECK_THAT(contact_element_size(b, 1 / 10.0, 0.0, 12), WithinRel(2 * b / 24, 1e-12));
}

TEST_CASE("contact rule: twice contact_elements halves the size at every contact (--verify is one level finer)", "[contact_rule]") {
  for (const auto& [k1, k2] : {std::pair{1 / 10.26, 1 / 10.26}, std::pair{1 / 6.01, -1 / 10.81}, std::pair{1 / 2.87, 1 / 53.75}})
    for (int n : {6, 12, 20})
      CHECK_THAT(contact_element_size(0.2, k1, k2, 2 * n), WithinRel(contact_element_size(0.2, k1, k2, n) / 2, 1e-12));
}

TEST_CASE("contact rule: conforming flanks, no width and no elements are errors that say so", "[contact_rule]") {
  CHECK_THROWS_WITH(contact_element_size(0.1, 1 / 10.0, -1 / 10.0, 12), Catch::Contains("conforming"));
  CHECK_THROWS_WITH(contact_element_size(0.1, 1 / 10.0, -1 / 5.0, 12), Catch::Contains("conforming"));
  CHECK_THROWS_WITH(contact_element_size(0.0, 1 / 10.0, 1 / 10.0, 12), Catch::Contains("half-width"));
  CHECK_THROWS_WITH(contact_element_size(0.1, 1 / 10.0, 1 / 10.0, 0), Catch::Contains("contact_elements"));
}

TEST_CASE("contact rule: at every contact both flanks hold n elements across the width and gear 2 (the master) is at the level nearest gear 1's spacing", "[contact_rule]") {
  // Pairs whose base meshes have different flank spacings at the contact. Before the master rule
  // testrig_shifted's gear 2 was a level coarser than gear 1 there (+2.4 % against Hertz); with
  // gear 2 raised until no coarser at all, large_module's and undercut_pinion's gear 2 (base
  // spacing 1.04 / 1.02 times gear 1's at the same level) went to half gear 1's spacing and
  // measured +1.65 % / +0.80 % against Hertz, +0.77 % / +0.28 % at the nearest level.
  const Elastic_material mat{210000.0, 0.3};
  for (const char* name : {"/pairs/testrig_shifted.toml", "/pairs/undercut_pinion.toml", "/pairs/small_pinion_z8.toml",
                           "/pairs/asymmetric_35_20.toml", "/pairs/large_module.toml", "/pairs/undercut_pinion_shifted.toml"}) {
    INFO(name);
    const Job job = read_job(std::string(GEARQUAD_DATA_DIR) + name);
    REQUIRE(job.youngs_modulus == mat.youngs_modulus);
    Model_options o;
    o.contact_elements = 12;
    const Fe_model m = make_pair_model(job, o);
    REQUIRE(m.pair);
    REQUIRE(!m.pair->contacts.empty());
    for (const Pair_contact& pc : m.pair->contacts) {
      const Contact_point& c = pc.point;
      const double h1 = flank_node_spacing(m.body[0].mesh, c.tooth1, c.t1);
      const double h2 = flank_node_spacing(m.body[1].mesh, c.tooth2, c.t2);
      REQUIRE(h1 > 0);
      REQUIRE(h2 > 0);
      // The rule's own target from the torque's normal load on this pair.
      const double w = job.torque * 1000.0 / pc.lever1 / m.pair->contacts.size() / job.gears[0].facewidth;
      const double b = hertz_line_contact(w, pc.curvature1, pc.curvature2, contact_modulus(mat, mat)).half_width;
      const double target = contact_element_size(b, pc.curvature1, pc.curvature2, o.contact_elements);
      // Spacings up to the flank's own grading within a refined circle (5 %).
      CHECK(h1 <= target * 1.05);
      CHECK(h2 <= target * 1.05);
      CHECK(h2 <= std::sqrt(2.0) * h1 * 1.05); // master no coarser than the nearest level
      // Not finer than the nearest level either, unless gear 2's own target needs it.
      CHECK((h2 * std::sqrt(2.0) * 1.05 >= h1 || 2 * h2 > target * 1.05));
    }
  }
}

TEST_CASE("contact rule: an open pair touching at a tip corner is refined like the others, gear 2 not to the level limit", "[contact_rule]") {
  // Position 5 of the 14-position cycle of asymmetric_35_20_cycle.toml (gear 1 at 6.2194 deg): the
  // flank pair 1/-1 is open by 8 um, gear 1's tip corner on gear 2's flank (t1 = 0). Gear 1's
  // corner node belongs to the top land, so no right-profile nodes bracketed t1 = 0: its spacing
  // read 0 and the master rule raised gear 2 to level 10 there (1.63 million elements, a 150 MB
  // deck CalculiX could not allocate). The end edge's spacing puts both gears at their own levels.
  Job job = read_job(std::string(GEARQUAD_DATA_DIR) + "/pairs/asymmetric_35_20_cycle.toml");
  job.refinement.at_pitch_point = false;
  job.refinement.rotation_deg = 6.219350884;
  Model_options o;
  o.contact_elements = job.model.contact_elements;
  o.open_contact_gap = 0.03;
  const Fe_model m = make_pair_model(job, o);
  bool open_corner = false;
  for (std::size_t i = 0; i < m.contact.contacts.size(); ++i)
    open_corner = open_corner || (m.contact_gap[i] > 1e-3 && m.contact.contacts[i].t1 < 1e-6);
  REQUIRE(open_corner); // the case this test is about is still there
  for (int b = 0; b < 2; ++b) {
    INFO("gear " << b + 1);
    REQUIRE(m.contact_areas[b].size() == m.contact.contacts.size()); // every pair refined, on both gears
    for (const Refinement_area& a : m.contact_areas[b]) CHECK(a.level <= 6);
  }
  CHECK(m.body[1].mesh.number_of_faces() < 3 * m.body[0].mesh.number_of_faces());
}

namespace {

// The parameter on the right profile at chord distance `d` from parameter t, towards the
// profile's end (+1) or start (-1); clamped to the flank's ends.
double along_flank(const Tooth& tooth, double t, double d, int sense) {
  const Curve& c = tooth.curve(Boundary_curve::right_profile);
  const double t_end = sense > 0 ? 1.0 : 0.0;
  const Vec2 p0 = c.point(t);
  if (norm(c.point(t_end) - p0) <= d) return t_end;
  double lo = t, hi = t_end; // distance grows from lo to hi
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (norm(c.point(mid) - p0) < d ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

} // namespace

TEST_CASE("contact rule: the automatic circle holds the widest possible contact in elements of the target size, with half a width to spare and no more", "[contact_rule]") {
  // The radius is 1.5 b at the whole load T / lever1 on the pair (no share of the load is wider);
  // 3 b before, which made the cycloidal pair 107,228 / 91,036 elements. Mesh level: on both
  // flanks the spacing at +-b (whole load) from the contact point is the target's.
  const Elastic_material mat{210000.0, 0.3};
  for (const char* name : {"/pairs/testrig_shifted.toml", "/pairs/small_pinion_z8.toml", "/pairs/large_module.toml",
                           "/pairs/cycloidal.toml", "/pairs/high_contact_ratio.toml"}) {
    INFO(name);
    const Job job = read_job(std::string(GEARQUAD_DATA_DIR) + name);
    Model_options o;
    const Fe_model m = make_pair_model(job, o);
    REQUIRE(m.pair);
    const std::size_t n = m.pair->contacts.size();
    for (int g = 0; g < 2; ++g) REQUIRE(m.contact_areas[g].size() == n);
    for (std::size_t i = 0; i < n; ++i) {
      const Pair_contact& pc = m.pair->contacts[i];
      const Contact_point& c = pc.point;
      INFO("contact " << c.tooth1 << "/" << c.tooth2);
      const double w = job.torque * 1000.0 / pc.lever1 / job.gears[0].facewidth;
      const double e_star = contact_modulus(mat, mat);
      const double b_whole = hertz_line_contact(w, pc.curvature1, pc.curvature2, e_star).half_width;
      const double b_shared = hertz_line_contact(w / n, pc.curvature1, pc.curvature2, e_star).half_width;
      const double target = contact_element_size(b_shared, pc.curvature1, pc.curvature2, o.contact_elements);
      for (int g = 0; g < 2; ++g) {
        const double r = m.contact_areas[g][i].radius;
        CHECK(r >= 1.5 * b_whole * (1 - 1e-9));
        CHECK(r <= std::max(1.5 * b_whole, 4 * target) * (1 + 1e-9));
        const Tooth& tooth = m.body[g].section.tooth;
        const int k = g == 0 ? c.tooth1 : c.tooth2;
        const double t = g == 0 ? c.t1 : c.t2;
        for (int sense : {-1, 1}) {
          const double te = along_flank(tooth, t, b_whole, sense);
          CHECK(flank_node_spacing(m.body[g].mesh, k, te) <= target * 1.05);
        }
      }
    }
  }
}

TEST_CASE("contact rule: the open flank pairs the Job overload found are not searched for again", "[contact_rule]") {
  // make_pair_model(Job) finds the open pairs once (for their refinement) and tells the mesh
  // overload so (Pair_data::open_contacts_included); without the flag that overload looks for them.
  Job job = read_job(std::string(GEARQUAD_DATA_DIR) + "/pairs/asymmetric_35_20_cycle.toml");
  job.refinement.at_pitch_point = false;
  job.refinement.rotation_deg = 6.219350884;
  Model_options o;
  o.refine = false;
  o.smooth = false;
  o.open_contact_gap = 0.03;
  const Fe_model full = make_pair_model(job, o);
  REQUIRE(full.contact.contacts.size() == 2); // one touching, one open pair
  const Job frame = driving_frame_job(job);
  const Contact_result touching = *job_contact(frame);
  REQUIRE(touching.contacts.size() == 1);
  Pair_data data = job_pair_data(frame);
  auto gear = [&](int g) {
    Run_options ro;
    ro.gear = g;
    ro.refine = false;
    ro.smooth = false;
    Mesh_run run = run_mesh(frame, ro);
    return Pair_gear{run.base.section, std::move(run.mesh())};
  };
  CHECK(make_pair_model(gear(1), gear(2), touching, data, o).contact.contacts.size() == 2);
  data.open_contacts_included = true;
  CHECK(make_pair_model(gear(1), gear(2), touching, data, o).contact.contacts.size() == 1);
}
