// Hertz on two discs: the contact set-up of the gear model (rims tied to reference nodes,
// surface-to-surface penalty contact, initial overlap) without the gears.
#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/fe_results.h"
#include "gearquad/mesh_checks.h"

#include <cstdlib>

using namespace gearquad;

namespace {

constexpr double R = 10.2606, S = 1.5, D = 2.0; // disc radius, half arc of the sector, depth

// A graded structured sector of a disc, contact point on +y, fine (0.02 mm) at the contact.
Model_body disc(const std::string& name, Vec2 centre, double angle) {
  const int nt = 80, nr = 30;
  const double a = 2.05, b = 2.05, w = S / R;
  Tooth t;
  t.teeth = 1;
  t.pitch_radius = R;
  t.tip_radius = R;
  t.root_radius = R - D;
  t.rim_radius = R - D;
  t.curves[int(Boundary_curve::right_profile)] = Curve::arc_y({0, 0}, R, -w, w);
  t.curves[int(Boundary_curve::left_profile)] = Curve::arc_y({0, 0}, R, -w, w);
  t.curves[int(Boundary_curve::right_fillet)] = Curve::arc_y({0, 0}, R - 0.5 * D, 0.2 * w, 0.9 * w);
  t.curves[int(Boundary_curve::left_fillet)] = Curve::arc_y({0, 0}, R - 0.5 * D, -0.2 * w, -0.9 * w);
  t.curves[int(Boundary_curve::bottom_rim)] = Curve::arc_y({0, 0}, R - D, -w, w);
  t.curves[int(Boundary_curve::left_rim_side)] = Curve::line(from_polar_y(R, -w), from_polar_y(R - D, -w));
  t.curves[int(Boundary_curve::right_rim_side)] = Curve::line(from_polar_y(R, w), from_polar_y(R - D, w));
  t.curves[int(Boundary_curve::top_land)] = t.curves[int(Boundary_curve::right_profile)];
  Model_body body;
  body.name = name;
  body.section = make_section(t, 1);
  body.pose = {centre, angle};
  Mesh& m = body.mesh;
  Gear_maps M = add_gear_maps(m);
  std::vector<Vertex_index> v((nt + 1) * (nr + 1));
  for (int j = 0; j <= nr; ++j)
    for (int i = 0; i <= nt; ++i) {
      const double u = -1.0 + 2.0 * i / nt, s = S * std::sinh(a * u) / std::sinh(a);
      const double d = D * (std::exp(b * j / nr) - 1.0) / (std::exp(b) - 1.0);
      const double phi = s / R * (1.0) , r = R - d;
      const Vec2 p = to_world(body.pose, from_polar_y(r, phi * w / (S / R)));
      v[j * (nt + 1) + i] = m.add_vertex(Point_3(p.x, p.y, 0));
      Boundary_param bp{0, -1, 0.0};
      if (j == 0) bp = {0, int(Boundary_curve::right_profile), (phi + w) / (2 * w)};
      else if (j == nr) bp = {0, int(Boundary_curve::bottom_rim), (phi + w) / (2 * w)};
      else if (i == 0) bp = {0, int(Boundary_curve::left_rim_side), d / D};
      else if (i == nt) bp = {0, int(Boundary_curve::right_rim_side), d / D};
      M.boundary[v.back() == v[j * (nt + 1) + i] ? v.back() : v[j * (nt + 1) + i]] = bp;
    }
  for (int j = 0; j < nr; ++j)
    for (int i = 0; i < nt; ++i) {
      // (i, j) runs right along the surface and down into the disc: clockwise, so reverse.
      const Vertex_index a0 = v[j * (nt + 1) + i], a1 = v[j * (nt + 1) + i + 1], a2 = v[(j + 1) * (nt + 1) + i + 1],
                         a3 = v[(j + 1) * (nt + 1) + i];
      const Face_index f = m.add_face(a0, a3, a2, a1);
      REQUIRE(f != Mesh::null_face());
      M.tooth[f] = 0;
      M.patch[f] = 0;
    }
  for (Edge_index e : m.edges()) {
    if (!m.is_border(e)) continue;
    const Boundary_param p = M.boundary[m.vertex(e, 0)], q = M.boundary[m.vertex(e, 1)];
    int c = p.curve == q.curve ? p.curve : (p.curve == int(Boundary_curve::right_profile) || q.curve == int(Boundary_curve::right_profile)
                                                ? (p.curve == int(Boundary_curve::right_profile) ? q.curve : p.curve)
                                                : std::max(p.curve, q.curve));
    M.curve[e] = {0, c};
  }
  return body;
}

} // namespace

TEST_CASE("hertz: two discs under a normal force match the line-contact solution", "[fe_model][ccx]") {
  if (std::system("command -v ccx >/dev/null 2>&1") != 0) { WARN("ccx not installed: skipped"); return; }
  Fe_model m;
  m.youngs_modulus = 210000;
  m.poisson_ratio = 0.3;
  m.facewidth = 20;
  m.force_load = true;
  m.force = {0, 4256.7}; // pushes disc 1 up into disc 2
  m.options.penalty = 1e8;
  const double overlap = 5e-4;
  m.body[0] = disc("G1", {0, 0}, 0.0);
  // Disc 2 turned by a fraction of an element so that the two surfaces' nodes do not face each other exactly.
  m.body[1] = disc("G2", {0, 2 * R - overlap}, 3.14159265358979323846 + 0.37 * 0.02 / R);
  m.body[0].rotation_free = true;
  Contact_point cp;
  cp.world = {0, R};
  cp.local1 = cp.local2 = {0, R};
  cp.t1 = cp.t2 = 0.5;
  m.contact.contacts = {cp};
  for (int b = 0; b < 2; ++b) REQUIRE(check_mesh(m.body[b].mesh).inverted == 0);
  const Fe_results r = solve_with_calculix(m, gq_test::temp_dir("discs"));
  INFO("p_max " << r.p_max << " Hertz " << r.hertz.p_max << "; width fit " << r.width_fit << " Hertz " << 2 * r.hertz.half_width);
  CHECK(std::abs(r.hertz.p_max - 1234.4) < 1.0);
  CHECK(std::abs(r.p_max / r.hertz.p_max - 1.0) < 0.03);
  CHECK(std::abs(r.width_fit / (2 * r.hertz.half_width) - 1.0) < 0.1);
  CHECK(std::abs(r.s_at_p_max) < 0.05);
  // The contact force (CalculiX's contact totals) against the applied force, and Hertz at that
  // force. The trapezoid of CalculiX's nodal CPRESS reads high here (5.8 % at 0.02 mm, 11 nodes
  // across the contact): the nodal values at the contact edges are extrapolated from the faces'
  // integration points, so it is kept for comparison only.
  REQUIRE(r.contacts.size() == 1);
  CHECK(std::abs(r.force_balance.relative_error) < 0.005);
  CHECK(r.force_balance.ok);
  CHECK_THAT(r.force_balance.from_contacts, Catch::Matchers::WithinAbs(r.contacts[0].normal_force, 1e-9));
  CHECK(r.contacts[0].pressure_integral > 1.02 * r.contacts[0].normal_force);
  // The force on disc 1's surface pushes it down, against the applied force.
  CHECK(r.contacts[0].force.y < 0);
  CHECK(std::abs(r.contacts[0].force.x) < 1e-3 * r.contacts[0].normal_force);
  CHECK(r.contacts[0].hertz_applies);
  CHECK(std::abs(r.contacts[0].p_max / r.contacts[0].hertz.p_max - 1.0) < 0.03);
}
