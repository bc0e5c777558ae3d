#include "detail/binary_readers.h"
#include "gearquad/error.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include <vector>

#ifdef GEARQUAD_HAVE_ZLIB
#include <zlib.h>
#endif

namespace gearquad::detail {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open mesh file '" + path + "'");
  std::ostringstream b;
  b << in.rdbuf();
  return b.str();
}

// A cursor over the bytes of a binary .msh.
struct Cursor {
  const std::string& s;
  const std::string& path;
  std::size_t p = 0;
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(path + ": byte " + std::to_string(p) + ": " + what);
  }
  template <class T> T get() {
    if (p + sizeof(T) > s.size()) fail("file ends inside binary data (truncated?)");
    T v;
    std::memcpy(&v, s.data() + p, sizeof v);
    p += sizeof v;
    return v;
  }
  void skip(std::size_t n) {
    if (n > s.size() - p) fail("file ends inside binary data (truncated?)");
    p += n;
  }
  // A count read from the file, refused before anything is allocated for it when the rest of
  // the file cannot hold that many records of at least `bytes_each` bytes.
  std::size_t count(std::size_t bytes_each, const char* what) {
    const std::size_t n = get<std::size_t>();
    if (n > (s.size() - p) / bytes_each)
      fail(std::string("declares ") + std::to_string(n) + " " + what + ", more than the rest of the file holds (truncated or corrupt)");
    return n;
  }
  std::string line() {
    const auto e = s.find('\n', p);
    std::string l = s.substr(p, e == std::string::npos ? std::string::npos : e - p);
    p = e == std::string::npos ? s.size() : e + 1;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    return l;
  }
  // Skips the newline gmsh writes after binary data, then expects `tag`.
  void expect(const std::string& tag) {
    while (p < s.size() && (s[p] == '\n' || s[p] == '\r')) ++p;
    if (line() != tag) fail("expected " + tag);
  }
};

int msh_nodes_of(int type) {
  switch (type) {
  case 1: return 2; case 2: return 3; case 3: return 4; case 4: return 4; case 5: return 8; case 6: return 6;
  case 7: return 5; case 8: return 3; case 9: return 6; case 10: return 9; case 11: return 10; case 15: return 1;
  case 16: return 8; case 17: return 20; case 21: return 10; case 26: return 4; case 36: return 16;
  default: return -1;
  }
}

} // namespace

