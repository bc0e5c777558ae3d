// A CGAL user's workflow with their own geometry:
//   1. a tooth from one's own Point_2 polylines (here: points measured off a rack-generated
//      tooth, as a CMM or a CAD export would give them),
//   2. the geometry model apart from the mesh, and its base mesh,
//   3. refinement inside one's own CGAL::Polygon_2, then a second pass with a level field,
//   4. levels and quality read from the property maps of a const mesh,
//   5. which Polygon_mesh_processing functions are safe on our quads, and triangulating first
//      for those that assume triangles.
// Exits non-zero when a check fails (it runs as a test).
#include <gearquad/cgal_interop.h>
#include <gearquad/mesh_checks.h>
#include <gearquad/quality.h>
#include <gearquad/refinement.h>
#include <gearquad/smoothing.h>

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/boost/graph/helpers.h>

#include <cmath>
#include <iostream>
#include <map>

namespace gq = gearquad;
namespace PMP = CGAL::Polygon_mesh_processing;
using Point_2 = gq::Point_2;

int main() {
  int failures = 0;
  auto check = [&](bool ok, const char* what) {
    std::cout << (ok ? "ok: " : "FAILED: ") << what << "\n";
    failures += !ok;
  };

  // 1. The user's points: 40 per curve, in the order make_profile_tooth expects.
  gq::Rack_gear_params rack;      // m = 2 mm, z = 30, 20 deg
  rack.teeth = 30;
  const gq::Tooth measured_from = gq::make_rack_tooth(rack);
  std::array<std::vector<Point_2>, 5> polylines;
  const gq::Boundary_curve order[5] = {gq::Boundary_curve::left_fillet, gq::Boundary_curve::left_profile,
                                       gq::Boundary_curve::top_land, gq::Boundary_curve::right_profile,
                                       gq::Boundary_curve::right_fillet};
  for (int c = 0; c < 5; ++c) polylines[c] = gq::curve_polyline(measured_from.curve(order[c]), 40);
  gq::Profile_tooth_params params;
  params.teeth = 30;
  const gq::Tooth tooth = gq::make_profile_tooth(gq::profile_points(polylines, "my CMM points"), params);

  // 2. The geometry model (section, decomposition, seeds), then its base mesh.
  gq::Seeding_options seeding;
  seeding.nseg = 2;
  const gq::Gear_model model = gq::make_gear_model(gq::make_section(tooth, 3), seeding);
  const gq::Mesh base = gq::make_base_mesh(model);
  check(CGAL::is_valid_polygon_mesh(base), "base mesh is a valid CGAL polygon mesh");

  // 3. Refinement inside one's own polygon around the pitch point of tooth 0's right flank.
  const gq::Curve& flank = tooth.curve(gq::Boundary_curve::right_profile);
  const bool outward = gq::norm(flank.point(1.0)) > gq::norm(flank.point(0.0));
  double lo = 0, hi = 1;
  for (int i = 0; i < 60; ++i) { // bisection on the radius: the flank point on the pitch circle, r = 30 mm
    const double t = 0.5 * (lo + hi);
    ((gq::norm(flank.point(t)) > 30.0) == outward ? hi : lo) = t;
  }
  const gq::Vec2 pitch = flank.point(0.5 * (lo + hi));
  CGAL::Polygon_2<gq::Kernel> box;
  for (auto d : {std::array<double, 2>{-0.6, -0.6}, {0.6, -0.6}, {0.6, 0.6}, {-0.6, 0.6}})
    box.push_back(Point_2(pitch.x + d[0], pitch.y + d[1]));
  gq::Refinement_options first;
  first.areas = {gq::polygon_area(box, 2, "my box")};
  const gq::Refined_mesh once = gq::refine_locally(model, base, first);

  // A second pass on the refined mesh with a level field of one's own: one level more where a
  // face lies within 0.3 mm of the pitch point. Levels accumulate: the result reaches level 3.
  gq::Refinement_options second;
  second.fields = {[&](const std::array<gq::Vec2, 4>& q) {
    double d = 1e300;
    for (const auto& p : q) d = std::min(d, gq::norm(p - pitch));
    return d < 0.3 ? 3 : 0;
  }};
  gq::Refined_mesh twice = gq::refine_locally(model, once.mesh, second);
  const gq::Validity v = gq::check_mesh(twice.mesh);
  check(v.conformal && v.inverted == 0 && v.hanging_nodes == 0, "refined twice: conformal, no inverted element, no hanging node");

  // Smoothing (§4), boundary nodes sliding along their curves, after all refinement.
  const double before = gq::compute_quality(twice.mesh).oddy_max;
  gq::Smoothing_options smoothing;
  smoothing.boundary = gq::Boundary_motion::slide;
  gq::smooth_oddy(twice.mesh, model.section, smoothing);

  // 4. Levels and quality from the maps (find_gear_maps changes nothing on a const mesh).
  const gq::Quality_summary q = gq::compute_quality(twice.mesh); // adds f:gq_scaled_jacobian, ...
  const gq::Mesh& result = twice.mesh;
  const auto maps = gq::find_gear_maps(result);
  const auto qmaps = gq::find_quality_maps(result);
  check(maps && qmaps, "gq_ maps and quality maps found");
  std::map<int, int> by_level;
  double worst = 0, sj_min = 1;
  for (gq::Face_index f : result.faces()) {
    ++by_level[maps->level[f]];
    worst = std::max(worst, maps->quality[f]);
    sj_min = std::min(sj_min, qmaps->scaled_jacobian[f]);
  }
  std::cout << result.number_of_faces() << " quads (f_O max " << before << " before smoothing); by level:";
  for (auto [level, n] : by_level) std::cout << " " << level << ":" << n;
  std::cout << "; f_O max " << worst << " (summary " << q.oddy_max << "), min scaled Jacobian " << sj_min << "\n";
  check(by_level.rbegin()->first == 3, "the second pass reached level 3");
  check(q.oddy_max < before && q.inverted == 0, "smoothing lowered the worst f_O and inverted nothing");

  // 5. CGAL on the quads. Safe: validity, borders, connected components, bounding box, IO.
  std::vector<gq::Halfedge_index> border;
  PMP::border_halfedges(faces(result), result, std::back_inserter(border));
  gq::Mesh copy = result; // connected_components writes a face map: on a copy, the result stays as it is
  auto comp = copy.add_property_map<gq::Face_index, std::size_t>("f:component", 0).first;
  const std::size_t components = PMP::connected_components(copy, comp);
  check(components == 1 && !border.empty(), "borders and connected components work on quads");
  // Assumes triangles: PMP::area on quads counts one triangle per face (about half the area).
  const double quad_area_pmp = PMP::area(result);
  gq::Mesh tri = result;
  PMP::triangulate_faces(tri);
  const double tri_area = PMP::area(tri), exact_area = gq::mesh_area(result);
  std::cout << "area: PMP on quads " << quad_area_pmp << " (wrong), PMP after triangulate_faces " << tri_area
            << ", gearquad mesh_area " << exact_area << " mm^2\n";
  check(std::abs(tri_area - exact_area) < 1e-9 * exact_area, "area after triangulating equals the quad area");
  check(quad_area_pmp < 0.75 * exact_area, "PMP::area on quads is not the area (triangulate first)");
  return failures == 0 ? 0 : 1;
}
