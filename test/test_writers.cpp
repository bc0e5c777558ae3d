#include "test_common.h"

#include "gearquad/base_mesh.h"
#include "gearquad/error.h"
#include "gearquad/fe_model.h"
#include "gearquad/mesh_readers.h"
#include "gearquad/mesh_writers.h"
#include "gearquad/quality.h"
#include "gearquad/writers.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

using namespace gearquad;

namespace {
int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}
} // namespace

TEST_CASE("writers: boundary.csv and points.csv", "[writers]") {
  const Section s = make_section(make_rack_tooth(gq_test::paper_gear()), 3);
  const std::string b = boundary_csv(s, 10);
  CHECK(b.rfind("tooth,curve,t,x,y\n", 0) == 0);
  CHECK(count(b, "\n") == 1 + 3 * 8 * 11);
  CHECK(count(b, "-1,left_fillet,") == 11);
  const std::string p = points_csv(s);
  CHECK(count(p, "\n") == 1 + 3 * 8);
  // The shortest round-trip numbers read back to the same doubles.
  std::istringstream in(p);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  const auto c3 = line.rfind(',');
  const double y = std::stod(line.substr(c3 + 1));
  CHECK(y == s.point(-1, 1).y);
}

TEST_CASE("writers: vtu and msh carry every node and element", "[writers]") {
  Seeding_options o;
  o.nseg = 2;
  const Base_mesh bm = make_base_mesh(make_section(make_rack_tooth(gq_test::paper_gear()), 3), o);
  const std::string vtu = mesh_vtu(bm.mesh);
  CHECK(vtu.find("NumberOfPoints=\"" + std::to_string(bm.report.nodes) + "\"") != std::string::npos);
  CHECK(vtu.find("NumberOfCells=\"" + std::to_string(bm.report.elements) + "\"") != std::string::npos);
  CHECK(count(vtu, "Name=\"patch\"") == 1);
  const std::string msh = mesh_msh(bm.mesh);
  CHECK(msh.rfind("$MeshFormat\n4.1 0 8\n", 0) == 0);
  CHECK(msh.find("\"tooth0.right_fillet\"") != std::string::npos);
  CHECK(msh.find("\"left_rim_side\"") != std::string::npos);
  // Interior rim sides of the three-tooth section are not boundary curves.
  CHECK(msh.find("\"tooth0.left_rim_side\"") == std::string::npos);
  CHECK(msh.find("\"tooth-1.left_rim_side\"") != std::string::npos);
  const std::string svg = mesh_svg(bm.mesh, {Svg_colouring::patch, true, 800});
  CHECK(count(svg, "<polygon") == static_cast<int>(bm.report.elements));
}

TEST_CASE("writers: atomic writes leave no partial file", "[writers]") {
  const std::string dir = gq_test::temp_dir("atomic");
  write_file_atomic(dir + "/a.txt", "hello");
  std::ifstream in(dir + "/a.txt");
  std::string s;
  std::getline(in, s);
  CHECK(s == "hello");
  CHECK_THROWS_AS(write_file_atomic(dir + "/missing/b.txt", "x"), Error);
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) { (void)e; ++files; }
  CHECK(files == 1);
}

namespace {
Base_mesh three_teeth(int nseg) {
  Seeding_options o;
  o.nseg = nseg;
  Base_mesh bm = make_base_mesh(make_section(make_rack_tooth(gq_test::paper_gear()), 3), o);
  compute_quality(bm.mesh);
  return bm;
}
int files_in(const std::string& dir) {
  int n = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) { (void)e; ++n; }
  return n;
}
} // namespace

