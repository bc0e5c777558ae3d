#include "gearquad/mesh_writers.h"
#include "detail/format.h"
#include "detail/svg_canvas.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <vector>

namespace gearquad {
namespace {

using detail::g17;

// Contiguous 0-based numbering of the live vertices (a refined mesh may hold removed ones).
std::vector<std::size_t> vertex_numbers(const Mesh& m, std::size_t& count) {
  std::vector<std::size_t> num(m.number_of_vertices() + m.number_of_removed_vertices(), 0);
  count = 0;
  for (Vertex_index v : m.vertices()) num[v.idx()] = count++;
  return num;
}

std::array<Vertex_index, 4> quad(const Mesh& m, Face_index f) {
  std::array<Vertex_index, 4> q{};
  int k = 0;
  for (Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) if (k < 4) q[k++] = v;
  return q;
}

// The gq_ maps of a mesh; a mesh from elsewhere is written as if it had the defaults (patch -1,
// level 0, no boundary curves), from a copy, so that the caller's mesh is left as it is.
struct Mapped {
  std::optional<Mesh> copy;
  const Mesh* mesh;
  Gear_maps maps;
  explicit Mapped(const Mesh& m) : mesh(&m) {
    if (auto found = find_gear_maps(m)) { maps = *found; return; }
    copy.emplace(m);
    maps = add_gear_maps(*copy);
    mesh = &*copy;
  }
};

} // namespace

std::string mesh_vtu(const Mesh& m) {
  std::size_t nv = 0;
  const auto num = vertex_numbers(m, nv);
  const Mapped mapped(m);
  const Gear_maps& M = mapped.maps;
  std::string o;
  o.reserve(nv * 60 + m.number_of_faces() * 80);
  o += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  o += "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" + std::to_string(nv) + "\" NumberOfCells=\"" +
       std::to_string(m.number_of_faces()) + "\">\n";
  o += "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (Vertex_index v : m.vertices()) {
    const auto& p = m.point(v);
    o += g17(p.x()) + ' ' + g17(p.y()) + " 0\n";
  }
  o += "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (Face_index f : m.faces()) {
    const auto q = quad(m, f);
    o += std::to_string(num[q[0].idx()]) + ' ' + std::to_string(num[q[1].idx()]) + ' ' +
         std::to_string(num[q[2].idx()]) + ' ' + std::to_string(num[q[3].idx()]) + '\n';
  }
  o += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  std::size_t off = 0;
  for (std::size_t i = 0; i < m.number_of_faces(); ++i) { off += 4; o += std::to_string(off) + '\n'; }
  o += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < m.number_of_faces(); ++i) o += "9\n";
  o += "</DataArray>\n</Cells>\n<CellData Scalars=\"patch\">\n";
  auto int_array = [&](const char* name, const Mesh::Property_map<Face_index, int>& pm) {
    o += std::string("<DataArray type=\"Int32\" Name=\"") + name + "\" format=\"ascii\">\n";
    for (Face_index f : m.faces()) o += std::to_string(pm[f]) + '\n';
    o += "</DataArray>\n";
  };
  int_array("patch", M.patch);
  int_array("tooth", M.tooth);
  int_array("level", M.level);
  int_array("transition", M.transition);
  auto real_array = [&](const char* name, const Mesh::Property_map<Face_index, double>& pm) {
    o += std::string("<DataArray type=\"Float64\" Name=\"") + name + "\" format=\"ascii\">\n";
    for (Face_index f : m.faces()) o += g17(pm[f]) + '\n';
    o += "</DataArray>\n";
  };
  real_array("quality", M.quality);
  // The per-metric maps exist once compute_quality has run; "oddy" repeats f_O under its own name.
  if (const auto Q = find_quality_maps(m)) {
    real_array("oddy", M.quality);
    real_array("scaled_jacobian", Q->scaled_jacobian);
    real_array("min_angle", Q->min_angle);
    real_array("max_angle", Q->max_angle);
    real_array("aspect_ratio", Q->aspect_ratio);
  }
  o += "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return o;
}

