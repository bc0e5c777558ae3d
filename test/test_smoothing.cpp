#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/pipeline.h"
#include "gearquad/quality.h"
#include "gearquad/smoothing.h"

using namespace gearquad;
using Catch::Matchers::WithinAbs;

namespace {
// The paper's example (data/paper_pair.toml, gear 1), refined, not smoothed.
Mesh_run paper_example_unsmoothed(int teeth = 0) {
  Run_options o;
  o.smooth = false;
  o.teeth = teeth;
  return run_mesh(read_job(GEARQUAD_DATA_DIR "/paper_pair.toml"), o);
}
} // namespace

TEST_CASE("smoothing: the paper's refined example improves sweep by sweep, stays valid", "[smoothing]") {
  Mesh_run run = paper_example_unsmoothed();
  Mesh& m = run.mesh();
  std::vector<Point_3> before;
  for (Vertex_index v : m.vertices()) before.push_back(m.point(v));
  // The paper's settings (section 4): inner nodes only, the average f_O at the node, whose
  // average over the mesh then falls sweep by sweep (not so with power 2 or sliding nodes).
  Smoothing_options paper;
  paper.boundary = Boundary_motion::fixed;
  paper.power = 1;
  const Smoothing_report r = smooth_oddy(m, run.base.section, paper);
  REQUIRE(r.oddy_avg.size() == static_cast<std::size_t>(r.sweeps_done + 1));
  CHECK(r.sweeps_done == 10);
  for (std::size_t i = 1; i < r.oddy_avg.size(); ++i) CHECK(r.oddy_avg[i] <= r.oddy_avg[i - 1]);
  CHECK(r.oddy_avg.back() < 0.8 * r.oddy_avg.front());
  const Validity v = check_mesh(m);
  CHECK(v.inverted == 0);
  CHECK(min_scaled_jacobian(m) > 0.0);
  // Fixed boundary nodes are bit-identical.
  std::size_t i = 0;
  for (Vertex_index u : m.vertices()) {
    if (m.is_border(u, false)) {
      CHECK(m.point(u).x() == before[i].x());
      CHECK(m.point(u).y() == before[i].y());
    }
    ++i;
  }
}

TEST_CASE("smoothing: sliding boundary nodes stay on their curves", "[smoothing]") {
  Mesh_run run = paper_example_unsmoothed(1);
  Mesh& m = run.mesh();
  Smoothing_options so;
  so.boundary = Boundary_motion::slide;
  const double before = compute_quality(m).oddy_avg;
  std::vector<Point_3> at_start;
  for (Vertex_index u : m.vertices()) at_start.push_back(m.point(u));
  const Smoothing_report r = smooth_oddy(m, run.base.section, so);
  CHECK(r.sliding_nodes > 50);
  Gear_maps M = add_gear_maps(m);
  std::size_t moved = 0, border = 0, i = 0;
  for (Vertex_index u : m.vertices()) {
    const Point_3 p0 = at_start[i++];
    if (!m.is_border(u, false)) continue;
    ++border;
    const Boundary_param b = M.boundary[u];
    REQUIRE(b.curve >= 0);
    const Vec2 q = run.base.section.curve(b.tooth, static_cast<Boundary_curve>(b.curve)).point(b.t);
    CHECK(std::hypot(m.point(u).x() - q.x, m.point(u).y() - q.y) < 1e-9);
    if (std::hypot(m.point(u).x() - p0.x(), m.point(u).y() - p0.y()) > 1e-6) ++moved;
  }
  // The boundary nodes did slide (along their curves, checked above), not only stay.
  INFO("moved " << moved << " of " << border << " boundary nodes; sliding " << r.sliding_nodes);
  CHECK(moved > 0);
  CHECK(moved >= static_cast<std::size_t>(r.sliding_nodes) / 4);
  CHECK(check_mesh(m).inverted == 0);
  CHECK(compute_quality(m).oddy_avg < before);
}

TEST_CASE("smoothing: a mesh of squares is left unchanged", "[smoothing]") {
  Mesh m;
  add_gear_maps(m);
  const int n = 4;
  std::vector<Vertex_index> v;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) v.push_back(m.add_vertex(Point_3(i * 0.5, j * 0.5, 0)));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      m.add_face(v[a], v[a + 1], v[a + n + 2], v[a + n + 1]);
    }
  std::vector<Point_3> before;
  for (Vertex_index u : m.vertices()) before.push_back(m.point(u));
  const Section s = make_section(make_rack_tooth(gq_test::paper_gear()), 1); // unused with fixed boundaries
  smooth_oddy(m, s, {});
  std::size_t i = 0;
  for (Vertex_index u : m.vertices()) {
    CHECK(m.point(u) == before[i]);
    ++i;
  }
}

