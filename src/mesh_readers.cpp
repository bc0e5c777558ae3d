#include "gearquad/mesh_readers.h"
#include "gearquad/error.h"
#include "detail/binary_readers.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <unordered_map>

namespace gearquad {
namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct Lines {
  std::ifstream in;
  std::string path;
  int no = 0;
  explicit Lines(const std::string& p) : in(p), path(p) {
    if (!in) throw Error("cannot open mesh file '" + p + "'");
  }
  bool next(std::string& l) {
    if (!std::getline(in, l)) return false;
    ++no;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    return true;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(path + ":" + std::to_string(no) + ": " + what);
  }
};

void add_cell(Read_mesh& r, const std::vector<long>& nodes, std::unordered_map<long, int>& index, Lines& L) {
  std::vector<int> ids;
  for (long n : nodes) {
    const auto it = index.find(n);
    if (it == index.end()) L.fail("element refers to node " + std::to_string(n) + ", which is not defined");
    ids.push_back(it->second);
  }
  if (ids.size() == 4) r.quads.push_back({ids[0], ids[1], ids[2], ids[3]});
  else if (ids.size() == 3) ++r.triangles;
  else ++r.other;
}

Read_mesh read_msh(const std::string& path) {
  Lines L(path);
  Read_mesh r;
  std::unordered_map<long, int> index;
  std::string l;
  double version = 0;
  while (L.next(l)) {
    if (l == "$MeshFormat") {
      if (!L.next(l)) L.fail("truncated $MeshFormat");
      std::istringstream s(l);
      int type = 0;
      s >> version >> type;
      if (type == 1) return detail::read_msh_binary(path);
      if (type != 0) L.fail("unknown .msh file-type " + std::to_string(type));
      if (version < 2.0 || version >= 5.0) L.fail("unsupported .msh version " + std::to_string(version));
      r.format = version >= 4.0 ? "msh4" : "msh2";
    } else if (l == "$Nodes") {
      if (!L.next(l)) L.fail("truncated $Nodes");
      std::istringstream h(l);
      if (version >= 4.0) {
        long blocks, n, lo, hi;
        if (!(h >> blocks >> n >> lo >> hi)) L.fail("bad $Nodes header");
        for (long b = 0; b < blocks; ++b) {
          if (!L.next(l)) L.fail("truncated $Nodes");
          std::istringstream bh(l);
          int dim, tag, param;
          long cnt;
          if (!(bh >> dim >> tag >> param >> cnt) || cnt < 0) L.fail("bad node block header");
          std::vector<long> tags; // grown line by line: a count the file cannot hold ends in "truncated"
          for (long i = 0; i < cnt; ++i) {
            if (!L.next(l)) L.fail("truncated node tags");
            std::istringstream t(l);
            long v;
            if (!(t >> v)) L.fail("a node tag must be an integer: '" + l + "'");
            tags.push_back(v);
          }
          for (long i = 0; i < cnt; ++i) {
            if (!L.next(l)) L.fail("truncated node coordinates");
            std::istringstream c(l);
            double x, y, z;
            if (!(c >> x >> y >> z)) L.fail("bad node coordinates");
            index[tags[i]] = static_cast<int>(r.nodes.size());
            r.nodes.push_back({x, y});
          }
        }
      } else {
        long n;
        if (!(h >> n)) L.fail("bad $Nodes header");
        for (long i = 0; i < n; ++i) {
          if (!L.next(l)) L.fail("truncated $Nodes");
          std::istringstream c(l);
          long id;
          double x, y, z;
          if (!(c >> id >> x >> y >> z)) L.fail("bad node line");
          index[id] = static_cast<int>(r.nodes.size());
          r.nodes.push_back({x, y});
        }
      }
    } else if (l == "$Elements") {
      if (!L.next(l)) L.fail("truncated $Elements");
      std::istringstream h(l);
      auto nodes_of = [](int type) {
        switch (type) { case 2: return 3; case 3: return 4; case 9: return 6; case 10: return 9; case 16: return 8; default: return -1; }
      };
      if (version >= 4.0) {
        long blocks, n, lo, hi;
        if (!(h >> blocks >> n >> lo >> hi)) L.fail("bad $Elements header");
        for (long b = 0; b < blocks; ++b) {
          if (!L.next(l)) L.fail("truncated $Elements");
          std::istringstream bh(l);
          int dim, tag, type;
          long cnt;
          if (!(bh >> dim >> tag >> type >> cnt)) L.fail("bad element block header");
          for (long i = 0; i < cnt; ++i) {
            if (!L.next(l)) L.fail("truncated element block");
            if (dim != 2) continue;
            std::istringstream c(l);
            long id, v;
            std::vector<long> nv;
            c >> id;
            while (c >> v) nv.push_back(v);
            const int k = nodes_of(type);
            if (k > 0 && nv.size() < static_cast<std::size_t>(k)) L.fail("element line has too few nodes");
            if (k == 3 || k == 4) nv.resize(k);
            // Second-order quads (9 and 8 nodes) are measured on their corner nodes, listed first.
            if (type == 10 || type == 16) {
              if (nv.size() < static_cast<std::size_t>(k)) L.fail("element line has too few nodes");
              nv.resize(4);
              ++r.quadratic;
            } else if (k > 4) { ++r.other; continue; }
            add_cell(r, nv, index, L);
          }
        }
      } else {
        long n;
        if (!(h >> n)) L.fail("bad $Elements header");
        for (long i = 0; i < n; ++i) {
          if (!L.next(l)) L.fail("truncated $Elements");
          std::istringstream c(l);
          long id;
          int type, ntags;
          if (!(c >> id >> type >> ntags)) L.fail("bad element line");
          for (int t = 0; t < ntags; ++t) { long dummy; c >> dummy; }
          const int k = nodes_of(type);
          if (k < 0) continue; // points and lines
          const bool quadratic_quad = type == 10 || type == 16;
          if (k > 4 && !quadratic_quad) { ++r.other; continue; }
          std::vector<long> nv(k);
          for (int q = 0; q < k; ++q) if (!(c >> nv[q])) L.fail("element line has too few nodes");
          if (quadratic_quad) { nv.resize(4); ++r.quadratic; }
          add_cell(r, nv, index, L);
        }
      }
    }
  }
  if (r.format.empty()) throw Error(path + ": no $MeshFormat section: not a Gmsh .msh file");
  return r;
}

Read_mesh read_inp(const std::string& path) {
  Lines L(path);
  Read_mesh r;
  r.format = "inp";
  std::unordered_map<long, int> index;
  std::string l;
  enum { none, node, element } mode = none;
  int elem_nodes = 0;
  std::vector<long> pending;
  auto split = [](const std::string& s) {
    std::vector<std::string> f;
    std::stringstream ss(s);
    std::string c;
    while (std::getline(ss, c, ',')) {
      const auto b = c.find_first_not_of(" \t"), e = c.find_last_not_of(" \t");
      f.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
    }
    return f;
  };
  std::vector<std::pair<std::vector<long>, int>> cells; // resolved after all nodes are read
  while (L.next(l)) {
    if (l.rfind("**", 0) == 0) continue;
    if (!l.empty() && l[0] == '*') {
      const std::string k = lower(l);
      mode = none;
      if (k.rfind("*node", 0) == 0 && k.rfind("*node output", 0) != 0 && k.rfind("*node file", 0) != 0 &&
          k.rfind("*node print", 0) != 0)
        mode = node;
      else if (k.rfind("*element", 0) == 0 && k.rfind("*element output", 0) != 0) {
        mode = element;
        const auto tp = k.find("type=");
        const std::string type = tp == std::string::npos ? "" : k.substr(tp + 5, k.find_first_of(", ", tp + 5) - tp - 5);
        elem_nodes = (type.find('3') != std::string::npos && type.find("4") == std::string::npos) ? 3 : 4;
        // Second-order 2D quads (CPE8, CPS8, CAX8, CGAX8, CPEG8 and their R variants): corners
        // first. Other 8- and 6-node types (C3D8, S8R, M3D8, CPE6) are not planar quads.
        bool quad8 = false;
        for (const char* q : {"cpe8", "cps8", "cax8", "cgax8", "cpeg8"}) quad8 = quad8 || type.rfind(q, 0) == 0;
        if (quad8) elem_nodes = 8;
        else if (type.find('8') != std::string::npos || type.find('6') != std::string::npos || type.find("3d") != std::string::npos)
          elem_nodes = 0;
      }
      continue;
    }
    if (mode == node) {
      const auto f = split(l);
      if (f.size() < 3) L.fail("a *NODE line needs id, x, y");
      try {
        index[std::stol(f[0])] = static_cast<int>(r.nodes.size());
        r.nodes.push_back({std::stod(f[1]), std::stod(f[2])});
      } catch (const std::exception&) {
        L.fail("a *NODE line needs numbers: '" + l + "'");
      }
    } else if (mode == element) {
      const auto f = split(l);
      std::vector<long> nv;
      try {
        for (std::size_t i = 1; i < f.size(); ++i) if (!f[i].empty()) nv.push_back(std::stol(f[i]));
      } catch (const std::exception&) {
        L.fail("an *ELEMENT line needs integers: '" + l + "'");
      }
      if (elem_nodes == 0) { ++r.other; continue; }
      if (elem_nodes == 8) {
        if (nv.size() < 8) L.fail("an 8-node *ELEMENT line needs the element number and 8 nodes: '" + l + "'");
        nv.resize(4);
        ++r.quadratic;
      }
      cells.push_back({nv, L.no});
    }
  }
  for (auto& c : cells) {
    L.no = c.second;
    add_cell(r, c.first, index, L);
  }
  if (r.nodes.empty()) throw Error(path + ": no *NODE data: not an Abaqus/CalculiX input file");
  return r;
}

std::string attr(const std::string& tag, const std::string& name) {
  const auto p = tag.find(name + "=\"");
  if (p == std::string::npos) return {};
  const auto e = tag.find('"', p + name.size() + 2);
  return tag.substr(p + name.size() + 2, e - p - name.size() - 2);
}

Read_mesh read_vtu(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open mesh file '" + path + "'");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string s = buf.str();
  if (s.find("format=\"appended\"") != std::string::npos) return detail::read_vtu_appended(path, s);
  // The DataArray inside <Points>, or the one with Name="name".
  auto array = [&](const std::string& name, bool points) {
    std::size_t p = points ? s.find("<Points") : 0;
    if (p == std::string::npos) throw Error(path + ": no <Points> element: not a VTK unstructured grid");
    for (;;) {
      p = s.find("<DataArray", p);
      if (p == std::string::npos) throw Error(path + ": no DataArray " + (points ? std::string("for Points") : "'" + name + "'"));
      const auto close = s.find('>', p);
      const std::string tag = s.substr(p, close - p);
      if (points || attr(tag, "Name") == name) {
        if (attr(tag, "format") != "ascii")
          throw Error(path + ": only ASCII and appended .vtu files are read (DataArray format='" + attr(tag, "format") + "')");
        const auto end = s.find("</DataArray>", close);
        return std::stringstream(s.substr(close + 1, end - close - 1));
      }
      p = close;
    }
  };
  Read_mesh r;
  r.format = "vtu";
  {
    auto ps = array("", true);
    double x, y, z;
    while (ps >> x >> y >> z) r.nodes.push_back({x, y});
  }
  std::vector<long> conn, off;
  std::vector<int> types;
  { auto c = array("connectivity", false); long v; while (c >> v) conn.push_back(v); }
  { auto c = array("offsets", false); long v; while (c >> v) off.push_back(v); }
  { auto c = array("types", false); int v; while (c >> v) types.push_back(v); }
  if (off.size() != types.size()) throw Error(path + ": offsets and types differ in length");
  long start = 0;
  for (std::size_t i = 0; i < off.size(); ++i) {
    const long n = off[i] - start;
    if (off[i] > static_cast<long>(conn.size()) || n < 0) throw Error(path + ": offsets exceed the connectivity");
    // VTK_QUAD, or VTK_QUADRATIC_QUAD / VTK_BIQUADRATIC_QUAD measured on their corners (first).
    if ((types[i] == 9 && n == 4) || (types[i] == 23 && n == 8) || (types[i] == 28 && n == 9)) {
      r.quads.push_back({static_cast<int>(conn[start]), static_cast<int>(conn[start + 1]), static_cast<int>(conn[start + 2]),
                         static_cast<int>(conn[start + 3])});
      if (types[i] != 9) ++r.quadratic;
    } else if (types[i] == 5) ++r.triangles;
    else if (types[i] == 3 || types[i] == 1) { /* lines and vertices are not 2D cells */ }
    else ++r.other;
    start = off[i];
  }
  for (const auto& q : r.quads)
    for (int v : q) if (v < 0 || v >= static_cast<int>(r.nodes.size())) throw Error(path + ": a cell refers to a missing point");
  return r;
}

} // namespace

Read_mesh read_mesh_file(const std::string& path) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : lower(path.substr(dot + 1));
  Read_mesh r;
  if (ext == "msh") r = read_msh(path);
  else if (ext == "inp") r = read_inp(path);
  else if (ext == "vtu") r = read_vtu(path);
  else throw Error("'" + path + "': unknown mesh format; use .msh (Gmsh 2.2/4.1 ASCII, 4.1 binary), .inp (Abaqus/CalculiX) or .vtu");
  // Orient counter-clockwise when most cells run clockwise (a mesh seen from the other side).
  long neg = 0;
  for (const auto& q : r.quads) {
    double a = 0;
    for (int k = 0; k < 4; ++k) a += cross(r.nodes[q[k]], r.nodes[q[(k + 1) % 4]]);
    neg += a < 0;
  }
  if (2 * neg > static_cast<long>(r.quads.size()))
    for (auto& q : r.quads) std::swap(q[1], q[3]);
  return r;
}

} // namespace gearquad
