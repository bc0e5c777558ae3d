// gearquad quality: the quality summary of any mesh file.
// The gearquad command-line program.
#include "cli_common.h"
#include "report_json.h"
#include "huge_pages.h"
#include "progress.h"

#include "gearquad/argyris.h"
#include "gearquad/error.h"
#include "gearquad/version.h"
#include "gearquad/fe_model.h"
#include "gearquad/fe_results.h"
#include "gearquad/mesh_readers.h"
#include "gearquad/quality.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/mesh_writers.h"
#include "gearquad/section.h"
#include "gearquad/writers.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

namespace gearquad::cli {

int cmd_quality(const std::string& path, bool json, const std::string& elements_csv) {
  const Read_mesh r = read_mesh_file(path);
  if (r.quads.empty())
    throw Error(path + ": no quadrilaterals to measure (" + std::to_string(r.triangles) + " triangles, " +
                std::to_string(r.other) + " other 2D cells); gearquad quality measures 4-node quads and the corners of 8- and 9-node quads");
  std::vector<std::array<Vec2, 4>> quads;
  quads.reserve(r.quads.size());
  for (const auto& q : r.quads) quads.push_back({r.nodes[q[0]], r.nodes[q[1]], r.nodes[q[2]], r.nodes[q[3]]});
  const Quality_summary s = summarize_quality(quads, r.triangles, r.other);
  if (!elements_csv.empty()) {
    std::string out = "element,oddy,scaled_jacobian,min_angle,max_angle,aspect_ratio\n";
    char b[256];
    for (std::size_t i = 0; i < quads.size(); ++i) {
      const Quad_quality q = quad_quality(quads[i]);
      std::snprintf(b, sizeof b, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g\n", i, q.oddy, q.scaled_jacobian, q.min_angle, q.max_angle, q.aspect_ratio);
      out += b;
    }
    write_file_atomic(elements_csv, out);
  }
  if (json) {
    nlohmann::ordered_json j = quality_json(s);
    j["gearquad_version"] = version();
    j["file"] = path;
    j["format"] = r.format;
    j["nodes"] = r.nodes.size();
    j["quadratic"] = r.quadratic;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << path << " (" << r.format << "): " << r.nodes.size() << " nodes, " << s.elements << " quads, "
              << s.triangles << " triangles, " << s.other << " other cells\n"
              << "  Oddy f_O: avg " << s.oddy_avg << ", median " << s.oddy_median << ", max " << s.oddy_max << "\n"
              << "  scaled Jacobian: min " << s.scaled_jacobian_min << ", avg " << s.scaled_jacobian_avg << "\n"
              << "  angles: min " << s.min_angle_min << " deg, max " << s.max_angle_max << " deg; aspect ratio max "
              << s.aspect_ratio_max << "\n  inverted: " << s.inverted << "\n";
    if (s.triangles) std::cout << "  note: " << s.triangles << " triangles are counted but not measured\n";
    if (r.quadratic) std::cout << "  note: " << r.quadratic << " of the quads are second order, measured on their corner nodes\n";
  }
  // An invalid mesh is measured and printed, then reported with its own exit status.
  if (s.inverted > 0) {
    std::cerr << "gearquad: error: " << path << ": the mesh is invalid: " << s.inverted << " inverted elements\n";
    return 3;
  }
  return 0;
}

} // namespace gearquad::cli
