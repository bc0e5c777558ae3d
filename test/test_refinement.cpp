#include "test_common.h"

#include <CGAL/boost/graph/helpers.h>

#include "gearquad/auto_areas.h"
#include "gearquad/contact.h"
#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/pipeline.h"
#include "gearquad/quality.h"
#include "gearquad/refinement.h"

#include <fstream>
#include <map>

using namespace gearquad;
using Catch::Matchers::WithinAbs;

namespace {

Base_mesh base_of(const Rack_gear_params& p, int teeth, int nseg) {
  Seeding_options o;
  o.nseg = nseg;
  return make_base_mesh(make_section(make_rack_tooth(p), teeth), o);
}

Refinement_area circle(Vec2 c, double r, int level) {
  Refinement_area a;
  a.centre = c;
  a.radius = r;
  a.level = level;
  return a;
}

std::array<Vec2, 4> quad(const Mesh& m, Face_index f) {
  std::array<Vec2, 4> q;
  int k = 0;
  for (Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) q[k++] = {m.point(v).x(), m.point(v).y()};
  return q;
}

// Every property the refined mesh must have.
void check_refined(const Base_mesh& base, Refined_mesh& rm, const std::vector<Refinement_area>& areas) {
  Mesh& m = rm.mesh;
  CHECK(CGAL::is_valid_polygon_mesh(m)); // the halfedge structure itself (built without Euler::add_face)
  const Validity v = check_mesh(m);
  INFO(v.problem);
  CHECK(v.conformal);
  CHECK(v.hanging_nodes == 0);
  CHECK(v.inverted == 0);
  CHECK(v.boundary_loops == (base.section.full_gear ? 2 : 1));
  CHECK(v.euler_characteristic == (base.section.full_gear ? 0 : 1));
  Gear_maps M = add_gear_maps(m);
  // Levels: every element meeting an area has at least its level; 2:1 across shared points.
  for (Face_index f : m.faces())
    for (const auto& a : areas)
      if (quad_meets_area(quad(m, f), a)) CHECK(M.level[f] >= a.level);
  for (Vertex_index u : m.vertices()) {
    int lo = 1000, hi = -1;
    for (Face_index f : CGAL::faces_around_target(m.halfedge(u), m)) {
      if (f == Mesh::null_face()) continue;
      lo = std::min(lo, M.level[f]);
      hi = std::max(hi, M.level[f]);
    }
    CHECK(hi - lo <= 1);
  }
  // Boundary nodes on their curves; tags on boundary edges.
  for (Vertex_index u : m.vertices()) {
    if (!m.is_border(u, false)) continue;
    const Boundary_param b = M.boundary[u];
    REQUIRE(b.curve >= 0);
    const Vec2 q = base.section.curve(b.tooth, static_cast<Boundary_curve>(b.curve)).point(b.t);
    CHECK(std::hypot(m.point(u).x() - q.x, m.point(u).y() - q.y) < 1e-9);
  }
  for (Edge_index e : m.edges())
    if (m.is_border(e)) CHECK(M.curve[e].curve >= 0);
  CHECK_THAT(mesh_area(m), WithinAbs(boundary_polygon_area(m), 1e-9 * mesh_area(m)));
}

} // namespace

