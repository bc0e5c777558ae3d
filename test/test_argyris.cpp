#include "test_common.h"

#include <CGAL/boost/graph/helpers.h>

#include "gearquad/argyris.h"
#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/quality.h"

using namespace gearquad;
using Catch::Matchers::WithinAbs;

TEST_CASE("argyris: a valid uniform structured mesh of the same section", "[argyris]") {
  for (const auto& p : {gq_test::paper_gear(), gq_test::asymmetric_gear()})
    for (int teeth : {1, 3}) {
      const Section s = make_section(make_rack_tooth(p), teeth);
      Argyris_options o;
      o.elements_per_tooth = 400;
      Mesh m = argyris_mesh(s, o);
      CHECK(CGAL::is_valid_polygon_mesh(m));
      const Validity v = check_mesh(m);
      CHECK(v.conformal);
      CHECK(v.inverted == 0);
      CHECK(v.boundary_loops == 1);
      CHECK(v.euler_characteristic == 1);
      const double per_tooth = static_cast<double>(m.number_of_faces()) / teeth;
      CHECK(per_tooth > 250);
      CHECK(per_tooth < 600);
      Gear_maps M = add_gear_maps(m);
      for (Vertex_index u : m.vertices()) {
        if (!m.is_border(u, false)) continue;
        const Boundary_param b = M.boundary[u];
        REQUIRE(b.curve >= 0);
        const Vec2 q = s.curve(b.tooth, static_cast<Boundary_curve>(b.curve)).point(b.t);
        CHECK(std::hypot(m.point(u).x() - q.x, m.point(u).y() - q.y) < 1e-9);
      }
      for (Edge_index e : m.edges()) if (m.is_border(e)) CHECK(M.curve[e].curve >= 0);
      CHECK_THAT(mesh_area(m), WithinAbs(boundary_polygon_area(m), 1e-9 * mesh_area(m)));
    }
  Argyris_options bad;
  CHECK_THROWS_AS(argyris_mesh(make_section(make_rack_tooth(gq_test::paper_gear()), 1), bad), Error);
}
