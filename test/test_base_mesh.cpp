#include "test_common.h"

#include <CGAL/boost/graph/helpers.h>

#include "gearquad/base_mesh.h"
#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"

using namespace gearquad;
using Catch::Matchers::WithinAbs;

namespace {

Base_mesh mesh_of(const Rack_gear_params& p, int teeth, int nseg) {
  Seeding_options o;
  o.nseg = nseg;
  return make_base_mesh(make_section(make_rack_tooth(p), teeth), o);
}

// Every boundary vertex lies on its tagged curve at its parameter t.
void check_boundary_on_curves(Base_mesh& bm) {
  Gear_maps M = add_gear_maps(bm.mesh);
  std::size_t on = 0;
  for (Vertex_index v : bm.mesh.vertices()) {
    if (!bm.mesh.is_border(v, false)) continue;
    const Boundary_param b = M.boundary[v];
    REQUIRE(b.curve >= 0);
    const Vec2 q = bm.section.curve(b.tooth, static_cast<Boundary_curve>(b.curve)).point(b.t);
    const auto& p = bm.mesh.point(v);
    CHECK(std::hypot(p.x() - q.x, p.y() - q.y) < 1e-9);
    ++on;
  }
  CHECK(on > 0);
  // Boundary edges are tagged with a curve.
  for (Edge_index e : bm.mesh.edges())
    if (bm.mesh.is_border(e)) CHECK(M.curve[e].curve >= 0);
}

// The checks every base mesh must pass: CGAL's halfedge structure, conformal, no inverted or
// hanging node, the expected topology, and faces that tile the boundary polygon.
void check_valid(const Base_mesh& bm, int boundary_loops, int euler_characteristic) {
  CHECK(CGAL::is_valid_polygon_mesh(bm.mesh));
  const Validity v = check_mesh(bm.mesh);
  CHECK(v.conformal);
  CHECK(v.inverted == 0);
  CHECK(v.hanging_nodes == 0);
  CHECK(v.boundary_loops == boundary_loops);
  CHECK(v.euler_characteristic == euler_characteristic);
  CHECK_THAT(mesh_area(bm.mesh), WithinAbs(boundary_polygon_area(bm.mesh), 1e-9 * mesh_area(bm.mesh)));
}

} // namespace

TEST_CASE("base mesh: valid, conformal, positive at every corner", "[base_mesh]") {
  for (const auto& p : {gq_test::paper_gear(), gq_test::asymmetric_gear(), gq_test::undercut_gear()})
    for (int teeth : {1, 3})
      for (int nseg : {1, 2, 4}) {
        Base_mesh bm = mesh_of(p, teeth, nseg);
        check_valid(bm, 1, 1); // a disk
        CHECK(min_scaled_jacobian(bm.mesh) > 0.0);
        check_boundary_on_curves(bm);
      }
}

TEST_CASE("base mesh: element count is the sum over patches, nodes follow from Euler", "[base_mesh]") {
  Base_mesh bm = mesh_of(gq_test::paper_gear(), 1, 2);
  std::size_t faces = 0;
  for (const Patch& p : patches()) faces += static_cast<std::size_t>(bm.seeds.n(p.sides[0].curve)) * bm.seeds.n(p.sides[1].curve);
  CHECK(bm.mesh.number_of_faces() == faces);
  CHECK(bm.report.nodes == 1 + bm.report.elements + bm.report.boundary_edges / 2);
  // Three teeth share two rim sides: 2 (n9 + n11 + 1) nodes fewer than three single teeth.
  Base_mesh b3 = mesh_of(gq_test::paper_gear(), 3, 2);
  CHECK(b3.report.elements == 3 * bm.report.elements);
  CHECK(b3.report.nodes == 3 * bm.report.nodes - 2 * (bm.seeds.n(9) + bm.seeds.n(11) + 1));
}

TEST_CASE("base mesh: the area converges to the exact section area as nseg grows", "[base_mesh]") {
  const Tooth t = make_rack_tooth(gq_test::paper_gear());
  // Exact area: integrate x dy along the boundary curves with many points.
  const Section s = make_section(t, 1);
  double exact = 0;
  {
    Seeding_options o;
    o.nseg = 64;
    Base_mesh fine = make_base_mesh(s, o);
    exact = mesh_area(fine.mesh);
  }
  double prev_err = 1e300;
  for (int nseg : {1, 2, 4, 8, 16}) {
    Seeding_options o;
    o.nseg = nseg;
    const double err = std::abs(mesh_area(make_base_mesh(s, o).mesh) - exact);
    CHECK(err < prev_err);
    prev_err = err;
  }
  CHECK(prev_err / exact < 1e-4);
}