TEST_CASE("writers: binary and ASCII .vtu/.msh read back to the same nodes and quads", "[writers]") {
  // nseg 16: about 26,000 elements, so that the files pass the 1 MB write buffer and the zlib
  // block sizes are patched in after they were written out.
  const Base_mesh bm = three_teeth(16);
  const std::string dir = gq_test::temp_dir("binary");
  {
    Output_files out;
    write_vtu(out.open(dir + "/ascii.vtu"), bm.mesh, Vtu_encoding::ascii);
    write_vtu(out.open(dir + "/raw.vtu"), bm.mesh, Vtu_encoding::raw);
    if (zlib_available()) write_vtu(out.open(dir + "/zlib.vtu"), bm.mesh, Vtu_encoding::zlib);
    write_msh(out.open(dir + "/ascii.msh"), bm.mesh, false);
    write_msh(out.open(dir + "/binary.msh"), bm.mesh, true);
    out.commit();
    for (const auto& f : out.sizes()) CHECK(std::filesystem::file_size(f.first) == f.second);
  }
  CHECK(std::filesystem::file_size(dir + "/raw.vtu") > (std::size_t(1) << 20));
  const Read_mesh ref = read_mesh_file(dir + "/ascii.vtu");
  REQUIRE(ref.nodes.size() == bm.report.nodes);
  REQUIRE(ref.quads.size() == bm.report.elements);
  std::vector<std::string> names = {"raw.vtu", "ascii.msh", "binary.msh"};
  if (zlib_available()) names.push_back("zlib.vtu");
  for (const auto& n : names) {
    INFO(n);
    const Read_mesh r = read_mesh_file(dir + "/" + n);
    REQUIRE(r.nodes.size() == ref.nodes.size());
    REQUIRE(r.quads.size() == ref.quads.size());
    bool same_nodes = true, same_quads = true;
    for (std::size_t i = 0; i < r.nodes.size(); ++i) same_nodes &= r.nodes[i].x == ref.nodes[i].x && r.nodes[i].y == ref.nodes[i].y;
    for (std::size_t i = 0; i < r.quads.size(); ++i) same_quads &= r.quads[i] == ref.quads[i];
    CHECK(same_nodes);
    CHECK(same_quads);
  }
  // The ASCII numbers are exact: the nodes are the mesh's own doubles.
  std::size_t i = 0;
  bool exact = true;
  for (Vertex_index v : bm.mesh.vertices()) { exact &= ref.nodes[i].x == bm.mesh.point(v).x() && ref.nodes[i].y == bm.mesh.point(v).y(); ++i; }
  CHECK(exact);
  // Headers as VTK and gmsh expect them.
  const std::string raw = gq_test::file_contents(dir + "/raw.vtu"), bin = gq_test::file_contents(dir + "/binary.msh");
  CHECK(raw.find("header_type=\"UInt64\"") != std::string::npos);
  CHECK(raw.find("<AppendedData encoding=\"raw\">\n_") != std::string::npos);
  CHECK(raw.find("compressor") == std::string::npos);
  CHECK(bin.rfind("$MeshFormat\n4.1 1 8\n", 0) == 0);
  int one = 0;
  std::memcpy(&one, bin.data() + 20, sizeof one);
  CHECK(one == 1);
  CHECK(bin.find("\"tooth0.right_fillet\"") != std::string::npos);
  if (zlib_available()) {
    const std::string z = gq_test::file_contents(dir + "/zlib.vtu");
    CHECK(z.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos);
    CHECK(z.size() < raw.size());
  }
  // The string versions hold the same bytes as the streamed files.
  CHECK(mesh_vtu(bm.mesh, Vtu_encoding::raw) == raw);
  CHECK(mesh_msh(bm.mesh, true) == bin);
  CHECK(mesh_vtu(bm.mesh) == gq_test::file_contents(dir + "/ascii.vtu"));
}

TEST_CASE("writers: binary readers reject damaged files with the file's name", "[writers]") {
  const Base_mesh bm = three_teeth(2);
  const std::string dir = gq_test::temp_dir("damaged");
  const std::string bin = mesh_msh(bm.mesh, true), raw = mesh_vtu(bm.mesh, Vtu_encoding::raw);
  write_file_atomic(dir + "/cut.msh", bin.substr(0, bin.size() / 2));
  write_file_atomic(dir + "/cut.vtu", raw.substr(0, raw.size() / 2));
  CHECK_THROWS_WITH(read_mesh_file(dir + "/cut.msh"), Catch::Contains("cut.msh") && Catch::Contains("truncated"));
  CHECK_THROWS_WITH(read_mesh_file(dir + "/cut.vtu"), Catch::Contains("cut.vtu") && Catch::Contains("past the end"));
}