TEST_CASE("refinement: area tests are exact on the element's shape", "[refinement]") {
  const std::array<Vec2, 4> q{Vec2{0, 0}, Vec2{2, 0}, Vec2{2, 2}, Vec2{0, 2}};
  CHECK(quad_meets_area(q, circle({1, 1}, 0.1, 1)));      // inside
  CHECK(quad_meets_area(q, circle({1, -0.5}, 0.6, 1)));   // straddles an edge, no vertex inside
  CHECK_FALSE(quad_meets_area(q, circle({1, -0.5}, 0.4, 1)));
  CHECK(quad_meets_area(q, circle({1, -0.5}, 0.5, 1)));   // touches the edge exactly
  CHECK(quad_meets_area(q, circle({1, 1}, 10, 1)));       // covers the quad
  // Ties decided exactly (interval filter, then rationals): tangent to an edge or through a
  // corner at distance r, and one ulp of r less.
  const double below = std::nextafter(0.5, 0.0);
  CHECK(quad_meets_area(q, circle({0.7, 2.5}, 0.5, 1)));
  CHECK_FALSE(quad_meets_area(q, circle({0.7, 2.5}, below, 1)));
  CHECK(quad_meets_area(q, circle({-0.375, -0.5}, 0.625, 1))); // corner (0, 0) at distance 0.625
  CHECK_FALSE(quad_meets_area(q, circle({-0.375, -0.5}, std::nextafter(0.625, 0.0), 1)));
  const std::array<Vec2, 4> slanted{Vec2{0, 0}, Vec2{3, 4}, Vec2{-1, 7}, Vec2{-4, 3}};
  CHECK(quad_meets_area(slanted, circle({3.5, 3.625}, 0.625, 1)));  // the corner (3, 4)
  CHECK_FALSE(quad_meets_area(slanted, circle({3.5, 3.625}, std::nextafter(0.625, 0.0), 1)));
  CHECK(quad_meets_area(slanted, circle({2.5, 1.25}, 1.25, 1)));    // tangent to the first edge
  CHECK_FALSE(quad_meets_area(slanted, circle({2.5, 1.25}, std::nextafter(1.25, 0.0), 1)));
  Refinement_area tri;
  tri.kind = Refinement_area::Kind::polygon;
  tri.polygon = {{-1, 1}, {3, 1.5}, {-1, 1.6}};           // crosses without a vertex of the quad inside
  CHECK(quad_meets_area(q, tri));
  tri.polygon = {{3, 3}, {4, 3}, {4, 4}};
  CHECK_FALSE(quad_meets_area(q, tri));
  tri.polygon = {{0.5, 0.5}, {1.5, 0.5}, {1, 1.5}};       // inside the quad
  CHECK(quad_meets_area(q, tri));
}

TEST_CASE("refinement: the paper's areas on symmetric, asymmetric and undercut teeth", "[refinement]") {
  for (const auto& p : {gq_test::paper_gear(), gq_test::asymmetric_gear(), gq_test::undercut_gear()})
    for (int teeth : {1, 3}) {
      const Base_mesh base = base_of(p, teeth, 2);
      const Tooth& t = base.section.tooth;
      const double tT = iso6336_fillet_t(t, right_flank), tC = iso6336_fillet_t(t, left_flank);
      const Vec2 Q = t.curve(Boundary_curve::right_profile).point(0.5);
      const Vec2 T = t.curve(Boundary_curve::right_fillet).point(tT) + t.outward_normal(Boundary_curve::right_fillet, tT) * 0.2;
      const Vec2 C = t.curve(Boundary_curve::left_fillet).point(tC) + t.outward_normal(Boundary_curve::left_fillet, tC) * 0.2;
      Refinement_options o;
      o.areas = {circle(Q, 0.5, 3), circle(Q, 0.9, 2), circle(T, 0.5, 3), circle(T, 1.0, 2), circle(C, 0.5, 3), circle(C, 1.0, 2)};
      Refined_mesh rm = refine_locally(base, o);
      CHECK(rm.mesh.number_of_faces() > base.mesh.number_of_faces());
      CHECK(rm.report.template1 > 0);
      CHECK(rm.report.new_elements_templates > 0);
      check_refined(base, rm, o.areas);
    }
}

