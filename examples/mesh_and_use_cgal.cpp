// A C++ user's view: build the paper's tooth section, mesh it, then hand the
// CGAL::Surface_mesh to CGAL's own algorithms and writers.
#include <gearquad/base_mesh.h>
#include <gearquad/geometry.h>
#include <gearquad/section.h>

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/boost/graph/IO/OFF.h>

#include <iostream>

int main(int argc, char** argv) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  gearquad::Rack_gear_params gear;          // defaults: m = 2 mm, z = 30, 20 deg, rho = 0.25 m
  const gearquad::Tooth tooth = gearquad::make_rack_tooth(gear);
  const gearquad::Section section = gearquad::make_section(tooth, 3);
  gearquad::Seeding_options seeding;
  seeding.nseg = 4;
  gearquad::Base_mesh bm = gearquad::make_base_mesh(section, seeding);

  // CGAL on our mesh: triangulate a copy and measure its area with Polygon_mesh_processing.
  gearquad::Mesh tri = bm.mesh;
  PMP::triangulate_faces(tri);
  std::cout << "quads: " << bm.mesh.number_of_faces() << ", triangles: " << tri.number_of_faces()
            << ", area (PMP): " << PMP::area(tri) << " mm^2\n";
  // Our property maps are ordinary Surface_mesh property maps (mesh.h lists them).
  const auto maps = gearquad::find_gear_maps(bm.mesh);
  if (!maps) return 1;
  std::cout << "level of the first face: " << maps->level[*bm.mesh.faces().begin()] << "\n";
  if (argc > 1 && !CGAL::IO::write_OFF(argv[1], bm.mesh)) return 1;
  return 0;
}
