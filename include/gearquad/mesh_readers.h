// gearquad: reading quad meshes written by us or by other tools, for `gearquad quality`.
#pragma once
#include "gearquad/curve.h"

#include <array>
#include <string>
#include <vector>

namespace gearquad {

struct Read_mesh {
  std::vector<Vec2> nodes;
  std::vector<std::array<int, 4>> quads;  ///< 0-based node indices
  std::size_t triangles = 0;              ///< 2D cells with three nodes (counted, not measured)
  std::size_t quadratic = 0;              ///< of the quads, second order (8 or 9 nodes): corners kept
  std::size_t other = 0;                  ///< other 2D cells (second-order triangles, polygons)
  std::string format;
};

/// Reads Gmsh .msh 4.1 or 2.2 ASCII or 4.1 binary, Abaqus/CalculiX .inp (*NODE, *ELEMENT) or
/// VTK XML .vtu (ASCII, or raw appended data, plain or zlib-compressed), by extension.
/// Second-order quads (Gmsh 9/8-node, VTK 23/28, CPE8-type) are kept as their corner quads. Quads are oriented counter-clockwise when the whole mesh runs
/// clockwise (x-y plane seen from -z). Throws Error naming the file and line.
Read_mesh read_mesh_file(const std::string& path);

} // namespace gearquad
