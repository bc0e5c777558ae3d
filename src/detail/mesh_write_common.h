// Internal: what the mesh writers (src/writers/) share: vertex numbering, the gq_ maps of any
// mesh, binary output helpers.
#pragma once
#include "gearquad/mesh_writers.h"
#include "gearquad/error.h"
#include "detail/format.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

namespace gearquad::detail {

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

// The four corners of a face (mesh.h).
inline std::array<Vertex_index, 4> quad(const Mesh& m, Face_index f) { return quad_vertices(m, f); }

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

template <class T> inline void put_bin(Sink& s, T v) { s.write(&v, sizeof v); }

// The points' array is x, y, z doubles, point after point, with every z bitwise +0.0.
inline bool points_are_xy0(const Mesh& m) {
  static_assert(sizeof(Point_3) == 3 * sizeof(double), "Point_3 is three doubles");
  const double* d = reinterpret_cast<const double*>(m.points().data());
  for (Vertex_index v : m.vertices()) {
    const Point_3& p = m.point(v);
    const double* e = d + 3 * static_cast<std::size_t>(v.idx());
    std::uint64_t z;
    std::memcpy(&z, e + 2, sizeof z);
    if (z != 0 || e[0] != p.x() || e[1] != p.y() || !(e[2] == p.z())) return false;
  }
  return true;
}


constexpr const char* byte_order() {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  return "BigEndian";
#else
  return "LittleEndian";
#endif
}

/// Bounding box of mesh points.
struct Bbox {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  void add(const Mesh::Point& p) {
    x0 = std::min(x0, p.x()); x1 = std::max(x1, p.x()); y0 = std::min(y0, p.y()); y1 = std::max(y1, p.y());
  }
};

/// What a writer writes to a Sink, as a string (the sink flushes when it goes).
template <class Write>
std::string written_to_string(Write&& write) {
  std::string out;
  {
    String_sink s(out);
    write(s);
  }
  return out;
}

} // namespace gearquad::detail
