#include "gearquad/mesh_writers.h"
#include "gearquad/error.h"
#include "detail/format.h"
#include "detail/svg_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <vector>

#ifdef GEARQUAD_HAVE_ZLIB
#include <zlib.h>
#endif

namespace gearquad {
namespace {

using detail::Text;

// Contiguous 0-based numbering of the live vertices (a refined mesh may hold removed ones).
struct Numbering {
  std::vector<std::uint64_t> num; // empty: the identity (no removed vertices)
  std::uint64_t count = 0;
  explicit Numbering(const Mesh& m) {
    count = m.number_of_vertices();
    if (m.number_of_removed_vertices() == 0) return;
    num.assign(m.number_of_vertices() + m.number_of_removed_vertices(), 0);
    std::uint64_t c = 0;
    for (Vertex_index v : m.vertices()) num[v.idx()] = c++;
  }
  std::uint64_t operator()(Vertex_index v) const { return num.empty() ? v.idx() : num[v.idx()]; }
};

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

template <class T> void put_bin(Sink& s, T v) { s.write(&v, sizeof v); }

constexpr const char* byte_order() {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  return "BigEndian";
#else
  return "LittleEndian";
#endif
}

// One array of the .vtu's appended data: UInt64 byte count then the bytes (raw), or the
// vtkZLibDataCompressor block header then the compressed blocks (zlib; the header's
// compressed sizes are patched in at the end).
class Appended_array {
public:
  static constexpr std::size_t block = std::size_t(1) << 16;
  Appended_array(Sink& s, bool zlib, std::uint64_t nbytes) : s_(s), zlib_(zlib), nbytes_(nbytes) {
    start_ = s.position();
    if (!zlib_) { put_bin<std::uint64_t>(s, nbytes); return; }
    const std::uint64_t nblocks = (nbytes + block - 1) / block;
    put_bin<std::uint64_t>(s, nblocks);
    put_bin<std::uint64_t>(s, block);
    put_bin<std::uint64_t>(s, nbytes % block);
    sizes_pos_ = s.position();
    for (std::uint64_t i = 0; i < nblocks; ++i) put_bin<std::uint64_t>(s, 0);
    stage_.resize(block);
  }
  template <class T> void put(T v) {
    if (!zlib_) { s_.write(&v, sizeof v); written_ += sizeof v; return; }
    if (used_ + sizeof v > block) emit_block();
    std::memcpy(stage_.data() + used_, &v, sizeof v);
    used_ += sizeof v;
  }
  /// Offset of this array in the appended data, given where the data started.
  std::uint64_t finish() {
    if (zlib_) {
      if (used_) emit_block();
      if (!sizes_.empty()) s_.patch(sizes_pos_, sizes_.data(), sizes_.size() * sizeof sizes_[0]);
    }
    if (written_ != nbytes_) throw Error("internal: .vtu array of " + std::to_string(nbytes_) + " bytes got " + std::to_string(written_));
    return start_;
  }

private:
  void emit_block() {
#ifdef GEARQUAD_HAVE_ZLIB
    uLongf n = compressBound(static_cast<uLong>(block));
    zbuf_.resize(n);
    if (compress2(reinterpret_cast<Bytef*>(zbuf_.data()), &n, reinterpret_cast<const Bytef*>(stage_.data()),
                  static_cast<uLong>(used_), 1) != Z_OK)
      throw Error("zlib compression failed");
    s_.write(zbuf_.data(), n);
    sizes_.push_back(n);
#endif
    written_ += used_;
    used_ = 0;
  }
  Sink& s_;
  bool zlib_;
  std::uint64_t nbytes_, written_ = 0, start_ = 0, sizes_pos_ = 0;
  std::vector<char> stage_, zbuf_;
  std::size_t used_ = 0;
  std::vector<std::uint64_t> sizes_;
};

} // namespace

bool zlib_available() {
#ifdef GEARQUAD_HAVE_ZLIB
  return true;
#else
  return false;
#endif
}

void write_vtu(Sink& s, const Mesh& m, Vtu_encoding enc) {
  if (enc == Vtu_encoding::zlib && !zlib_available())
    throw Error("compressed .vtu needs zlib: this gearquad was built without it (install zlib1g-dev and rebuild)");
  const Numbering num(m);
  const Mapped mapped(m);
  const Gear_maps& M = mapped.maps;
  const std::uint64_t nv = num.count, nf = m.number_of_faces();
  std::vector<std::pair<const char*, Mesh::Property_map<Face_index, int>>> ints = {
      {"patch", M.patch}, {"tooth", M.tooth}, {"level", M.level}, {"transition", M.transition}};
  std::vector<std::pair<const char*, Mesh::Property_map<Face_index, double>>> reals = {{"quality", M.quality}};
  // The per-metric maps exist once compute_quality has run; "oddy" repeats f_O under its own name.
  if (const auto Q = find_quality_maps(m)) {
    reals.push_back({"oddy", M.quality});
    reals.push_back({"scaled_jacobian", Q->scaled_jacobian});
    reals.push_back({"min_angle", Q->min_angle});
    reals.push_back({"max_angle", Q->max_angle});
    reals.push_back({"aspect_ratio", Q->aspect_ratio});
  }
  Text o{s};
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"" << byte_order()
    << "\" header_type=\"UInt64\"" << (enc == Vtu_encoding::zlib ? " compressor=\"vtkZLibDataCompressor\"" : "") << ">\n";
  o << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"";
  o.i(nv) << "\" NumberOfCells=\"";
  o.i(nf) << "\">\n";

  if (enc == Vtu_encoding::ascii) {
    o << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (Vertex_index v : m.vertices()) {
      const auto& p = m.point(v);
      o.num(p.x()) << ' ';
      o.num(p.y()) << " 0\n";
    }
    o << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (Face_index f : m.faces()) {
      const auto q = quad(m, f);
      o.i(num(q[0])) << ' ';
      o.i(num(q[1])) << ' ';
      o.i(num(q[2])) << ' ';
      o.i(num(q[3])) << '\n';
    }
    o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::uint64_t i = 1; i <= nf; ++i) o.i(4 * i) << '\n';
    o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::uint64_t i = 0; i < nf; ++i) o << "9\n";
    o << "</DataArray>\n</Cells>\n<CellData Scalars=\"patch\">\n";
    for (auto& a : ints) {
      o << "<DataArray type=\"Int32\" Name=\"" << a.first << "\" format=\"ascii\">\n";
      for (Face_index f : m.faces()) o.i(a.second[f]) << '\n';
      o << "</DataArray>\n";
    }
    for (auto& a : reals) {
      o << "<DataArray type=\"Float64\" Name=\"" << a.first << "\" format=\"ascii\">\n";
      for (Face_index f : m.faces()) o.num(a.second[f]) << '\n';
      o << "</DataArray>\n";
    }
    o << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    return;
  }

  // Appended binary data. Raw: the offsets are known now; zlib: placeholders patched later.
  const bool z = enc == Vtu_encoding::zlib;
  std::vector<std::uint64_t> nbytes = {nv * 24, nf * 32, nf * 8, nf};
  for (std::size_t i = 0; i < ints.size(); ++i) nbytes.push_back(nf * 4);
  for (std::size_t i = 0; i < reals.size(); ++i) nbytes.push_back(nf * 8);
  std::vector<std::uint64_t> placeholder_pos;
  std::uint64_t raw_offset = 0;
  std::size_t k = 0;
  auto attrs = [&](const char* type, const char* name, int comps) {
    o << "<DataArray type=\"" << type << '"';
    if (name) o << " Name=\"" << name << '"';
    if (comps > 1) o << " NumberOfComponents=\"" << char('0' + comps) << '"';
    o << " format=\"appended\" offset=\"";
    if (z) {
      placeholder_pos.push_back(s.position());
      o << "00000000000000000000";
    } else {
      o.i(raw_offset);
      raw_offset += 8 + nbytes[k];
    }
    ++k;
    o << "\"/>\n";
  };
  o << "<Points>\n";
  attrs("Float64", nullptr, 3);
  o << "</Points>\n<Cells>\n";
  attrs("Int64", "connectivity", 1);
  attrs("Int64", "offsets", 1);
  attrs("UInt8", "types", 1);
  o << "</Cells>\n<CellData Scalars=\"patch\">\n";
  for (auto& a : ints) attrs("Int32", a.first, 1);
  for (auto& a : reals) attrs("Float64", a.first, 1);
  o << "</CellData>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
  const std::uint64_t data_start = s.position();
  std::vector<std::uint64_t> starts;
  k = 0;
  {
    Appended_array a(s, z, nbytes[k++]);
    for (Vertex_index v : m.vertices()) {
      const auto& p = m.point(v);
      a.put(p.x()); a.put(p.y()); a.put(0.0);
    }
    starts.push_back(a.finish());
  }
  {
    Appended_array a(s, z, nbytes[k++]);
    for (Face_index f : m.faces())
      for (Vertex_index v : quad(m, f)) a.put(static_cast<std::int64_t>(num(v)));
    starts.push_back(a.finish());
  }
  {
    Appended_array a(s, z, nbytes[k++]);
    for (std::uint64_t i = 1; i <= nf; ++i) a.put(static_cast<std::int64_t>(4 * i));
    starts.push_back(a.finish());
  }
  {
    Appended_array a(s, z, nbytes[k++]);
    for (std::uint64_t i = 0; i < nf; ++i) a.put(static_cast<std::uint8_t>(9));
    starts.push_back(a.finish());
  }
  for (auto& ia : ints) {
    Appended_array a(s, z, nbytes[k++]);
    for (Face_index f : m.faces()) a.put(static_cast<std::int32_t>(ia.second[f]));
    starts.push_back(a.finish());
  }
  for (auto& ra : reals) {
    Appended_array a(s, z, nbytes[k++]);
    for (Face_index f : m.faces()) a.put(static_cast<double>(ra.second[f]));
    starts.push_back(a.finish());
  }
  o << "\n</AppendedData>\n</VTKFile>\n";
  if (z)
    for (std::size_t i = 0; i < placeholder_pos.size(); ++i) {
      char b[24];
      std::snprintf(b, sizeof b, "%020llu", static_cast<unsigned long long>(starts[i] - data_start));
      s.patch(placeholder_pos[i], b, 20);
    }
}