TEST_CASE("refinement: areas across patch and tooth borders, covering a tooth, at a corner, overlapping", "[refinement]") {
  const Base_mesh base = base_of(gq_test::paper_gear(), 3, 2);
  const Decomposition& d = base.decomposition;
  const Section& s = base.section;
  std::vector<std::vector<Refinement_area>> cases = {
      {circle(d.points[13], 0.8, 3)},                                  // six patches meet at Q13
      {circle(s.point(0, 6), 1.2, 2), circle(s.point(0, 8), 0.7, 3)}, // the rim side shared by teeth 0 and 1
      {circle({0, 27}, 6.0, 1)},                                       // a whole tooth
      {circle(s.point(-1, 1), 0.05, 4)},                               // a tooth tip corner only
      {circle(d.points[10], 1.0, 1), circle(d.points[10] + Vec2{0.4, 0}, 0.6, 3), circle(d.points[10] + Vec2{-0.5, 0.2}, 0.3, 4)},
  };
  Refinement_area poly;
  poly.kind = Refinement_area::Kind::polygon;
  poly.polygon = {{-3, 24}, {3, 24.5}, {0.5, 29}};
  poly.level = 2;
  cases.push_back({poly});
  for (auto& areas : cases) {
    Refinement_options o;
    o.areas = areas;
    Refined_mesh rm = refine_locally(base, o);
    check_refined(base, rm, areas);
  }
}

TEST_CASE("refinement: the whole gear (annulus) refines across the closing rim side", "[refinement]") {
  auto p = gq_test::paper_gear();
  p.teeth = 12;
  const Base_mesh base = base_of(p, 12, 1);
  const Vec2 shared = base.section.point(11, 6); // right rim side of the last tooth = left of tooth 0
  Refinement_options o;
  o.areas = {circle(shared, 1.0, 2)};
  Refined_mesh rm = refine_locally(base, o);
  check_refined(base, rm, o.areas);
}

TEST_CASE("refinement: template 1 in every orientation and template 2", "[refinement]") {
  // Small areas at the four corners of base elements produce transitions on all sides.
  const Base_mesh base = base_of(gq_test::paper_gear(), 1, 3);
  std::map<int, int> corners_seen;
  std::size_t t2 = 0;
  for (int pick = 0; pick < 8; ++pick) {
    const Vec2 c = base.decomposition.points[9 + pick] * 0.9 + Vec2{0, 2.7};
    Refinement_options o;
    o.areas = {circle(c, 0.15, 2), circle(c + Vec2{0.5, 0.3}, 0.1, 3)};
    Refined_mesh rm = refine_locally(base, o);
    check_refined(base, rm, o.areas);
    for (int k = 0; k < 4; ++k) corners_seen[k] += static_cast<int>(rm.report.template1_by_corner[k]);
    t2 += rm.report.template2;
  }
  for (int k = 0; k < 4; ++k) CHECK(corners_seen[k] > 0);
  CHECK(t2 > 0);
}

TEST_CASE("refinement: bad areas are errors naming the area", "[refinement]") {
  const Base_mesh base = base_of(gq_test::paper_gear(), 1, 1);
  Refinement_options o;
  o.areas = {circle({0, 30}, 0.5, 25)};
  o.areas[0].name = "RA9";
  CHECK_THROWS_WITH(refine_locally(base, o), Catch::Contains("RA9") && Catch::Contains("level"));
  o.areas = {circle({0, 30}, -1, 2)};
  CHECK_THROWS_AS(refine_locally(base, o), Error);
  Refinement_area bow;
  bow.kind = Refinement_area::Kind::polygon;
  bow.polygon = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  bow.name = "bow";
  o.areas = {bow};
  CHECK_THROWS_WITH(refine_locally(base, o), Catch::Contains("bow") && Catch::Contains("not simple"));
}