TEST_CASE("base mesh: logical coordinates map back to the nodes", "[base_mesh]") {
  Base_mesh bm = mesh_of(gq_test::asymmetric_gear(), 3, 3);
  Gear_maps M = add_gear_maps(bm.mesh);
  for (Vertex_index v : bm.mesh.vertices()) {
    const Logical l = M.logical[v];
    if (l.patch < 0) continue; // corner points P/Q
    const Vec2 q = rotate(patch_point(bm.decomposition, l.patch, l.xi, l.eta), bm.section.rotation(l.tooth));
    const auto& p = bm.mesh.point(v);
    CHECK(std::hypot(p.x() - q.x, p.y() - q.y) < 1e-9);
  }
  for (Face_index f : bm.mesh.faces()) {
    CHECK(M.level[f] == 0);
    CHECK(M.patch[f] >= 0);
    CHECK(M.patch[f] < 8);
    int k = 0;
    for (Vertex_index v : CGAL::vertices_around_face(bm.mesh.halfedge(f), bm.mesh)) {
      const auto uv = M.corners[f].uv[k++];
      const Vec2 q = rotate(patch_point(bm.decomposition, M.patch[f], uv[0], uv[1]), bm.section.rotation(M.tooth[f]));
      CHECK(std::hypot(bm.mesh.point(v).x() - q.x, bm.mesh.point(v).y() - q.y) < 1e-9);
    }
  }
}

TEST_CASE("base mesh: the whole gear is an annulus", "[base_mesh]") {
  auto p = gq_test::paper_gear();
  p.teeth = 12;
  Base_mesh bm = mesh_of(p, 12, 1);
  check_valid(bm, 2, 0); // an annulus
}

TEST_CASE("base mesh: the paper's example, counts per patch", "[base_mesh]") {
  // Paper, Fig. 11a: one tooth, nseg = 2, with n_II = n_III = 2 nseg, n_IV = 6 nseg, n_V = nseg:
  // 136 elements and 165 nodes. Per patch (sides bottom x right, Table 1): A n18 x n15 = II x IV,
  // B n19 x n6 = III x IV, C n20 x n16 = II x nseg, D n21 x n7 = III x nseg, E n22 x n20 =
  // nseg x II, F n23 x n10 = nseg x III, G n13 x n17 and H n14 x n12 = nseg x V: 34 nseg^2.
  for (int nseg : {2, 3}) {
    Seeding_options o;
    o.nseg = nseg;
    o.counts_per_nseg = {2, 2, 6, 1};
    Base_mesh bm = make_base_mesh(make_section(make_rack_tooth(gq_test::paper_gear()), 1), o);
    INFO("nseg " << nseg << ": elements " << bm.report.elements << ", nodes " << bm.report.nodes);
    const std::array<std::size_t, 8> per_nseg2{12, 12, 2, 2, 2, 2, 1, 1};
    std::array<std::size_t, 8> per_patch{};
    const Gear_maps M = gear_maps(bm.mesh, "test");
    for (Face_index f : bm.mesh.faces()) {
      REQUIRE(M.patch[f] >= 0);
      REQUIRE(M.patch[f] < 8);
      ++per_patch[M.patch[f]];
    }
    for (int p = 0; p < 8; ++p) {
      INFO("patch " << patches()[p].name);
      CHECK(per_patch[p] == per_nseg2[p] * nseg * nseg);
    }
    CHECK(bm.report.elements == 34u * nseg * nseg);
    if (nseg == 2) {
      CHECK(bm.report.elements == 136);
      CHECK(bm.report.nodes == 165);
    }
    CHECK(bm.mesh.number_of_faces() == bm.report.elements);
    CHECK(bm.mesh.number_of_vertices() == bm.report.nodes);
  }
}

