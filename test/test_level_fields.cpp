// Refinement by level fields and CGAL areas, levels that accumulate over passes, and the
// refinement leaving its input mesh as it was.
#include "test_common.h"

#include <CGAL/boost/graph/helpers.h>

#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/refinement.h"

#include <algorithm>

using namespace gearquad;

namespace {

Base_mesh base_of(const Rack_gear_params& p, int teeth, int nseg) {
  Seeding_options o;
  o.nseg = nseg;
  return make_base_mesh(make_section(make_rack_tooth(p), teeth), o);
}

void check_valid(const Mesh& m) {
  CHECK(CGAL::is_valid_polygon_mesh(m));
  const Validity v = check_mesh(m);
  INFO(v.problem);
  CHECK(v.conformal);
  CHECK(v.hanging_nodes == 0);
  CHECK(v.inverted == 0);
}

int max_level(const Mesh& m) {
  const Gear_maps M = gear_maps(m, "test");
  int top = 0;
  for (Face_index f : m.faces()) top = std::max(top, M.level[f]);
  return top;
}

std::vector<int> levels(const Mesh& m) {
  const Gear_maps M = gear_maps(m, "test");
  std::vector<int> out;
  for (Face_index f : m.faces()) out.push_back(M.level[f]);
  return out;
}

// A point on the right flank of tooth 0 near the pitch circle.
Vec2 pitch_point_of(const Base_mesh& b) {
  const Curve& c = b.section.tooth.curve(Boundary_curve::right_profile);
  return c.point(gq_test::t_at_radius(c, 0.5 * b.section.tooth.module * b.section.tooth.teeth));
}

// A circle of radius r at the pitch point of tooth 0.
Refinement_area pitch_area(const Base_mesh& b, double r, int level) {
  Refinement_area a;
  a.centre = pitch_point_of(b);
  a.radius = r;
  a.level = level;
  return a;
}

} // namespace

TEST_CASE("level fields: CGAL Circle_2 and Polygon_2 areas refine as the plain areas do", "[refinement][fields]") {
  for (const auto& gear : {gq_test::paper_gear(), gq_test::asymmetric_gear(), gq_test::undercut_gear()}) {
    const Base_mesh base = base_of(gear, 3, 2);
    const Vec2 c = pitch_point_of(base);
    Refinement_area plain;
    plain.centre = c;
    plain.radius = 0.8;
    plain.level = 3;
    Refinement_options a, b;
    a.areas = {plain};
    b.areas = {circle_area(Kernel::Circle_2(to_point_2(c), 0.64), 3)};
    const Refined_mesh ra = refine_locally(base, a), rb = refine_locally(base, b);
    CHECK(ra.mesh.number_of_faces() == rb.mesh.number_of_faces());
    CHECK(levels(ra.mesh) == levels(rb.mesh));

    CGAL::Polygon_2<Kernel> square;
    for (Vec2 d : {Vec2{-1, -1}, Vec2{1, -1}, Vec2{1, 1}, Vec2{-1, 1}}) square.push_back(to_point_2(c + d * 0.5));
    Refinement_area poly;
    poly.kind = Refinement_area::Kind::polygon;
    for (auto it = square.vertices_begin(); it != square.vertices_end(); ++it) poly.polygon.push_back(to_vec2(*it));
    poly.level = 2;
    a.areas = {poly};
    b.areas = {polygon_area(square, 2, "square")};
    const Refined_mesh pa = refine_locally(base, a), pb = refine_locally(base, b);
    CHECK(pa.mesh.number_of_faces() > base.mesh.number_of_faces());
    CHECK(levels(pa.mesh) == levels(pb.mesh));
    check_valid(pb.mesh);
  }
}