TEST_CASE("writers: outputs are replaced together, only on success", "[writers]") {
  const std::string dir = gq_test::temp_dir("outputs");
  write_files_atomic({{dir + "/a.txt", "old a"}, {dir + "/b.txt", "old b"}});
  {
    // An exception after a.txt was written: neither file is replaced, no temporary file stays.
    Output_files out;
    out.open(dir + "/a.txt").write(std::string("new a"));
    out.open(dir + "/b.txt").write(std::string(3u << 20, 'b')); // beyond the buffer: on disk
    CHECK(files_in(dir) == 4);
  }
  CHECK(files_in(dir) == 2);
  CHECK(gq_test::file_contents(dir + "/a.txt") == "old a");
  CHECK(gq_test::file_contents(dir + "/b.txt") == "old b");
  // A directory in the way of one target fails the set before anything is moved.
  std::filesystem::create_directory(dir + "/c.txt");
  {
    Output_files out;
    out.open(dir + "/a.txt").write(std::string("new a"));
    out.open(dir + "/c.txt").write(std::string("c"));
    CHECK_THROWS_WITH(out.commit(), Catch::Contains("c.txt") && Catch::Contains("directory"));
  }
  CHECK(gq_test::file_contents(dir + "/a.txt") == "old a");
  CHECK(files_in(dir) == 3);
  std::filesystem::remove(dir + "/c.txt");
  {
    Output_files out;
    out.open(dir + "/a.txt").write(std::string("new a"));
    Sink& b = out.open(dir + "/b.txt");
    b.write(std::string(2u << 20, 'x'));
    b.write(std::string("tail"));
    b.patch(1, "YZ", 2);                    // already on disk
    b.patch(b.position() - 2, "IL", 2);     // still buffered
    out.commit();
    REQUIRE(out.sizes().size() == 2);
    CHECK(out.sizes()[1].second == (2u << 20) + 4);
  }
  CHECK(gq_test::file_contents(dir + "/a.txt") == "new a");
  const std::string b = gq_test::file_contents(dir + "/b.txt");
  CHECK(b.substr(0, 4) == "xYZx");
  CHECK(b.substr(b.size() - 4) == "taIL");
  CHECK(files_in(dir) == 2);
}

TEST_CASE("writers: SVG window and element-sized outlines", "[writers]") {
  const Base_mesh bm = three_teeth(8);
  Svg_options all;
  const std::string svg = mesh_svg(bm.mesh, all);
  CHECK(count(svg, "<polygon") == static_cast<int>(bm.report.elements));
  // A window around the middle tooth's tip: fewer elements, each drawn larger.
  Svg_options w;
  w.window = std::array<double, 4>{-2.0, 30.0, 2.0, 33.0};
  const std::size_t n = svg_element_count(bm.mesh, w);
  CHECK(n > 10);
  CHECK(n < bm.report.elements / 4);
  const std::string part = mesh_svg(bm.mesh, w);
  CHECK(count(part, "<polygon") == static_cast<int>(n));
  CHECK(part.find("viewBox=\"0 0 1000.00 750.00\"") != std::string::npos);
  // No outline is wider than a third of its element.
  std::size_t p = 0;
  bool thin = true;
  while ((p = svg.find("stroke-width=\"", p)) != std::string::npos) {
    p += 14;
    const double sw = std::stod(svg.substr(p));
    const auto q = svg.find("points=\"", p) + 8;
    std::istringstream pts(svg.substr(q, svg.find('"', q) - q));
    std::vector<std::pair<double, double>> c;
    std::string xy;
    while (pts >> xy) c.push_back({std::stod(xy), std::stod(xy.substr(xy.find(',') + 1))});
    if (c.size() != 4) continue;
    double a = 0;
    for (int k = 0; k < 4; ++k) a += c[k].first * c[(k + 1) % 4].second - c[k].second * c[(k + 1) % 4].first;
    thin &= sw <= std::sqrt(std::abs(a) / 2) / 3 + 0.02;
  }
  CHECK(thin);
  w.window = std::array<double, 4>{1.0, 0.0, 0.0, 1.0};
  CHECK_THROWS_WITH(mesh_svg(bm.mesh, w), Catch::Contains("x1 > x0"));
}