namespace {
struct Pinion { double m; int z; std::array<double, 2> alpha, rho; double ha, hf, x, thin; };

Tooth pinion_tooth(const Pinion& c) {
  Rack_gear_params p;
  p.module = c.m;
  p.teeth = c.z;
  p.flank = {Flank_params{c.alpha[0], c.rho[0]}, Flank_params{c.alpha[1], c.rho[1]}};
  p.addendum_coef = c.ha;
  p.dedendum_coef = c.hf;
  p.profile_shift = c.x;
  p.thinning = c.thin;
  return make_rack_tooth(p);
}

// Three-tooth base meshes at nseg first..6, automatic and the paper's counts: no fold, and at or
// above the shape floor from nseg floor_from.
void check_meshes_from(const Tooth& t, int first, int floor_from) {
  for (int nseg = first; nseg <= 6; ++nseg) {
    Seeding_options o;
    o.nseg = nseg;
    INFO("nseg " << nseg);
    for (int paper_counts = 0; paper_counts < 2; ++paper_counts) {
      if (paper_counts) o.counts_per_nseg = {2, 2, 6, 1};
      double sj = -1;
      CHECK_NOTHROW(sj = min_scaled_jacobian(make_base_mesh(make_section(t, 3), o).mesh));
      CHECK(sj > 0);
      if (nseg >= floor_from) CHECK(sj >= scaled_jacobian_floor);
    }
  }
}
} // namespace

// The robustness sweep's seed 7 folds (test/robustness/patch_e_f_*): strongly undercut pinions
// whose necks (0.17-0.2 m) are above the pinch limit. With Q11 and Q12 in the fillets' middles, at
// the neck, Q13 fell at the neck's height and c22/c23 ran along the flaring fillets: patch maps of
// quality -0.002 .. 0.057 and a folded patch E or F. The decomposition now moves Q11, Q12 down the
// fillets when the maps are below 0.15; every nseg meshes without a fold and above
// the shape floor.
TEST_CASE("base mesh: undercut pinions with a neck above the pinch limit mesh at every nseg", "[base_mesh]") {
  const Pinion cases[] = {
      {2.7, 8, {12.13, 12.13}, {0.418, 0.418}, 0.948, 1.589, -0.434, 0.0394},   // d8181, gear 2
      {5.444, 7, {26.06, 17.47}, {0.2, 0.2}, 1.327, 1.453, -0.486, 0.2014},     // d6033, gear 2
      {1.762, 6, {16.13, 27.25}, {0.406, 0.244}, 0.804, 1.294, -0.551, 0.0381}, // d1460, gear 1
  };
  for (const Pinion& c : cases) {
    const Tooth t = pinion_tooth(c);
    const Decomposition d = decompose_tooth(t);
    INFO("z " << c.z << ", x " << c.x << ": Q11 at " << d.q11_parameter << ", Q12 at " << d.q12_parameter
              << " of the fillets, patch map quality " << patch_map_quality(d));
    CHECK(patch_map_quality(d) > 0.1);
    check_meshes_from(t, 1, 1);
  }
}

// The sweeps' last fold class (test/robustness/asymmetric_neck_*): asymmetric undercut pinions
// (z 6-7, 24/12.6 and 21.4/12.4 deg) whose right fillet bulges to within about 0.02 mm of the
// axis Y_L. With Q13 on the axis no fillet placement keeps patch D or F from being a sliver
// between c16/c23 and that fillet (maps -0.019 and 0.017): seed 18's design 9794 folded at
// nseg 4-6, seed 19's design 235 at nseg 1-5. Q13 now leaves the axis towards the neck's middle.
TEST_CASE("base mesh: asymmetric pinions whose neck lies off the axis mesh with Q13 moved off it", "[base_mesh]") {
  const Pinion cases[] = {
      {1.886, 7, {24.01, 12.58}, {0.201, 0.201}, 1.149, 1.567, -0.378, 0.0408}, // seed 18 d9794, gear 2
      {0.742, 6, {21.36, 12.44}, {0.132, 0.132}, 0.965, 1.592, -0.21, 0.0},     // seed 19 d235, gear 2
  };
  for (const Pinion& c : cases) {
    const Tooth t = pinion_tooth(c);
    const Decomposition d = decompose_tooth(t);
    INFO("z " << c.z << ": Q13 at (" << d.points[13].x << ", " << d.points[13].y << "), patch map quality "
              << patch_map_quality(d));
    CHECK(d.points[13].x < -0.05 * c.m); // towards the neck's middle, left of the axis
    CHECK(patch_map_quality(d) > 0.15);
    // nseg 1 (one element across a patch) still folds, where the pipeline retries one finer; at
    // nseg 2 the z 6's patch D keeps two elements at 0.02 below P4 (valid, below the shape floor).
    check_meshes_from(t, 2, 3);
  }
}