Read_mesh read_msh_binary(const std::string& path) {
  const std::string s = slurp(path);
  Cursor c{s, path};
  Read_mesh r;
  r.format = "msh4";
  std::unordered_map<std::size_t, int> index;
  std::vector<std::array<std::size_t, 4>> quads;
  bool header = false;
  while (c.p < s.size()) {
    const std::string l = c.line();
    if (l.empty()) continue;
    if (l == "$MeshFormat") {
      std::istringstream h(c.line());
      double version = 0;
      int type = 0, dsize = 0;
      h >> version >> type >> dsize;
      if (version < 4.1 || version >= 5.0) c.fail("binary .msh is read for version 4.1 only (this is " + std::to_string(version) + ")");
      if (dsize != static_cast<int>(sizeof(std::size_t))) c.fail("data size " + std::to_string(dsize) + " is not 8");
      if (c.get<int>() != 1) c.fail("binary .msh of the other byte order");
      c.expect("$EndMeshFormat");
      header = true;
    } else if (l == "$Entities") {
      std::size_t n[4];
      for (auto& v : n) v = c.get<std::size_t>();
      for (int d = 0; d < 4; ++d)
        for (std::size_t i = 0; i < n[d]; ++i) {
          c.get<int>();
          c.skip((d == 0 ? 3 : 6) * sizeof(double));
          c.skip(c.get<std::size_t>() * sizeof(int));
          if (d > 0) c.skip(c.get<std::size_t>() * sizeof(int));
        }
      c.expect("$EndEntities");
    } else if (l == "$Nodes") {
      const std::size_t blocks = c.count(4 * sizeof(int), "node blocks"), total = c.count(4 * sizeof(std::size_t), "nodes");
      c.get<std::size_t>(); c.get<std::size_t>();
      r.nodes.reserve(total);
      for (std::size_t b = 0; b < blocks; ++b) {
        const int dim = c.get<int>();
        c.get<int>();
        const int param = c.get<int>();
        const std::size_t n = c.count(4 * sizeof(std::size_t), "nodes in a block");
        std::vector<std::size_t> tags(n);
        for (auto& t : tags) t = c.get<std::size_t>();
        for (std::size_t i = 0; i < n; ++i) {
          const double x = c.get<double>(), y = c.get<double>();
          c.get<double>();
          if (param) c.skip(static_cast<std::size_t>(dim) * sizeof(double));
          index[tags[i]] = static_cast<int>(r.nodes.size());
          r.nodes.push_back({x, y});
        }
      }
      c.expect("$EndNodes");
    } else if (l == "$Elements") {
      const std::size_t blocks = c.count(3 * sizeof(int), "element blocks");
      c.get<std::size_t>(); c.get<std::size_t>(); c.get<std::size_t>();
      for (std::size_t b = 0; b < blocks; ++b) {
        const int dim = c.get<int>();
        c.get<int>();
        const int type = c.get<int>();
        const int k = msh_nodes_of(type);
        if (k < 0) c.fail("element type " + std::to_string(type) + " is not known");
        const std::size_t n = c.count((1 + static_cast<std::size_t>(k)) * sizeof(std::size_t), "elements in a block");
        // Second-order quads (9 and 8 nodes) are measured on their corner nodes, listed first.
        const bool quad = dim == 2 && (type == 3 || type == 10 || type == 16);
        for (std::size_t i = 0; i < n; ++i) {
          c.get<std::size_t>();
          if (quad) {
            std::array<std::size_t, 4> q;
            for (auto& v : q) v = c.get<std::size_t>();
            c.skip(static_cast<std::size_t>(k - 4) * sizeof(std::size_t));
            quads.push_back(q);
            if (type != 3) ++r.quadratic;
          } else {
            c.skip(static_cast<std::size_t>(k) * sizeof(std::size_t));
            if (dim == 2 && type == 2) ++r.triangles;
            else if (dim == 2) ++r.other;
          }
        }
      }
      c.expect("$EndElements");
    } else if (l[0] == '$' && l != "$PhysicalNames" && l.rfind("$End", 0) != 0) {
      // Other sections ($Periodic, $NodeData, ...): skip to their end marker.
      const std::string end = "\n$End" + l.substr(1);
      const auto e = s.find(end, c.p == 0 ? 0 : c.p - 1);
      if (e == std::string::npos) c.fail("section " + l + " has no end");
      c.p = e + 1;
      c.line();
    }
  }
  if (!header) throw Error(path + ": no $MeshFormat section: not a Gmsh .msh file");
  r.quads.reserve(quads.size());
  for (const auto& q : quads) {
    std::array<int, 4> ids;
    for (int k = 0; k < 4; ++k) {
      const auto it = index.find(q[k]);
      if (it == index.end()) throw Error(path + ": element refers to node " + std::to_string(q[k]) + ", which is not defined");
      ids[k] = it->second;
    }
    r.quads.push_back(ids);
  }
  return r;
}

namespace {

std::string attr(const std::string& tag, const std::string& name) {
  const auto p = tag.find(" " + name + "=\"");
  if (p == std::string::npos) return {};
  const auto b = p + name.size() + 3;
  return tag.substr(b, tag.find('"', b) - b);
}

// The appended data of one array, decoded and decompressed.
struct Appended {
  const std::string& path;
  const char* data = nullptr; // after the '_'
  std::size_t size = 0;
  bool zlib = false, header64 = true;