std::string mesh_msh(const Mesh& m) {
  std::size_t nv = 0;
  const auto num = vertex_numbers(m, nv);
  const Mapped mapped(m);
  const Gear_maps& M = mapped.maps;
  // Entities: surfaces per tooth, curves per (tooth, boundary curve).
  std::map<int, std::vector<Face_index>> faces_of;
  for (Face_index f : m.faces()) faces_of[M.tooth[f]].push_back(f);
  std::map<std::pair<int, int>, std::vector<Edge_index>> edges_of;
  for (Edge_index e : m.edges())
    if (M.curve[e].curve >= 0 && m.is_border(e)) edges_of[{M.curve[e].tooth, M.curve[e].curve}].push_back(e);
  // Physical groups.
  std::map<std::string, int> phys1, phys2;
  int next_tag = 1;
  auto tag_of = [&](std::map<std::string, int>& pm, const std::string& n) {
    auto it = pm.find(n);
    if (it == pm.end()) it = pm.emplace(n, next_tag++).first;
    return it->second;
  };
  const int gear_tag = tag_of(phys2, "gear");
  std::map<int, std::vector<int>> surf_phys;
  for (auto& kv : faces_of) surf_phys[kv.first] = {gear_tag, tag_of(phys2, "tooth" + std::to_string(kv.first))};
  std::map<std::pair<int, int>, std::vector<int>> curve_phys;
  for (auto& kv : edges_of) {
    const std::string cname = to_string(static_cast<Boundary_curve>(kv.first.second));
    curve_phys[kv.first] = {tag_of(phys1, cname), tag_of(phys1, "tooth" + std::to_string(kv.first.first) + "." + cname)};
  }
  std::string o = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n";
  o += std::to_string(phys1.size() + phys2.size()) + '\n';
  for (auto& kv : phys1) o += "1 " + std::to_string(kv.second) + " \"" + kv.first + "\"\n";
  for (auto& kv : phys2) o += "2 " + std::to_string(kv.second) + " \"" + kv.first + "\"\n";
  o += "$EndPhysicalNames\n$Entities\n0 " + std::to_string(edges_of.size()) + ' ' + std::to_string(faces_of.size()) + " 0\n";
  auto bbox = [&](const std::vector<Vertex_index>& vs) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (auto v : vs) {
      const auto& p = m.point(v);
      x0 = std::min(x0, p.x()); x1 = std::max(x1, p.x()); y0 = std::min(y0, p.y()); y1 = std::max(y1, p.y());
    }
    return g17(x0) + ' ' + g17(y0) + " 0 " + g17(x1) + ' ' + g17(y1) + " 0";
  };
  int ctag = 1;
  std::map<std::pair<int, int>, int> curve_tag;
  for (auto& kv : edges_of) {
    std::vector<Vertex_index> vs;
    for (auto e : kv.second) { vs.push_back(m.vertex(e, 0)); vs.push_back(m.vertex(e, 1)); }
    curve_tag[kv.first] = ctag;
    const auto& ph = curve_phys[kv.first];
    o += std::to_string(ctag++) + ' ' + bbox(vs) + " 2 " + std::to_string(ph[0]) + ' ' + std::to_string(ph[1]) + " 0\n";
  }
  int stag = 1;
  std::map<int, int> surf_tag;
  for (auto& kv : faces_of) {
    std::vector<Vertex_index> vs;
    for (auto f : kv.second) for (auto v : quad(m, f)) vs.push_back(v);
    surf_tag[kv.first] = stag;
    const auto& ph = surf_phys[kv.first];
    o += std::to_string(stag++) + ' ' + bbox(vs) + " 2 " + std::to_string(ph[0]) + ' ' + std::to_string(ph[1]) + " 0\n";
  }
  o += "$EndEntities\n$Nodes\n";
  // All nodes in the first surface's block: gmsh needs each node in one entity only.
  o += "1 " + std::to_string(nv) + " 1 " + std::to_string(nv) + "\n2 1 0 " + std::to_string(nv) + '\n';
  for (std::size_t i = 1; i <= nv; ++i) o += std::to_string(i) + '\n';
  for (Vertex_index v : m.vertices()) {
    const auto& p = m.point(v);
    o += g17(p.x()) + ' ' + g17(p.y()) + " 0\n";
  }
  std::size_t nel = m.number_of_faces();
  for (auto& kv : edges_of) nel += kv.second.size();
  o += "$EndNodes\n$Elements\n" + std::to_string(edges_of.size() + faces_of.size()) + ' ' + std::to_string(nel) +
       " 1 " + std::to_string(nel) + '\n';
  std::size_t el = 1;
  for (auto& kv : edges_of) {
    o += "1 " + std::to_string(curve_tag[kv.first]) + " 1 " + std::to_string(kv.second.size()) + '\n';
    for (auto e : kv.second) {
      // Orient line elements like the faces' boundary (counter-clockwise around the section).
      const auto h = m.halfedge(e, 0);
      const auto hf = m.is_border(h) ? m.opposite(h) : h;
      o += std::to_string(el++) + ' ' + std::to_string(num[m.source(hf).idx()] + 1) + ' ' +
           std::to_string(num[m.target(hf).idx()] + 1) + '\n';
    }
  }
  for (auto& kv : faces_of) {
    o += "2 " + std::to_string(surf_tag[kv.first]) + " 3 " + std::to_string(kv.second.size()) + '\n';
    for (auto f : kv.second) {
      const auto q = quad(m, f);
      o += std::to_string(el++);
      for (auto v : q) o += ' ' + std::to_string(num[v.idx()] + 1);
      o += '\n';
    }
  }
  o += "$EndElements\n";
  return o;
}

