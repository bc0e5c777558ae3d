// Gmsh 4.1 (.msh), ASCII or binary, with physical groups per boundary curve and tooth (mesh_writers.h).
#include "detail/mesh_write_common.h"
#include "detail/svg_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <vector>

namespace gearquad {
using namespace detail;

namespace {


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
    // Faces come tooth by tooth: the list of the previous face's tooth is kept, not looked up.
    std::vector<Face_index>* list = nullptr;
    int list_tooth = 0;
    for (Face_index f : m.faces()) {
      const int t = M.tooth[f];
      if (!list || t != list_tooth) { list = &faces_of[t]; list_tooth = t; }
      list->push_back(f);
    }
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
    // A surface's box from each of its vertices once (most are corners of four of its faces):
    // min and max keep the first of equal values, and a vertex's repeats come after its first
    // use, so the same box. seen[v] is the last surface that added v.
    std::vector<int> seen(m.number_of_vertices() + m.number_of_removed_vertices(), 0);
    int stag = 1;
    for (auto& kv : faces_of) {
      Entity& sf = surfaces[kv.first];
      sf.tag = stag++;
      for (auto f : kv.second)
        for (auto v : quad(m, f))
          if (seen[v.idx()] != sf.tag) { seen[v.idx()] = sf.tag; sf.box.add(m.point(v)); }
      elements += kv.second.size();
    }
  }
};

// One fixed-size binary record straight into the sink's buffer (Sink::reserve): the same bytes
// as Sink::write, with the copy's size known here.
template <class T, std::size_t N> void put_record(Sink& s, const std::array<T, N>& r) {
  char* d = s.reserve(sizeof r);
  std::memcpy(d, r.data(), sizeof r);
  s.advance(d + sizeof r);
}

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
    {
      std::size_t tags[512]; // 4 KB of node tags at a time
      for (std::size_t i = 1; i <= nv;) {
        std::size_t k = 0;
        for (; k < 512 && i <= nv; ++k) tags[k] = i++;
        s.write(tags, k * sizeof tags[0]);
      }
    }
    if (!m.has_garbage() && points_are_xy0(m)) { // the points' array is the records (as in write_vtu)
      s.write(m.points().data(), static_cast<std::size_t>(nv) * 3 * sizeof(double));
    } else {
      for (Vertex_index v : m.vertices()) {
        const auto& p = m.point(v);
        put_record<double, 3>(s, {p.x(), p.y(), 0.0});
      }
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
        put_record<std::size_t, 5>(s, {el++, num(q[0]) + 1, num(q[1]) + 1, num(q[2]) + 1, num(q[3]) + 1});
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
  return written_to_string([&](Sink& s) { write_msh(s, m, binary); });
}

} // namespace gearquad