  std::uint64_t header_int(const char*& p, const char* end) const {
    const std::size_t w = header64 ? 8 : 4;
    if (static_cast<std::size_t>(end - p) < w) throw Error(path + ": appended data ends inside a header");
    std::uint64_t v = 0;
    if (header64) std::memcpy(&v, p, 8);
    else { std::uint32_t u; std::memcpy(&u, p, 4); v = u; }
    p += w;
    return v;
  }

  std::string array(std::uint64_t offset) const {
    if (offset > size) throw Error(path + ": appended offset beyond the data");
    return decode(data + offset, data + size);
  }

  std::string decode(const char* p, const char* end) const {
    if (!zlib) {
      const std::uint64_t nb = header_int(p, end);
      if (nb > static_cast<std::uint64_t>(end - p)) throw Error(path + ": appended array runs past the end of the file");
      return std::string(p, p + nb);
    }
#ifdef GEARQUAD_HAVE_ZLIB
    const std::uint64_t nblocks = header_int(p, end), bsize = header_int(p, end), last = header_int(p, end);
    // Sizes from the file are checked against the file before anything is allocated for them.
    if (nblocks > static_cast<std::uint64_t>(end - p) / (header64 ? 8 : 4))
      throw Error(path + ": a compressed array declares " + std::to_string(nblocks) + " blocks, more than the file holds");
    std::vector<std::uint64_t> cs(nblocks);
    for (auto& v : cs) v = header_int(p, end);
    std::string out;
    for (std::uint64_t b = 0; b < nblocks; ++b) {
      const std::uint64_t want = (b + 1 == nblocks && last) ? last : bsize;
      if (cs[b] > static_cast<std::uint64_t>(end - p)) throw Error(path + ": compressed block runs past the end of the file");
      // zlib expands at most about 1032:1; a larger declared size is corrupt.
      if (want > 1032 * cs[b] + 64)
        throw Error(path + ": a compressed block declares " + std::to_string(want) + " bytes from " + std::to_string(cs[b]) +
                    ", more than zlib can expand to");
      const std::size_t at = out.size();
      out.resize(at + want);
      uLongf got = static_cast<uLongf>(want);
      if (uncompress(reinterpret_cast<Bytef*>(&out[at]), &got, reinterpret_cast<const Bytef*>(p), static_cast<uLong>(cs[b])) != Z_OK ||
          got != want)
        throw Error(path + ": a zlib block does not decompress");
      p += cs[b];
    }
    return out;
#else
    (void)p; (void)end;
    throw Error(path + ": compressed .vtu needs zlib: this gearquad was built without it");
#endif
  }
};

template <class T> void convert(const std::string& b, std::vector<double>& out) {
  const std::size_t n = b.size() / sizeof(T);
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    T v;
    std::memcpy(&v, b.data() + i * sizeof(T), sizeof v);
    out[i] = static_cast<double>(v);
  }
}

std::vector<double> values(const std::string& path, const std::string& type, const std::string& bytes) {
  std::vector<double> v;
  if (type == "Float64") convert<double>(bytes, v);
  else if (type == "Float32") convert<float>(bytes, v);
  else if (type == "Int64") convert<std::int64_t>(bytes, v);
  else if (type == "UInt64") convert<std::uint64_t>(bytes, v);
  else if (type == "Int32") convert<std::int32_t>(bytes, v);
  else if (type == "UInt32") convert<std::uint32_t>(bytes, v);
  else if (type == "Int8") convert<std::int8_t>(bytes, v);
  else if (type == "UInt8") convert<std::uint8_t>(bytes, v);
  else throw Error(path + ": DataArray type '" + type + "' is not read");
  return v;
}

} // namespace