std::string mesh_vtu(const Mesh& m, Vtu_encoding enc) {
  std::string out;
  {
    String_sink s(out);
    write_vtu(s, m, enc);
  }
  return out;
}

namespace {

struct Bbox {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  void add(const Mesh::Point& p) {
    x0 = std::min(x0, p.x()); x1 = std::max(x1, p.x()); y0 = std::min(y0, p.y()); y1 = std::max(y1, p.y());
  }
};

// Entities and physical groups of the .msh: surfaces per tooth, curves per (tooth, boundary curve).
struct Msh_layout {
  struct Entity {
    int tag = 0;
    Bbox box;
    std::array<int, 2> phys{};
  };
  std::map<int, std::vector<Face_index>> faces_of;
  std::map<std::pair<int, int>, std::vector<Edge_index>> edges_of;
  std::map<std::string, int> phys1, phys2;
  std::map<std::pair<int, int>, Entity> curves;
  std::map<int, Entity> surfaces;
  std::size_t elements = 0;

  explicit Msh_layout(const Mesh& m) {
    const Mapped mapped(m);
  const Gear_maps& M = mapped.maps;
    for (Face_index f : m.faces()) faces_of[M.tooth[f]].push_back(f);
    for (Edge_index e : m.edges())
      if (M.curve[e].curve >= 0 && m.is_border(e)) edges_of[{M.curve[e].tooth, M.curve[e].curve}].push_back(e);
    int next_tag = 1;
    auto tag_of = [&](std::map<std::string, int>& pm, const std::string& n) {
      auto it = pm.find(n);
      if (it == pm.end()) it = pm.emplace(n, next_tag++).first;
      return it->second;
    };
    const int gear_tag = tag_of(phys2, "gear");
    for (auto& kv : faces_of) surfaces[kv.first].phys = {gear_tag, tag_of(phys2, "tooth" + std::to_string(kv.first))};
    for (auto& kv : edges_of) {
      const std::string cname = to_string(static_cast<Boundary_curve>(kv.first.second));
      curves[kv.first].phys = {tag_of(phys1, cname), tag_of(phys1, "tooth" + std::to_string(kv.first.first) + "." + cname)};
    }
    int ctag = 1;
    for (auto& kv : edges_of) {
      Entity& c = curves[kv.first];
      c.tag = ctag++;
      for (auto e : kv.second) { c.box.add(m.point(m.vertex(e, 0))); c.box.add(m.point(m.vertex(e, 1))); }
      elements += kv.second.size();
    }
    int stag = 1;
    for (auto& kv : faces_of) {
      Entity& sf = surfaces[kv.first];
      sf.tag = stag++;
      for (auto f : kv.second) for (auto v : quad(m, f)) sf.box.add(m.point(v));
      elements += kv.second.size();
    }
  }
};

// Line elements oriented like the faces' boundary (counter-clockwise around the section).
std::pair<Vertex_index, Vertex_index> boundary_edge(const Mesh& m, Edge_index e) {
  const auto h = m.halfedge(e, 0);
  const auto hf = m.is_border(h) ? m.opposite(h) : h;
  return {m.source(hf), m.target(hf)};
}

} // namespace

