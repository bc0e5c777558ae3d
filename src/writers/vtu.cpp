// VTK XML unstructured grid (.vtu): ASCII, appended raw or zlib-compressed (mesh_writers.h).
#include "detail/mesh_write_common.h"
#include "detail/svg_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <vector>

#ifdef GEARQUAD_HAVE_ZLIB
#include <zlib.h>
#endif

namespace gearquad {
using namespace detail;

namespace {

// One array of the .vtu's appended data: UInt64 byte count then the bytes (raw), or the
// vtkZLibDataCompressor block header then the compressed blocks (zlib; the header's
// compressed sizes are patched in at the end).
class Appended_array {
public:
  static constexpr std::size_t block = std::size_t(1) << 16;
  Appended_array(Sink& s, bool zlib, std::uint64_t nbytes) : s_(s), zlib_(zlib), nbytes_(nbytes) {
    start_ = s.position();
    stage_.resize(block); // raw too: one Sink::write per block instead of one per number
    if (!zlib_) { put_bin<std::uint64_t>(s, nbytes); return; }
    const std::uint64_t nblocks = (nbytes + block - 1) / block;
    put_bin<std::uint64_t>(s, nblocks);
    put_bin<std::uint64_t>(s, block);
    put_bin<std::uint64_t>(s, nbytes % block);
    sizes_pos_ = s.position();
    for (std::uint64_t i = 0; i < nblocks; ++i) put_bin<std::uint64_t>(s, 0);
  }
  template <class T> void put(T v) {
    if (used_ + sizeof v > block) emit_block();
    std::memcpy(stage_.data() + used_, &v, sizeof v);
    used_ += sizeof v;
  }
  /// put(p[0]) ... put(p[n - 1]): raw, straight from the array (Sink::write hands a run of 1 MB
  /// or more to the file without copying it); zlib, copied a block at a time (the same blocks).
  template <class T> void put_all(const T* p, std::size_t n) {
    static_assert(block % sizeof(T) == 0, "whole numbers per block");
    if (!zlib_) {
      if (used_) emit_block();
      s_.write(p, n * sizeof(T));
      written_ += n * sizeof(T);
      return;
    }
    while (n > 0) {
      if (used_ == block) emit_block();
      const std::size_t k = std::min(n, (block - used_) / sizeof(T));
      std::memcpy(stage_.data() + used_, p, k * sizeof(T));
      used_ += k * sizeof(T);
      p += k;
      n -= k;
    }
  }
  /// Offset of this array in the appended data, given where the data started.
  std::uint64_t finish() {
    if (used_) emit_block();
    if (zlib_ && !sizes_.empty()) s_.patch(sizes_pos_, sizes_.data(), sizes_.size() * sizeof sizes_[0]);
    if (written_ != nbytes_) throw Error("internal: .vtu array of " + std::to_string(nbytes_) + " bytes got " + std::to_string(written_));
    return start_;
  }

private:
  void emit_block() {
    if (!zlib_) {
      s_.write(stage_.data(), used_);
      written_ += used_;
      used_ = 0;
      return;
    }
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
  // Without removed elements, and with every z exactly +0.0 (the mesher's points), the points'
  // array holds the x, y, 0 triples in vertex order: written as it is.
  const bool dense = !m.has_garbage();
  {
    Appended_array a(s, z, nbytes[k++]);
    if (dense && points_are_xy0(m)) {
      a.put_all(reinterpret_cast<const double*>(m.points().data()), 3 * static_cast<std::size_t>(nv));
    } else {
      for (Vertex_index v : m.vertices()) {
        const auto& p = m.point(v);
        a.put(p.x()); a.put(p.y()); a.put(0.0);
      }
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
  // Without removed faces the faces are 0 .. nf - 1: their maps' arrays are written as they are.
  static_assert(sizeof(int) == sizeof(std::int32_t), "Int32 maps");
  for (auto& ia : ints) {
    Appended_array a(s, z, nbytes[k++]);
    if (dense) a.put_all(ia.second.data(), nf);
    else for (Face_index f : m.faces()) a.put(static_cast<std::int32_t>(ia.second[f]));
    starts.push_back(a.finish());
  }
  for (auto& ra : reals) {
    Appended_array a(s, z, nbytes[k++]);
    if (dense) a.put_all(ra.second.data(), nf);
    else for (Face_index f : m.faces()) a.put(static_cast<double>(ra.second[f]));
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
  return written_to_string([&](Sink& s) { write_vtu(s, m, enc); });
}

} // namespace gearquad