Read_mesh read_vtu_appended(const std::string& path, const std::string& s) {
  Appended A{path};
  const auto vf = s.find("<VTKFile");
  if (vf == std::string::npos) throw Error(path + ": no <VTKFile> element: not a VTK XML file");
  const std::string vtag = s.substr(vf, s.find('>', vf) - vf);
  if (attr(vtag, "byte_order") == "BigEndian") throw Error(path + ": big-endian .vtu files are not read");
  A.header64 = attr(vtag, "header_type") == "UInt64";
  const std::string comp = attr(vtag, "compressor");
  if (!comp.empty() && comp != "vtkZLibDataCompressor") throw Error(path + ": compressor '" + comp + "' is not read (only zlib)");
  A.zlib = !comp.empty();
  const auto ad = s.find("<AppendedData");
  if (ad == std::string::npos) throw Error(path + ": DataArrays are appended but there is no <AppendedData>");
  const std::string atag = s.substr(ad, s.find('>', ad) - ad);
  if (attr(atag, "encoding") != "raw")
    throw Error(path + ": <AppendedData encoding='" + attr(atag, "encoding") + "'> is not read: write raw appended data or ascii");
  const auto us = s.find('_', ad + atag.size());
  if (us == std::string::npos) throw Error(path + ": <AppendedData> without its '_' marker");
  A.data = s.data() + us + 1;
  A.size = s.size() - us - 1;
  // The DataArray inside <Points>, or the one with Name="name" (searched before the data).
  auto array = [&](const std::string& name, bool points) {
    std::size_t p = points ? s.find("<Points") : 0;
    if (p == std::string::npos || p > ad) throw Error(path + ": no <Points> element: not a VTK unstructured grid");
    for (;;) {
      p = s.find("<DataArray", p);
      if (p == std::string::npos || p > ad)
        throw Error(path + ": no DataArray " + (points ? std::string("for Points") : "'" + name + "'"));
      const auto close = s.find('>', p);
      const std::string tag = s.substr(p, close - p);
      if (points || attr(tag, "Name") == name) {
        if (attr(tag, "format") != "appended")
          throw Error(path + ": DataArray format='" + attr(tag, "format") + "' mixed with appended data is not read");
        const std::string off = attr(tag, "offset");
        const auto digits = off.find_first_not_of('0');
        if (off.empty() || off.find_first_not_of("0123456789") != std::string::npos ||
            (digits != std::string::npos && off.size() - digits > 19))
          throw Error(path + ": DataArray offset='" + off + "' is not a byte offset");
        return values(path, attr(tag, "type"), A.array(digits == std::string::npos ? 0 : std::stoull(off.substr(digits))));
      }
      p = close;
    }
  };
  Read_mesh r;
  r.format = "vtu";
  const auto pts = array("", true);
  for (std::size_t i = 0; i + 2 < pts.size(); i += 3) r.nodes.push_back({pts[i], pts[i + 1]});
  const auto conn = array("connectivity", false), off = array("offsets", false), types = array("types", false);
  if (off.size() != types.size()) throw Error(path + ": offsets and types differ in length");
  std::size_t start = 0;
  for (std::size_t i = 0; i < off.size(); ++i) {
    const auto end = static_cast<std::size_t>(off[i]);
    if (end > conn.size() || end < start) throw Error(path + ": offsets exceed the connectivity");
    const int t = static_cast<int>(types[i]);
    // VTK_QUAD, or VTK_QUADRATIC_QUAD / VTK_BIQUADRATIC_QUAD measured on their corners (first).
    if ((t == 9 && end - start == 4) || (t == 23 && end - start == 8) || (t == 28 && end - start == 9)) {
      r.quads.push_back({static_cast<int>(conn[start]), static_cast<int>(conn[start + 1]), static_cast<int>(conn[start + 2]),
                         static_cast<int>(conn[start + 3])});
      if (t != 9) ++r.quadratic;
    } else if (t == 5) ++r.triangles;
    else if (t == 3 || t == 1) { /* lines and vertices are not 2D cells */ }
    else ++r.other;
    start = end;
  }
  for (const auto& q : r.quads)
    for (int v : q) if (v < 0 || v >= static_cast<int>(r.nodes.size())) throw Error(path + ": a cell refers to a missing point");
  return r;
}

} // namespace gearquad::detail