void write_msh(Sink& s, const Mesh& m, bool binary) {
  const Numbering num(m);
  const std::uint64_t nv = num.count;
  const Msh_layout L(m);
  Text o{s};
  o << "$MeshFormat\n4.1 " << (binary ? "1" : "0") << " 8\n";
  if (binary) { put_bin<int>(s, 1); o << '\n'; }
  o << "$EndMeshFormat\n$PhysicalNames\n";
  o.i(L.phys1.size() + L.phys2.size()) << '\n';
  for (auto& kv : L.phys1) { o << "1 "; o.i(kv.second) << " \"" << kv.first << "\"\n"; }
  for (auto& kv : L.phys2) { o << "2 "; o.i(kv.second) << " \"" << kv.first << "\"\n"; }
  o << "$EndPhysicalNames\n$Entities\n";
  const std::size_t nblocks = L.edges_of.size() + L.faces_of.size();
  if (binary) {
    for (std::size_t v : {std::size_t(0), L.curves.size(), L.surfaces.size(), std::size_t(0)}) put_bin<std::size_t>(s, v);
    auto entity = [&](const Msh_layout::Entity& e) {
      put_bin<int>(s, e.tag);
      for (double v : {e.box.x0, e.box.y0, 0.0, e.box.x1, e.box.y1, 0.0}) put_bin<double>(s, v);
      put_bin<std::size_t>(s, 2);
      put_bin<int>(s, e.phys[0]); put_bin<int>(s, e.phys[1]);
      put_bin<std::size_t>(s, 0); // no bounding entities
    };
    for (auto& kv : L.curves) entity(kv.second);
    for (auto& kv : L.surfaces) entity(kv.second);
    o << "\n$EndEntities\n$Nodes\n";
    // All nodes in the first surface's block: gmsh needs each node in one entity only.
    for (std::size_t v : {std::size_t(1), std::size_t(nv), std::size_t(1), std::size_t(nv)}) put_bin<std::size_t>(s, v);
    put_bin<int>(s, 2); put_bin<int>(s, 1); put_bin<int>(s, 0); put_bin<std::size_t>(s, nv);
    for (std::size_t i = 1; i <= nv; ++i) put_bin<std::size_t>(s, i);
    for (Vertex_index v : m.vertices()) {
      const auto& p = m.point(v);
      const double xyz[3] = {p.x(), p.y(), 0.0};
      s.write(xyz, sizeof xyz);
    }
    o << "\n$EndNodes\n$Elements\n";
    for (std::size_t v : {nblocks, L.elements, std::size_t(1), L.elements}) put_bin<std::size_t>(s, v);
    std::size_t el = 1;
    for (auto& kv : L.edges_of) {
      put_bin<int>(s, 1); put_bin<int>(s, L.curves.at(kv.first).tag); put_bin<int>(s, 1); put_bin<std::size_t>(s, kv.second.size());
      for (auto e : kv.second) {
        const auto st = boundary_edge(m, e);
        const std::size_t r[3] = {el++, num(st.first) + 1, num(st.second) + 1};
        s.write(r, sizeof r);
      }
    }
    for (auto& kv : L.faces_of) {
      put_bin<int>(s, 2); put_bin<int>(s, L.surfaces.at(kv.first).tag); put_bin<int>(s, 3); put_bin<std::size_t>(s, kv.second.size());
      for (auto f : kv.second) {
        const auto q = quad(m, f);
        const std::size_t r[5] = {el++, num(q[0]) + 1, num(q[1]) + 1, num(q[2]) + 1, num(q[3]) + 1};
        s.write(r, sizeof r);
      }
    }
    o << "\n$EndElements\n";
    return;
  }
  o << "0 ";
  o.i(L.curves.size()) << ' ';
  o.i(L.surfaces.size()) << " 0\n";
  auto entity = [&](const Msh_layout::Entity& e) {
    o.i(e.tag) << ' ';
    o.num(e.box.x0) << ' ';
    o.num(e.box.y0) << " 0 ";
    o.num(e.box.x1) << ' ';
    o.num(e.box.y1) << " 0 2 ";
    o.i(e.phys[0]) << ' ';
    o.i(e.phys[1]) << " 0\n";
  };
  for (auto& kv : L.curves) entity(kv.second);
  for (auto& kv : L.surfaces) entity(kv.second);
  o << "$EndEntities\n$Nodes\n1 ";
  // All nodes in the first surface's block: gmsh needs each node in one entity only.
  o.i(nv) << " 1 ";
  o.i(nv) << "\n2 1 0 ";
  o.i(nv) << '\n';
  for (std::uint64_t i = 1; i <= nv; ++i) o.i(i) << '\n';
  for (Vertex_index v : m.vertices()) {
    const auto& p = m.point(v);
    o.num(p.x()) << ' ';
    o.num(p.y()) << " 0\n";
  }
  o << "$EndNodes\n$Elements\n";
  o.i(nblocks) << ' ';
  o.i(L.elements) << " 1 ";
  o.i(L.elements) << '\n';
  std::size_t el = 1;
  for (auto& kv : L.edges_of) {
    o << "1 ";
    o.i(L.curves.at(kv.first).tag) << " 1 ";
    o.i(kv.second.size()) << '\n';
    for (auto e : kv.second) {
      const auto st = boundary_edge(m, e);
      o.i(el++) << ' ';
      o.i(num(st.first) + 1) << ' ';
      o.i(num(st.second) + 1) << '\n';
    }
  }
  for (auto& kv : L.faces_of) {
    o << "2 ";
    o.i(L.surfaces.at(kv.first).tag) << " 3 ";
    o.i(kv.second.size()) << '\n';
    for (auto f : kv.second) {
      o.i(el++);
      for (auto v : quad(m, f)) { o << ' '; o.i(num(v) + 1); }
      o << '\n';
    }
  }
  o << "$EndElements\n";
}