TEST_CASE("smoothing: works on base meshes of asymmetric and undercut teeth", "[smoothing]") {
  for (const auto& p : {gq_test::asymmetric_gear(), gq_test::undercut_gear()}) {
    Seeding_options so;
    so.nseg = 3;
    Base_mesh b = make_base_mesh(make_section(make_rack_tooth(p), 3), so);
    const Smoothing_report r = smooth_oddy(b.mesh, b.section, {});
    CHECK(r.oddy_avg.back() <= r.oddy_avg.front());
    CHECK(check_mesh(b.mesh).inverted == 0);
  }
}

TEST_CASE("smoothing: CGAL named parameters set the sweeps and pin constrained vertices", "[smoothing]") {
  const Mesh_run run = paper_example_unsmoothed();
  // number_of_iterations(3) is Smoothing_options{sweeps = 3}.
  Mesh a = run.mesh(), b = run.mesh();
  Smoothing_options so;
  so.sweeps = 3;
  const Smoothing_report ra = smooth_oddy(a, run.base.section, so);
  const Smoothing_report rb = smooth_oddy(b, run.base.section, CGAL::parameters::number_of_iterations(3));
  CHECK(rb.sweeps_done == ra.sweeps_done);
  CHECK(rb.sweeps_done <= 3);
  bool same = true;
  for (Vertex_index v : a.vertices()) same = same && a.point(v) == b.point(v);
  CHECK(same);
  // Pin every interior vertex of tooth 0: none of them moves, the others still do.
  Mesh c = run.mesh();
  auto pinned = c.add_property_map<Vertex_index, bool>("v:pinned", false).first;
  const Gear_maps M = gear_maps(c, "test");
  std::size_t n_pinned = 0;
  for (Vertex_index v : c.vertices())
    if (!c.is_border(v, false) && M.logical[v].tooth == 0) { pinned[v] = true; ++n_pinned; }
  REQUIRE(n_pinned > 0);
  std::vector<Point_3> start;
  for (Vertex_index v : c.vertices()) start.push_back(c.point(v));
  const Smoothing_report rc = smooth_oddy(c, run.base.section, CGAL::parameters::vertex_is_constrained_map(pinned));
  std::size_t moved_pinned = 0, moved_free = 0, i = 0;
  for (Vertex_index v : c.vertices()) {
    const bool moved = !(c.point(v) == start[i++]);
    (pinned[v] ? moved_pinned : moved_free) += moved;
  }
  CHECK(moved_pinned == 0);
  CHECK(moved_free > 0);
  CHECK(rc.free_nodes + n_pinned <= c.number_of_vertices());
  CHECK(check_mesh(c).inverted == 0);
}

// The goal of issue 11 for the paper's example (three teeth, Table 3, 10 sweeps) with the default
// smoothing (sliding boundary, power 2): f_O max <= 3, min scaled Jacobian >= 0.5, all quads, valid.
// Over-relaxed sweeps and the global phase: 2.13 / 0.383 / 0.727 (before both 2.30 / 0.597 / 0.705,
// the sweeps alone 2.12 / 0.534 / 0.734: each fails the average bound below, the first all three).
// The average goal, 0.30, is not reached (README).
TEST_CASE("smoothing: the default settings bring the paper's example to f_O max 2.15, average 0.39, scaled Jacobian 0.72", "[smoothing]") {
  Mesh_run run = paper_example_unsmoothed();
  Mesh& m = run.mesh();
  const Smoothing_options defaults;
  CHECK(defaults.boundary == Boundary_motion::slide);
  CHECK(defaults.power == 2);
  const Smoothing_report r = smooth_oddy(m, run.base.section, defaults);
  CHECK(r.sliding_nodes > 0);
  CHECK(r.global_steps_done > 0);
  CHECK(r.global_steps_done <= defaults.global_steps);
  const Quality_summary q = compute_quality(m);
  CHECK(q.elements == 1793);
  CHECK(q.triangles == 0);
  CHECK(q.inverted == 0);
  CHECK(q.oddy_max <= 2.15);
  CHECK(q.oddy_avg <= 0.39);
  CHECK(q.scaled_jacobian_min >= 0.72);
  CHECK_THAT(r.oddy_avg_global, WithinAbs(q.oddy_avg, 1e-12));
  CHECK(check_mesh(m).inverted == 0);
  CHECK(check_shape_floor(m).below == 0);
}