TEST_CASE("writers: quad_vertices gives a face's corners in the circulator's order and names faces of other degrees", "[writers]") {
  // The writers and the shape floor read quads through it (from the halfedges directly).
  Base_mesh bm = make_base_mesh(make_section(make_rack_tooth(gq_test::paper_gear()), 1), Seeding_options{});
  std::size_t differ = 0;
  for (Face_index f : bm.mesh.faces()) {
    std::vector<Vertex_index> around;
    for (Vertex_index v : CGAL::vertices_around_face(bm.mesh.halfedge(f), bm.mesh)) around.push_back(v);
    const auto q = quad_vertices(bm.mesh, f);
    differ += around != std::vector<Vertex_index>(q.begin(), q.end());
  }
  CHECK(differ == 0);
  for (int n : {3, 5}) {
    Mesh m;
    std::vector<Vertex_index> vs;
    for (int k = 0; k < n; ++k) vs.push_back(m.add_vertex(Point_3(std::cos(2 * pi * k / n), std::sin(2 * pi * k / n), 0)));
    const Face_index f = m.add_face(vs);
    REQUIRE(f != Mesh::null_face());
    try {
      quad_vertices(m, f);
      FAIL("no error for a face of " << n << " vertices");
    } catch (const Error& e) {
      CHECK_THAT(e.what(), Catch::Contains(n == 3 ? "has 3 vertices" : "more than four vertices"));
    }
  }
}

// write_inp's numbers come from std::to_chars with a precision, which must print printf's digits
// (CalculiX reads at most 20 characters of a number).
TEST_CASE("writers: the deck's 20-character reals are printf's digits for coordinates and round and random doubles", "[writers]") {
  auto reference = [](double v) {
    char b[64];
    for (int digits = 15;; --digits) {
      std::snprintf(b, sizeof b, "%.*g", digits, v);
      std::string s = b;
      if (s.find_first_of(".eEn") == std::string::npos) s += ".";
      if (s.size() <= 20 || digits <= 6) return s;
    }
  };
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> coord(-150.0, 150.0);
  int mismatches = 0;
  auto check = [&](double v) {
    if (inp_real20(v) == reference(v)) return;
    if (++mismatches <= 5) UNSCOPED_INFO(std::to_string(v) + ": " + inp_real20(v) + " against " + reference(v));
  };
  for (int i = 0; i < 30000; ++i) {
    const double x = coord(rng);
    check(x);                                         // mesh coordinates
    check(x * 1e-5);                                  // near the centre: the 20-character limit
    check(std::round(x * 1e4) / 1e4);                 // few digits
    check(std::nextafter(std::round(x * 1e13) / 1e13, 1e300)); // 15 digits and a hair
    check(999999999999999.5 * std::pow(10.0, static_cast<int>(rng() % 41) - 20)); // carries into a new decade
    std::uint64_t bits = rng();
    double r;
    std::memcpy(&r, &bits, sizeof r);
    check(r);                                         // any double, nan and inf included
  }
  for (double v : {0.0, -0.0, 1.0, -1.0, 100.0, 1e15, 1e16, 1e-5, 1e-4, 123456789012345.0, 1e300, 5e-324})
    check(v);
  CHECK(mismatches == 0);
}

TEST_CASE("writers: the raw .vtu's points are x, y, +0 whatever z the mesh's points carry", "[writers]") {
  // write_vtu writes the points' array as it is when every z is +0.0; a point with another z
  // (here 1.0 or -0.0) must still come out as x, y, +0 (with the fast path taken regardless,
  // the file carried the 1.0 and the -0.0).
  for (const double z : {0.0, 1.0, -0.0}) {
    INFO(z);
    Mesh m;
    std::array<Vertex_index, 6> v;
    const double xy[6][2] = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}};
    for (int i = 0; i < 6; ++i) v[i] = m.add_vertex(Point_3(xy[i][0], xy[i][1], i == 4 ? z : 0.0));
    REQUIRE(m.add_face(v[0], v[1], v[4], v[5]) != Mesh::null_face());
    REQUIRE(m.add_face(v[1], v[2], v[3], v[4]) != Mesh::null_face());
    add_gear_maps(m);
    const std::string vtu = mesh_vtu(m, Vtu_encoding::raw);
    const std::string mark = "<AppendedData encoding=\"raw\">\n_";
    const std::size_t at = vtu.find(mark);
    REQUIRE(at != std::string::npos);
    std::uint64_t nbytes = 0;
    std::memcpy(&nbytes, vtu.data() + at + mark.size(), sizeof nbytes);
    REQUIRE(nbytes == 6 * 24);
    for (int i = 0; i < 6; ++i) {
      double p[3];
      std::memcpy(p, vtu.data() + at + mark.size() + 8 + 24 * i, sizeof p);
      std::uint64_t zbits;
      std::memcpy(&zbits, &p[2], sizeof zbits);
      CHECK(p[0] == xy[i][0]);
      CHECK(p[1] == xy[i][1]);
      CHECK(zbits == 0);
    }
  }
}

