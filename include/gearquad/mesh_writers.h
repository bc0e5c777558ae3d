// gearquad, writers for meshes: VTK XML (.vtu), Gmsh 4.1 (.msh), SVG pictures. Each streams
// into a Sink (an Output_files file, gearquad/writers.h); the mesh_* functions return the
// content as a string instead (small meshes, tests).
#pragma once
#include "gearquad/base_mesh.h"
#include "gearquad/writers.h"

#include <array>
#include <optional>
#include <string>

namespace gearquad {

/// How the .vtu holds its arrays: ASCII DataArrays, or binary appended data
/// (`<AppendedData encoding="raw">`, UInt64 headers), raw or zlib-compressed
/// (vtkZLibDataCompressor, 64 KiB blocks, level 1).
enum class Vtu_encoding { ascii, raw, zlib };
/// True when this build links zlib (Vtu_encoding::zlib available).
bool zlib_available();

/// VTK XML unstructured grid, VTK_QUAD cells, cell data patch, tooth, level, transition,
/// quality and (once compute_quality has run) oddy, scaled_jacobian, min/max_angle, aspect_ratio.
void write_vtu(Sink& out, const Mesh& mesh, Vtu_encoding encoding = Vtu_encoding::raw);
std::string mesh_vtu(const Mesh& mesh, Vtu_encoding encoding = Vtu_encoding::ascii);

/// Gmsh .msh 4.1, ASCII or binary: one surface entity per tooth (physical "gear" and "toothK"),
/// one curve entity per tagged boundary curve of each tooth with physical groups named after the
/// curve ("left_fillet") and after the tooth and curve ("tooth0.left_fillet").
void write_msh(Sink& out, const Mesh& mesh, bool binary = true);
std::string mesh_msh(const Mesh& mesh, bool binary = false);

enum class Svg_colouring { patch, level, quality };
struct Svg_options {
  Svg_colouring colouring = Svg_colouring::patch;
  bool draw_nodes = false;
  double width_px = 1000;
  /// Draw only this part, {x0, y0, x1, y1} in mm (the picture is width_px wide).
  std::optional<std::array<double, 4>> window;
};
/// Elements filled by patch (Fig. 2b), level (Fig. 11) or quality, outlines and optional nodes.
/// Outlines are at most a third of the element's size, so small elements keep their colour.
void write_svg(Sink& out, const Mesh& mesh, const Svg_options& options = {});
std::string mesh_svg(const Mesh& mesh, const Svg_options& options = {});
/// Elements write_svg would draw (all, or those meeting the window).
std::size_t svg_element_count(const Mesh& mesh, const Svg_options& options = {});

} // namespace gearquad