TEST_CASE("contact: the paper's pair at the pitch point and with two pairs in contact", "[contact]") {
  const Tooth t = make_rack_tooth(gq_test::paper_gear());
  const double rot = rotation_at_pitch_point(t, t, 60.0);
  const Contact_result c = tooth_contact_analysis(t, t, 60.0, rot);
  REQUIRE(c.contacts.size() == 1);
  CHECK(c.contacts[0].tooth1 == 0);
  CHECK_THAT(c.contacts[0].radius1, WithinAbs(30.0, 1e-9));
  CHECK_THAT(c.contacts[0].radius2, WithinAbs(30.0, 1e-9));
  CHECK_THAT(c.contacts[0].world.x, WithinAbs(0.0, 1e-9));
  // Equal gears turn by equal and opposite angles.
  CHECK_THAT(c.rotation2, WithinAbs(-rot, 1e-9));
  // Three degrees earlier two pairs share the load (contact ratio about 1.7).
  const Contact_result two = tooth_contact_analysis(t, t, 60.0, rot - 3.0 * gq_test::pi / 180);
  REQUIRE(two.contacts.size() == 2);
  // Both contact points lie on the line of action through the pitch point at 20 degrees.
  for (const auto& cp : two.contacts) {
    const Vec2 d = cp.world - Vec2{0, 30};
    CHECK_THAT(std::atan2(d.y, d.x), WithinAbs(20 * gq_test::pi / 180, 1e-6) || WithinAbs(-160 * gq_test::pi / 180, 1e-6));
  }
  CHECK_THROWS_WITH(tooth_contact_analysis(t, t, 70.0, 0.0), Catch::Contains("do not mesh"));
}

TEST_CASE("contact: ISO 6336 points where a 30 degree line touches the fillet", "[contact]") {
  for (const auto& p : {gq_test::paper_gear(), gq_test::asymmetric_gear()}) {
    const Tooth t = make_rack_tooth(p);
    const double tr = iso6336_fillet_t(t, right_flank);
    const Vec2 d = t.curve(Boundary_curve::right_fillet).tangent(tr);
    CHECK_THAT(std::atan2(d.x, -d.y), WithinAbs(30 * gq_test::pi / 180, 1e-9));
    const double tl = iso6336_fillet_t(t, left_flank);
    const Vec2 e = t.curve(Boundary_curve::left_fillet).tangent(tl);
    CHECK_THAT(std::atan2(-e.x, -e.y), WithinAbs(30 * gq_test::pi / 180, 1e-9));
  }
}

TEST_CASE("auto areas: Table 3 rows at Q, T and C for every tooth in contact", "[contact]") {
  const Tooth t = make_rack_tooth(gq_test::paper_gear());
  const Section s = make_section(t, 3);
  const Contact_result c = tooth_contact_analysis(t, t, 60.0, rotation_at_pitch_point(t, t, 60.0) - 0.05);
  REQUIRE(c.contacts.size() == 2);
  std::vector<Area_spec> specs(3);
  specs[0].base = Area_spec::Base::contact; specs[0].radius = 0.5; specs[0].level = 3; specs[0].name = "RA1";
  specs[1].base = Area_spec::Base::tension_fillet; specs[1].radius = 0.5; specs[1].offset = 0.2; specs[1].level = 3; specs[1].name = "RA3";
  specs[2].base = Area_spec::Base::compression_fillet; specs[2].radius = 0.5; specs[2].offset = 0.2; specs[2].level = 3; specs[2].name = "RA5";
  const auto areas = resolve_areas(specs, s, area_context(c, 1));
  CHECK(areas.size() == 6); // two teeth in contact, three rows
  for (const auto& cp : c.contacts) {
    bool found = false;
    for (const auto& a : areas) found = found || norm(a.centre - cp.local1) < 1e-9;
    CHECK(found);
  }
  CHECK_THROWS_WITH(resolve_areas(specs, s, Area_context{}), Catch::Contains("RA1") && Catch::Contains("contact point"));
}