std::string mesh_svg(const Mesh& m, const Svg_options& opt) {
  const Mapped mapped(m);
  const Gear_maps& M = mapped.maps;
  std::vector<Vec2> pts;
  for (Vertex_index v : m.vertices()) pts.push_back({m.point(v).x(), m.point(v).y()});
  detail::Svg_canvas cv;
  cv.fit(pts, opt.width_px);
  std::string o = cv.header();
  static const char* patch_fill[8] = {"#8dd3c7", "#ffffb3", "#bebada", "#fb8072",
                                      "#80b1d3", "#fdb462", "#b3de69", "#fccde5"};
  static const char* level_fill[6] = {"#f7fbff", "#c6dbef", "#6baed6", "#2171b5", "#08306b", "#041836"};
  double qmax = 0;
  if (opt.colouring == Svg_colouring::quality)
    for (Face_index f : m.faces()) qmax = std::max(qmax, M.quality[f]);
  const double stroke = std::max(0.2, std::min(1.0, 400.0 / std::sqrt(static_cast<double>(m.number_of_faces()) + 1)));
  for (Face_index f : m.faces()) {
    std::string fill;
    switch (opt.colouring) {
    case Svg_colouring::patch: fill = patch_fill[std::clamp(M.patch[f], 0, 7)]; break;
    case Svg_colouring::level: fill = level_fill[std::clamp(M.level[f], 0, 5)]; break;
    case Svg_colouring::quality: {
      const int g = static_cast<int>(255 * (1.0 - (qmax > 0 ? M.quality[f] / qmax : 0.0)));
      char b[16];
      std::snprintf(b, sizeof b, "#%02x%02x%02x", g, g, g);
      fill = b;
    }
    }
    o += "<polygon fill=\"" + fill + "\" stroke=\"#333\" stroke-width=\"" + detail::Svg_canvas::num(stroke) + "\" points=\"";
    for (auto v : quad(m, f)) {
      const auto& p = m.point(v);
      o += detail::Svg_canvas::num(cv.X(p.x())) + ',' + detail::Svg_canvas::num(cv.Y(p.y())) + ' ';
    }
    o += "\"/>\n";
  }
  if (opt.draw_nodes)
    for (Vertex_index v : m.vertices()) o += cv.dot({m.point(v).x(), m.point(v).y()}, 1.6, "#000");
  if (opt.colouring == Svg_colouring::quality) {
    // Grey scale legend (Fig. 13): darker is more distorted, from 0 to the largest f_O.
    for (int i = 0; i <= 10; ++i) {
      const int g = static_cast<int>(255 * (1.0 - i / 10.0));
      char b[16];
      std::snprintf(b, sizeof b, "#%02x%02x%02x", g, g, g);
      o += "<rect x=\"" + detail::Svg_canvas::num(10 + 18 * i) + "\" y=\"10\" width=\"18\" height=\"12\" fill=\"" + b +
           "\" stroke=\"#333\" stroke-width=\"0.5\"/>\n";
    }
    char t[96];
    std::snprintf(t, sizeof t, "Oddy f_O: 0 .. %.3g", qmax);
    o += std::string("<text x=\"10\" y=\"38\" font-family=\"sans-serif\" font-size=\"13\">") + t + "</text>\n";
  } else if (opt.colouring == Svg_colouring::level) {
    for (int i = 0; i < 6; ++i) {
      o += "<rect x=\"" + detail::Svg_canvas::num(10 + 40 * i) + "\" y=\"10\" width=\"18\" height=\"12\" fill=\"" +
           level_fill[i] + "\" stroke=\"#333\" stroke-width=\"0.5\"/>\n";
      o += "<text x=\"" + detail::Svg_canvas::num(31 + 40 * i) + "\" y=\"21\" font-family=\"sans-serif\" font-size=\"12\">" +
           std::to_string(i) + "</text>\n";
    }
    o += "<text x=\"10\" y=\"38\" font-family=\"sans-serif\" font-size=\"13\">refinement level</text>\n";
  }
  if (opt.colouring == Svg_colouring::patch) {
    // Patch letters at each patch's centroid.
    std::map<std::pair<int, int>, std::pair<Vec2, int>> acc;
    for (Face_index f : m.faces()) {
      Vec2 c;
      for (auto v : quad(m, f)) c += Vec2{m.point(v).x(), m.point(v).y()} * 0.25;
      auto& a = acc[{M.tooth[f], M.patch[f]}];
      a.first += c; a.second++;
    }
    for (auto& kv : acc)
      o += cv.text(kv.second.first / kv.second.second, std::string(1, "ABCDEFGH"[std::clamp(kv.first.second, 0, 7)]),
                   "font-family=\"sans-serif\" font-size=\"16\" text-anchor=\"middle\" fill=\"#000\"");
  }
  return o + "</svg>\n";
}

} // namespace gearquad
