// End to end through the library: the example jobs as `gearquad mesh` runs them.
#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/pipeline.h"

using namespace gearquad;
using Catch::Matchers::WithinAbs;

TEST_CASE("pipeline: the paper's pair, refined at the pitch point (Table 3)", "[pipeline]") {
  const Job job = read_job(GEARQUAD_DATA_DIR "/paper_pair.toml");
  for (int gear : {1, 2}) {
    Run_options o;
    o.gear = gear;
    Mesh_run run = run_mesh(job, o);
    REQUIRE(run.contact);
    REQUIRE(run.contact->contacts.size() == 1);
    CHECK_THAT(run.contact->contacts[0].radius1, WithinAbs(30.0, 1e-9));
    REQUIRE(run.refined);
    CHECK(run.areas.size() == 6);
    const Validity v = check_mesh(run.mesh());
    CHECK(v.conformal);
    CHECK(v.inverted == 0);
    CHECK(v.hanging_nodes == 0);
    // Golden counts (README, "Outputs for the paper's example"); the paper: 1654 elements and
    // 1777 nodes per gear, which the issue asks to match within 10 %.
    CHECK(run.mesh().number_of_faces() == 1793);
    CHECK(run.mesh().number_of_vertices() == 1916);
    CHECK(std::abs(run.mesh().number_of_faces() / 1654.0 - 1.0) < 0.1);
    CHECK(std::abs(run.mesh().number_of_vertices() / 1777.0 - 1.0) < 0.1);
  }
  Run_options one;
  one.teeth = 1;
  Mesh_run r1 = run_mesh(job, one);
  // Fig. 11a: 136 elements, 165 nodes, with the paper's counts (n_II = 2 nseg, n_IV = 6 nseg, n_V = nseg).
  CHECK(r1.base.report.elements == 136);
  CHECK(r1.base.report.nodes == 165);
  REQUIRE(r1.refined);
  // The paper: 197 new elements and 250 new nodes from the templates (README explains ours).
  CHECK(r1.refined->report.new_elements_templates == 307);
  CHECK(r1.refined->report.new_nodes_templates == 239);
  // Without the counts, the scheme's own counts on this tooth (n_II 3, n_IV 9, n_V 2 since the
  // counts keep patches C/E and A/B near square, README "Mesh quality"; 76 and 102 before).
  Job own = job;
  own.seeding.counts_per_nseg = {};
  one.refine = false;
  const Mesh_run r0 = run_mesh(own, one);
  CHECK(r0.base.report.elements == 86);
  CHECK(r0.base.report.nodes == 110);
  CHECK_FALSE(r0.refined);
}

TEST_CASE("pipeline: asymmetric and undercut examples refine validly", "[pipeline]") {
  for (const char* name : {"/asymmetric.toml", "/undercut.toml"}) {
    const Job job = read_job(std::string(GEARQUAD_DATA_DIR) + name);
    Mesh_run run = run_mesh(job, {});
    REQUIRE(run.refined);
    CHECK_FALSE(run.contact);
    const Validity v = check_mesh(run.mesh());
    CHECK(v.conformal);
    CHECK(v.inverted == 0);
    CHECK(v.hanging_nodes == 0);
  }
}

TEST_CASE("pipeline: progress reports each stage as it starts and ends", "[pipeline]") {
  const Job job = read_job(GEARQUAD_DATA_DIR "/paper_pair.toml");
  std::vector<std::pair<std::string, double>> events;
  Run_options o;
  o.progress = [&](const std::string& stage, double secs, const std::string&) { events.push_back({stage, secs}); };
  const Mesh_run run = run_mesh(job, o);
  REQUIRE(run.refined);
  REQUIRE(run.smoothing);
  const std::vector<std::string> stages{"base mesh", "refinement", "smoothing", "quality"};
  REQUIRE(events.size() == 2 * stages.size());
  for (std::size_t i = 0; i < stages.size(); ++i) {
    CHECK(events[2 * i].first == stages[i]);
    CHECK(events[2 * i].second < 0.0); // started
    CHECK(events[2 * i + 1].first == stages[i]);
    CHECK(events[2 * i + 1].second >= 0.0); // done, with its time
  }
}