std::string mesh_msh(const Mesh& m, bool binary) {
  std::string out;
  {
    String_sink s(out);
    write_msh(s, m, binary);
  }
  return out;
}

namespace {

bool in_window(const Mesh& m, Face_index f, const std::array<double, 4>& w) {
  Bbox b;
  for (auto v : quad(m, f)) b.add(m.point(v));
  return b.x1 >= w[0] && b.x0 <= w[2] && b.y1 >= w[1] && b.y0 <= w[3];
}

std::array<double, 4> checked_window(const std::array<double, 4>& w) {
  if (!(w[2] > w[0]) || !(w[3] > w[1]))
    throw Error("SVG window " + detail::g17(w[0]) + "," + detail::g17(w[1]) + "," + detail::g17(w[2]) + "," +
                detail::g17(w[3]) + ": give x0,y0,x1,y1 with x1 > x0 and y1 > y0 (mm)");
  return w;
}

} // namespace

std::size_t svg_element_count(const Mesh& m, const Svg_options& opt) {
  if (!opt.window) return m.number_of_faces();
  const auto w = checked_window(*opt.window);
  std::size_t n = 0;
  for (Face_index f : m.faces()) n += in_window(m, f, w);
  return n;
}

void write_svg(Sink& s, const Mesh& m, const Svg_options& opt) {
  const Mapped mapped(m);
  const Gear_maps& M = mapped.maps;
  detail::Svg_canvas cv;
  if (opt.window) {
    const auto w = checked_window(*opt.window);
    cv.fit({{w[0], w[1]}, {w[2], w[3]}}, opt.width_px, 0.0);
  } else {
    std::vector<Vec2> pts;
    pts.reserve(m.number_of_vertices());
    for (Vertex_index v : m.vertices()) pts.push_back({m.point(v).x(), m.point(v).y()});
    cv.fit(pts, opt.width_px);
  }
  auto drawn = [&](Face_index f) { return !opt.window || in_window(m, f, *opt.window); };
  Text o{s};
  o << cv.header();
  static const char* patch_fill[8] = {"#8dd3c7", "#ffffb3", "#bebada", "#fb8072",
                                      "#80b1d3", "#fdb462", "#b3de69", "#fccde5"};
  static const char* level_fill[6] = {"#f7fbff", "#c6dbef", "#6baed6", "#2171b5", "#08306b", "#041836"};
  double qmax = 0;
  if (opt.colouring == Svg_colouring::quality)
    for (Face_index f : m.faces()) qmax = std::max(qmax, M.quality[f]);
  // Outline width from the number of elements drawn, at most a third of each element's size.
  const std::size_t ndrawn = opt.window ? svg_element_count(m, opt) : m.number_of_faces();
  const double stroke = std::max(0.2, std::min(1.0, 400.0 / std::sqrt(static_cast<double>(ndrawn) + 1)));
  auto px = [&](double v) { char* p = s.reserve(40); s.advance(detail::fixed(p, v, 2)); };
  for (Face_index f : m.faces()) {
    if (!drawn(f)) continue;
    char grey[8];
    const char* fill = "";
    switch (opt.colouring) {
    case Svg_colouring::patch: fill = patch_fill[std::clamp(M.patch[f], 0, 7)]; break;
    case Svg_colouring::level: fill = level_fill[std::clamp(M.level[f], 0, 5)]; break;
    case Svg_colouring::quality: {
      const int g = static_cast<int>(255 * (1.0 - (qmax > 0 ? M.quality[f] / qmax : 0.0)));
      std::snprintf(grey, sizeof grey, "#%02x%02x%02x", g, g, g);
      fill = grey;
    }
    }
    const auto q = quad(m, f);
    // The outline is at most a third of the element's size in pixels.
    double area = 0;
    for (int k = 0; k < 4; ++k) {
      const auto &a = m.point(q[k]), &b = m.point(q[(k + 1) % 4]);
      area += a.x() * b.y() - a.y() * b.x();
    }
    const double size_px = std::sqrt(std::abs(area) / 2) * cv.scale;
    o << "<polygon fill=\"" << fill << "\" stroke=\"#333\" stroke-width=\"";
    px(std::min(stroke, size_px / 3));
    o << "\" points=\"";
    for (auto v : q) {
      const auto& p = m.point(v);
      px(cv.X(p.x()));
      o << ',';
      px(cv.Y(p.y()));
      o << ' ';
    }
    o << "\"/>\n";
  }
  if (opt.draw_nodes)
    for (Vertex_index v : m.vertices()) {
      const auto& p = m.point(v);
      if (opt.window && !(p.x() >= (*opt.window)[0] && p.x() <= (*opt.window)[2] && p.y() >= (*opt.window)[1] &&
                          p.y() <= (*opt.window)[3]))
        continue;
      o << cv.dot({p.x(), p.y()}, 1.6, "#000");
    }
  if (opt.colouring == Svg_colouring::quality) {
    // Grey scale legend (Fig. 13): darker is more distorted, from 0 to the largest f_O.
    for (int i = 0; i <= 10; ++i) {
      const int g = static_cast<int>(255 * (1.0 - i / 10.0));
      char b[16];
      std::snprintf(b, sizeof b, "#%02x%02x%02x", g, g, g);
      o << "<rect x=\"" << detail::Svg_canvas::num(10 + 18 * i) << "\" y=\"10\" width=\"18\" height=\"12\" fill=\"" << b
        << "\" stroke=\"#333\" stroke-width=\"0.5\"/>\n";
    }
    char t[96];
    std::snprintf(t, sizeof t, "Oddy f_O: 0 .. %.3g", qmax);
    o << "<text x=\"10\" y=\"38\" font-family=\"sans-serif\" font-size=\"13\">" << t << "</text>\n";
  } else if (opt.colouring == Svg_colouring::level) {
    for (int i = 0; i < 6; ++i) {
      o << "<rect x=\"" << detail::Svg_canvas::num(10 + 40 * i) << "\" y=\"10\" width=\"18\" height=\"12\" fill=\""
        << level_fill[i] << "\" stroke=\"#333\" stroke-width=\"0.5\"/>\n";
      o << "<text x=\"" << detail::Svg_canvas::num(31 + 40 * i) << "\" y=\"21\" font-family=\"sans-serif\" font-size=\"12\">"
        << std::to_string(i) << "</text>\n";
    }
    o << "<text x=\"10\" y=\"38\" font-family=\"sans-serif\" font-size=\"13\">refinement level</text>\n";
  }
  if (opt.colouring == Svg_colouring::patch) {
    // Patch letters at each patch's centroid.
    std::map<std::pair<int, int>, std::pair<Vec2, int>> acc;
    for (Face_index f : m.faces()) {
      if (!drawn(f)) continue;
      Vec2 c;
      for (auto v : quad(m, f)) c += Vec2{m.point(v).x(), m.point(v).y()} * 0.25;
      auto& a = acc[{M.tooth[f], M.patch[f]}];
      a.first += c; a.second++;
    }
    for (auto& kv : acc)
      o << cv.text(kv.second.first / kv.second.second, std::string(1, "ABCDEFGH"[std::clamp(kv.first.second, 0, 7)]),
                   "font-family=\"sans-serif\" font-size=\"16\" text-anchor=\"middle\" fill=\"#000\"");
  }
  o << "</svg>\n";
}

std::string mesh_svg(const Mesh& m, const Svg_options& opt) {
  std::string out;
  {
    String_sink s(out);
    write_svg(s, m, opt);
  }
  return out;
}

} // namespace gearquad