// Over-relaxation (1.7, power 2) against the plain Newton step, both without the global phase:
// the paper's example after 10 sweeps 0.534 against 0.597.
TEST_CASE("smoothing: over-relaxed sweeps lower the paper's example's average f_O after 10 sweeps", "[smoothing]") {
  const Mesh_run run = paper_example_unsmoothed();
  Smoothing_options sor, plain;
  sor.global_steps = plain.global_steps = 0;
  plain.relaxation = 1.0;
  CHECK(relaxation(sor) == 1.7);
  CHECK(relaxation(plain) == 1.0);
  Smoothing_options paper;
  paper.power = 1;
  CHECK(relaxation(paper) == 1.0); // the paper's settings keep the paper's step
  Mesh a = run.mesh(), b = run.mesh();
  const Smoothing_report ra = smooth_oddy(a, run.base.section, sor), rb = smooth_oddy(b, run.base.section, plain);
  CHECK(ra.global_steps_done == 0);
  CHECK(rb.global_steps_done == 0);
  const double avg_sor = compute_quality(a).oddy_avg, avg_plain = compute_quality(b).oddy_avg;
  INFO("over-relaxed " << avg_sor << ", plain " << avg_plain);
  CHECK(avg_sor < 0.93 * avg_plain);
  CHECK(check_mesh(a).inverted == 0);
  Smoothing_options bad;
  bad.relaxation = 2.0;
  CHECK_THROWS_AS(smooth_oddy(a, run.base.section, bad), Error);
  bad.relaxation = 0.0;
  bad.global_steps = -1;
  CHECK_THROWS_AS(smooth_oddy(a, run.base.section, bad), Error);
}

// The global phase after the sweeps: on the paper's example the average f_O 0.534 -> 0.383; every
// boundary node stays on its curve (the global phase moves inner nodes only), no element inverts
// and every element stays above the shape floor.
TEST_CASE("smoothing: the global phase lowers the average f_O and keeps boundary nodes on their curves", "[smoothing]") {
  const Mesh_run run = paper_example_unsmoothed();
  Smoothing_options with, without;
  without.global_steps = 0;
  Mesh a = run.mesh(), b = run.mesh();
  const Smoothing_report ra = smooth_oddy(a, run.base.section, with);
  smooth_oddy(b, run.base.section, without);
  const double avg_with = compute_quality(a).oddy_avg, avg_without = compute_quality(b).oddy_avg;
  INFO("global phase " << avg_with << " after " << ra.global_steps_done << " steps, sweeps alone " << avg_without);
  CHECK(avg_with < 0.8 * avg_without);
  CHECK(check_mesh(a).inverted == 0);
  CHECK(check_shape_floor(a).below == 0);
  Gear_maps M = add_gear_maps(a);
  for (Vertex_index u : a.vertices()) {
    if (!a.is_border(u, false)) continue;
    const Boundary_param p = M.boundary[u];
    REQUIRE(p.curve >= 0);
    const Vec2 q = run.base.section.curve(p.tooth, static_cast<Boundary_curve>(p.curve)).point(p.t);
    CHECK(std::hypot(a.point(u).x() - q.x, a.point(u).y() - q.y) < 1e-9);
  }
}

TEST_CASE("smoothing: power weighs the worst element: the largest f_O falls from power 1 to 2", "[smoothing]") {
  const Mesh_run run = paper_example_unsmoothed();
  double max_by_power[3] = {0, 0, 0};
  for (int p : {1, 2}) {
    Mesh m = run.mesh();
    Smoothing_options so;
    so.boundary = Boundary_motion::fixed;
    so.power = p;
    smooth_oddy(m, run.base.section, so);
    max_by_power[p] = compute_quality(m).oddy_max;
    CHECK(check_mesh(m).inverted == 0);
  }
  CHECK(max_by_power[2] < 0.8 * max_by_power[1]);
  Mesh m = run.mesh();
  Smoothing_options bad;
  bad.power = 0;
  CHECK_THROWS_AS(smooth_oddy(m, run.base.section, bad), Error);
}