TEST_CASE("writers: the binary .msh's surface boxes are the teeth's and its node records x, y, +0 whatever z is", "[writers]") {
  // write_msh takes each surface's box from each vertex once and writes the points' array as the
  // node records when every z is +0.0: the boxes must still be those of all corners of the
  // tooth's faces (with the box skipping the vertices of the previous tooth's faces they shrank),
  // and a point with z 1.0 still gives a record with z +0 (with the fast path forced it did not).
  Base_mesh bm = make_base_mesh(make_section(make_rack_tooth(gq_test::paper_gear()), 3), Seeding_options{});
  Mesh& m = bm.mesh;
  const Gear_maps M = gear_maps(m, "test");
  std::map<int, std::array<double, 4>> box; // tooth: x0 y0 x1 y1
  for (Face_index f : m.faces()) {
    auto it = box.emplace(M.tooth[f], std::array<double, 4>{1e300, 1e300, -1e300, -1e300}).first;
    for (Vertex_index v : quad_vertices(m, f)) {
      const Point_3& p = m.point(v);
      it->second = {std::min(it->second[0], p.x()), std::min(it->second[1], p.y()), std::max(it->second[2], p.x()),
                    std::max(it->second[3], p.y())};
    }
  }
  REQUIRE(box.size() == 3);
  const Vertex_index lifted(17);
  m.point(lifted) = Point_3(m.point(lifted).x(), m.point(lifted).y(), 1.0);
  const std::string msh = mesh_msh(m, true);
  auto read = [&](std::size_t& at, auto& v) { std::memcpy(&v, msh.data() + at, sizeof v); at += sizeof v; };
  std::size_t at = msh.find("$Entities\n");
  REQUIRE(at != std::string::npos);
  at += 10;
  std::size_t counts[4];
  for (auto& c : counts) read(at, c);
  REQUIRE(counts[2] == 3);
  auto entity = [&](std::array<double, 6>& b) {
    int tag;
    std::size_t n, nb;
    int phys[2];
    read(at, tag);
    for (double& x : b) read(at, x);
    read(at, n);
    read(at, phys[0]);
    read(at, phys[1]);
    read(at, nb);
  };
  std::array<double, 6> b;
  for (std::size_t i = 0; i < counts[1]; ++i) entity(b);
  for (const auto& kv : box) { // surfaces in tooth order, as the map's
    entity(b);
    CHECK(b[0] == kv.second[0]);
    CHECK(b[1] == kv.second[1]);
    CHECK(b[3] == kv.second[2]);
    CHECK(b[4] == kv.second[3]);
  }
  at = msh.find("$Nodes\n");
  REQUIRE(at != std::string::npos);
  at += 7 + 4 * sizeof(std::size_t) + 3 * sizeof(int) + sizeof(std::size_t); // block counts, block header
  const std::size_t nv = m.number_of_vertices();
  at += nv * sizeof(std::size_t); // node tags
  std::size_t nonzero = 0;
  for (std::size_t i = 0; i < nv; ++i) {
    double p[3];
    std::memcpy(p, msh.data() + at + 24 * i, sizeof p);
    std::uint64_t z;
    std::memcpy(&z, &p[2], sizeof z);
    nonzero += z != 0;
    if (i == lifted.idx()) { CHECK(p[0] == m.point(lifted).x()); CHECK(p[1] == m.point(lifted).y()); }
  }
  CHECK(nonzero == 0);
}