// Random small undercut teeth (z 7-9, x < 0 or asymmetric, nseg 1-3) whose valid base meshes
// the refinement inverted: the patch map's centre of a template on a strongly skewed element
// left a template-1 piece non-convex (no smoothing involved).
TEST_CASE("refinement: template centres keep every piece valid on the undercut reproducers", "[refinement]") {
  // refine_inverts_2 no longer needs the repair since the seeding divides a too short IIb curve
  // uniformly (its base mesh changed), refine_inverts_1 since a frontier there takes its other
  // colouring (transitions.cpp: it crowds fewer nodes); both stay as validity cases.
  const std::pair<const char*, bool> cases[] = {
      {"refine_inverts_1.toml", false}, {"refine_inverts_2.toml", false}, {"refine_inverts_3.toml", true}};
  for (const auto& [name, needs_repair] : cases) {
    INFO(name);
    const Job job = read_job(std::string(GEARQUAD_DATA_DIR) + "/quality/" + name);
    Run_options o;
    o.smooth = false;
    const Mesh_run run = run_mesh(job, o);
    REQUIRE(run.refined);
    CHECK(check_mesh(run.base.mesh).inverted == 0);
    if (needs_repair) CHECK(run.refined->report.template_centres_moved > 0); // the repair was needed
    const Validity v = check_mesh(run.refined->mesh);
    INFO(v.problem);
    CHECK(v.inverted == 0);
    CHECK(v.conformal);
    CHECK(v.hanging_nodes == 0);
  }
}

TEST_CASE("refinement: the paper's example keeps every template centre at its patch-map point", "[refinement]") {
  const Job job = read_job(std::string(GEARQUAD_DATA_DIR) + "/paper_pair.toml");
  Run_options o;
  o.smooth = false;
  const Mesh_run run = run_mesh(job, o);
  REQUIRE(run.refined);
  CHECK(run.refined->report.template_centres_moved == 0);
  CHECK(run.refined->report.templates_upgraded == 0);
  CHECK(run.refined->mesh.number_of_faces() == 1793);
}

namespace {

// The gear a robustness reproducer runs (its "# run:" line), refined without smoothing.
Mesh_run refine_reproducer(const std::string& name) {
  const std::string path = std::string(GEARQUAD_DATA_DIR) + "/../test/robustness/" + name;
  std::ifstream in(path);
  std::string line;
  int gear = 1;
  while (std::getline(in, line))
    if (line.rfind("# run:", 0) == 0 && line.find("--gear 2") != std::string::npos) gear = 2;
  Run_options o;
  o.gear = gear;
  o.smooth = false;
  in.clear();
  in.seekg(0);
  while (std::getline(in, line)) {
    const auto t = line.find("--teeth ");
    if (line.rfind("# run:", 0) == 0 && t != std::string::npos) o.teeth = std::stoi(line.substr(t + 8));
  }
  return run_mesh(read_job(path), o);
}

// No inverted element, none below the shape floor, conformal, no hanging node.
void check_floor(const Mesh_run& run) {
  REQUIRE(run.refined);
  CHECK(check_shape_floor(run.base.mesh).below == 0); // a valid base mesh
  const Validity v = check_mesh(run.refined->mesh);
  INFO(v.problem);
  CHECK(v.inverted == 0);
  CHECK(v.conformal);
  CHECK(v.hanging_nodes == 0);
  const Shape_floor s = check_shape_floor(run.refined->mesh);
  INFO(s.problem);
  CHECK(s.below == 0);
  CHECK(s.scaled_jacobian >= scaled_jacobian_floor);
}

} // namespace

// Curved elements (the old refinement: one template-1 piece at scaled Jacobian 0.026 in patch F
// of an undercut z = 8 pinion, base mesh at 0.35): the patch map's centre is moved into the
// template's kernel.
TEST_CASE("refinement: template centres leave no piece below the shape floor on curved elements", "[refinement]") {
  for (const char* name : {"refinement_below_floor_curved.toml", "refinement_below_floor_s2_d919.toml"}) {
    INFO(name);
    const Mesh_run run = refine_reproducer(name);
    check_floor(run);
    // The repair was needed; s2_d919's guarded Q13 has been placed by the patch maps since
    // round 2 of issue 11 (decompose_tooth_automatic), and its centres no longer need it.
    if (std::string(name) != "refinement_below_floor_s2_d919.toml") CHECK(run.refined->report.template_centres_moved > 0);
    CHECK(run.refined->report.templates_upgraded == 0); // and enough
  }
}