TEST_CASE("level fields: a callback field and max_of refine where they say, validly", "[refinement][fields]") {
  const Base_mesh base = base_of(gq_test::paper_gear(), 3, 2);
  const double r_pitch = 30.0;
  // Level 2 on every face whose centroid lies outside the pitch circle, level 1 inside r_pitch - 2.
  const Level_field outer = [&](const std::array<Vec2, 4>& q) {
    const Vec2 g = (q[0] + q[1] + q[2] + q[3]) * 0.25;
    return norm(g) > r_pitch ? 2 : 0;
  };
  const Level_field inner = [&](const std::array<Vec2, 4>& q) {
    const Vec2 g = (q[0] + q[1] + q[2] + q[3]) * 0.25;
    return norm(g) < r_pitch - 2 ? 1 : 0;
  };
  Refinement_options o;
  o.fields = {max_of({outer, inner})};
  const Refined_mesh r = refine_locally(base, o);
  check_valid(r.mesh);
  const Gear_maps M = gear_maps(r.mesh, "test");
  std::size_t outside = 0;
  for (Face_index f : r.mesh.faces()) {
    const auto q = quad_points(r.mesh, f);
    // Every leaf was tested with its own quad; template pieces (transition 1, 2) are parts of a
    // tested leaf and keep its level (or one more).
    if (M.transition[f] == 0) CHECK(M.level[f] >= std::max(outer(q), inner(q)));
    outside += norm((q[0] + q[1] + q[2] + q[3]) * 0.25) > r_pitch;
  }
  CHECK(outside > 0);
  CHECK(max_level(r.mesh) == 2);
  // The same as areas: a circle as a field gives the area's mesh.
  const Refinement_area a = pitch_area(base, 1.0, 2);
  Refinement_options by_area, by_field;
  by_area.areas = {a};
  by_field.fields = {level_field(a)};
  CHECK(levels(refine_locally(base, by_area).mesh) == levels(refine_locally(base, by_field).mesh));
}

TEST_CASE("level fields: a field above max_level or an empty field is an error", "[refinement][fields]") {
  const Base_mesh base = base_of(gq_test::paper_gear(), 1, 1);
  Refinement_options o;
  o.max_level = 4;
  o.fields = {[](const std::array<Vec2, 4>&) { return 5; }};
  CHECK_THROWS_WITH(refine_locally(base, o), Catch::Contains("level field 0") && Catch::Contains("max_level 4"));
  o.fields = {Level_field{}};
  CHECK_THROWS_WITH(refine_locally(base, o), Catch::Contains("empty"));
  Refinement_area nan_centre;
  nan_centre.centre = {std::nan(""), 1.0};
  nan_centre.radius = 1.0;
  nan_centre.name = "RAN";
  o.fields.clear();
  o.areas = {nan_centre};
  CHECK_THROWS_WITH(refine_locally(base, o), Catch::Contains("RAN") && Catch::Contains("finite"));
}

TEST_CASE("level fields: levels accumulate when a refined mesh is refined again", "[refinement][fields]") {
  for (const auto& gear : {gq_test::paper_gear(), gq_test::asymmetric_gear()}) {
    const Base_mesh base = base_of(gear, 3, 2);
    Refinement_options o;
    o.areas = {pitch_area(base, 0.6, 2)};
    const Refined_mesh once = refine_locally(base, o);
    REQUIRE(max_level(once.mesh) == 2);
    // The same area again asks for nothing more.
    const Refined_mesh same = refine_locally(base, once.mesh, o);
    CHECK(same.mesh.number_of_faces() == once.mesh.number_of_faces());
    CHECK(levels(same.mesh) == levels(once.mesh));
    // One level more at the same place: the second pass starts from level 2.
    o.areas[0].level = 3;
    const Refined_mesh twice = refine_locally(base, once.mesh, o);
    check_valid(twice.mesh);
    CHECK(max_level(twice.mesh) == 3);
    CHECK(twice.mesh.number_of_faces() > once.mesh.number_of_faces());
    const Gear_maps M = gear_maps(twice.mesh, "test");
    for (Face_index f : twice.mesh.faces())
      if (quad_meets_area(quad_points(twice.mesh, f), o.areas[0])) CHECK(M.level[f] >= 3);
  }
}

TEST_CASE("level fields: refinement leaves its input mesh as it was and refuses meshes without the maps",
          "[refinement][fields]") {
  const Base_mesh base = base_of(gq_test::paper_gear(), 1, 2);
  const auto properties_before = base.mesh.properties<Face_index>().size();
  const std::size_t faces_before = base.mesh.number_of_faces();
  Refinement_options o;
  o.areas = {pitch_area(base, 1.0, 2)};
  (void)refine_locally(base, o);
  CHECK(base.mesh.properties<Face_index>().size() == properties_before);
  CHECK(base.mesh.number_of_faces() == faces_before);
  Mesh plain;
  const auto v0 = plain.add_vertex(Point_3(0, 0, 0)), v1 = plain.add_vertex(Point_3(1, 0, 0));
  const auto v2 = plain.add_vertex(Point_3(1, 1, 0)), v3 = plain.add_vertex(Point_3(0, 1, 0));
  plain.add_face(v0, v1, v2, v3);
  const auto plain_before = plain.properties<Face_index>().size();
  CHECK_THROWS_WITH(refine_locally(base, plain, o), Catch::Contains("gq_") && Catch::Contains("add_gear_maps"));
  CHECK(plain.properties<Face_index>().size() == plain_before); // looking for the maps added none
  CHECK_FALSE(find_gear_maps(plain).has_value());
}