TEST_CASE("pipeline: run_mesh from a base mesh built first gives the same mesh", "[pipeline]") {
  const Job job = read_job(GEARQUAD_DATA_DIR "/paper_pair.toml");
  const Tooth tooth = make_tooth(job, 1);
  const auto contact = job_contact(job);
  Run_options o;
  const Mesh_run a = run_mesh(job, tooth, contact, o);
  Base_mesh base = run_base_mesh(job, tooth, o);
  CHECK(base.report.elements == a.base.report.elements);
  const Mesh_run b = run_mesh(job, tooth, std::move(base), contact, o);
  REQUIRE(a.mesh().number_of_faces() == b.mesh().number_of_faces());
  REQUIRE(a.mesh().number_of_vertices() == b.mesh().number_of_vertices());
  bool same = true;
  for (Vertex_index v : a.mesh().vertices()) same = same && a.mesh().point(v) == b.mesh().point(v);
  CHECK(same);
  CHECK(a.quality.oddy_max == b.quality.oddy_max);
}

TEST_CASE("pipeline: check_mesh from the measured quality equals the full check", "[pipeline]") {
  const Job job = read_job(GEARQUAD_DATA_DIR "/paper_pair.toml");
  Run_options o;
  o.refine = o.smooth = false;
  Mesh_run run = run_mesh(job, o);
  Mesh& m = run.mesh();
  for (int inverted : {0, 1}) {
    if (inverted) { // fold the elements around one interior node: move it far across a neighbour
      for (Vertex_index v : m.vertices()) {
        if (m.is_border(v)) continue;
        const Point_3 p = m.point(v);
        const Point_3 q = m.point(m.source(m.halfedge(v)));
        m.point(v) = Point_3(p.x() + 3 * (q.x() - p.x()), p.y() + 3 * (q.y() - p.y()), 0.0);
        break;
      }
    }
    const Quality_summary qs = compute_quality(m);
    const Validity full = check_mesh(m), fast = check_mesh(m, qs);
    CHECK((full.inverted > 0) == (inverted == 1));
    CHECK(fast.inverted == full.inverted);
    CHECK(fast.conformal == full.conformal);
    CHECK(fast.hanging_nodes == full.hanging_nodes);
    CHECK(fast.boundary_loops == full.boundary_loops);
    CHECK(fast.euler_characteristic == full.euler_characteristic);
    CHECK(fast.problem == full.problem);
  }
}

TEST_CASE("pipeline: a base mesh that folds at the nseg asked is made one nseg finer, with a warning", "[pipeline]") {
  // The small-pinion sweep's z 7 asymmetric pinion (seed 22): at nseg 1 every count is 1, and
  // patch E's one element turns right at Q11.
  Job job = read_job(GEARQUAD_DATA_DIR "/../test/robustness/patch_e_folds_nseg1_z7_sp22_d0_mesh2.toml");
  const Tooth tooth = make_tooth(job, 2);
  REQUIRE(job.seeding.nseg == 1);
  job.seeding.min_automatic_nseg = 1; // nseg 1 as asked (the scheme's default seeds it as 2: no fold)
  CHECK_THROWS_AS(make_base_mesh(make_section(tooth, job.section_teeth), job.seeding), Patch_fold_error);
  Run_options o;
  o.gear = 2;
  const Base_mesh base = run_base_mesh(job, tooth, o);
  CHECK(base.report.nseg == 2);
  REQUIRE(base.report.warnings.size() == 1);
  CHECK_THAT(base.report.warnings[0], Catch::Contains("nseg 1 folds the base mesh (patch E of tooth 0 folds") &&
                                          Catch::Contains("meshed at nseg 2 instead"));
  CHECK(check_mesh(base.mesh).inverted == 0);
  // The whole run (refined, as the sweep ran it) is valid, and a mesh that did not fold has no warning.
  const Mesh_run run = run_mesh(job, tooth, job_contact(job), o);
  CHECK(run.base.report.nseg == 2);
  CHECK(check_mesh(run.mesh()).inverted == 0);
  o.nseg = 2;
  CHECK(run_base_mesh(job, tooth, o).report.warnings.empty());
}