// Stretched elements (aspect about 40 along the root; the old refinement: 39 and 97 template-1
// pieces below the floor, smallest scaled Jacobians 0.004 and 0.002): no centre helps a piece that
// spans the long edge, so those elements take template 2.
TEST_CASE("refinement: stretched elements take template 2 where no template-1 centre reaches the shape floor", "[refinement]") {
  for (const char* name : {"refinement_below_floor_s2_d1531.toml", "refinement_below_floor_s2_d1606.toml"}) {
    INFO(name);
    const Mesh_run run = refine_reproducer(name);
    check_floor(run);
    CHECK(run.refined->report.templates_upgraded > 0);
  }
}

// Stretched elements in a whole region (seed 5's design 668: a z 9 pinion with the paper's counts,
// aspect 38 in patches C-F): each round of template-2 upgrades makes conflicts one element further
// on, 98 passes in all; the old bound (64 passes with upgrades) dropped them and left 82 pieces
// below the floor (0.033). Upgrades now go on while the leaves stay within 4 x the first pass's.
TEST_CASE("refinement: template-2 upgrades across a stretched region converge above the shape floor", "[refinement]") {
  const Mesh_run run = refine_reproducer("stretched_upgrades_converge_z9.toml");
  check_floor(run);
  CHECK(run.refined->report.templates_upgraded > 0);
}

// Stretched elements across a whole gear (seed 9's design 463: a z 14 pinion, x -0.548, with the
// paper's counts at nseg 4, aspect 18-40 in patches E and F): template-2 upgrades split both
// long edges of each upgraded element, and every coarser element across them in turn; on the
// whole gear that went on past the 256 passes allowed, the upgrades were dropped and 68
// template-1 pieces stayed below the floor (0.021). An element with a long edge split where
// template 1 fits at neither end now takes the opposite edge too and is halved between the
// midpoints (squarer pieces, one further split instead of template 2's three).
TEST_CASE("refinement: stretched elements are halved across their long edges instead of upgraded", "[refinement]") {
  const Mesh_run run = refine_reproducer("stretched_halves_s9_d463.toml");
  check_floor(run);
  CHECK(run.refined->report.halves > 0);
}

// Template 1 joins its centre to the corner across from its active one: one element more there.
// Where that corner is Q13 (six patches meet: six elements) the first colouring of a frontier put
// two templates' centres at it on three of bench/quality.py's teeth, and after the smoothing each
// mesh's worst element was there (f_O 4.82, 4.61, 4.48). The other colouring of a frontier is now
// taken where it crowds fewer nodes and its template pieces are better before smoothing (3.18,
// 3.22, 1.80); the paper's example keeps its colouring (there the other one was worse: 2.13 -> 3.22).
TEST_CASE("refinement: template 1 does not crowd Q13 where the other colouring of the frontier avoids it", "[refinement]") {
  const std::pair<const char*, double> cases[] = {
      {"asymmetric.toml", 3.3}, {"quality/shifted_pinion.toml", 3.3}, {"profiles/tip_relief.toml", 2.0}};
  for (const auto& [name, most] : cases) {
    INFO(name);
    const Mesh_run run = run_mesh(read_job(std::string(GEARQUAD_DATA_DIR) + "/" + name), Run_options{});
    REQUIRE(run.refined);
    const Quality_summary q = summarize_quality(mesh_quads(run.mesh()));
    CHECK(q.inverted == 0);
    CHECK(q.oddy_max < most);
  }
}
