// Mesh readers (gearquad quality's input): second-order quads, and corrupt counts refused
// with a message before anything is allocated for them.
#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/mesh_readers.h"

#include <cstdint>
#include <cstring>
#include <fstream>

using namespace gearquad;

namespace {

std::string write(const std::string& dir, const std::string& name, const std::string& content) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

// Two unit squares side by side, 3 x 2 corner nodes (1..6) plus mid-edge and centre nodes.
const char* msh2_q9 =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n15\n"
    "1 0 0 0\n2 1 0 0\n3 2 0 0\n4 0 1 0\n5 1 1 0\n6 2 1 0\n"
    "7 0.5 0 0\n8 1 0.5 0\n9 0.5 1 0\n10 0 0.5 0\n11 0.5 0.5 0\n"
    "12 1.5 0 0\n13 2 0.5 0\n14 1.5 1 0\n15 1.5 0.5 0\n$EndNodes\n"
    "$Elements\n2\n1 10 2 1 1 1 2 5 4 7 8 9 10 11\n2 16 2 1 1 2 3 6 5 12 13 14 8\n$EndElements\n";

} // namespace

TEST_CASE("mesh readers: second-order quads are read as their corner quads", "[readers]") {
  const std::string dir = gq_test::temp_dir("readers_q9");
  const Read_mesh m = read_mesh_file(write(dir, "q9.msh", msh2_q9));
  REQUIRE(m.quads.size() == 2);
  CHECK(m.quadratic == 2);
  CHECK(m.other == 0);
  // Corners only, counter-clockwise: the first quad is the unit square at the origin.
  CHECK(m.nodes[m.quads[0][0]] == Vec2{0, 0});
  CHECK(m.nodes[m.quads[0][2]] == Vec2{1, 1});

  const std::string inp = "*NODE\n1, 0, 0\n2, 1, 0\n3, 1, 1\n4, 0, 1\n5, 0.5, 0\n6, 1, 0.5\n7, 0.5, 1\n8, 0, 0.5\n"
                          "*ELEMENT, TYPE=CPE8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n";
  const Read_mesh mi = read_mesh_file(write(dir, "q8.inp", inp));
  REQUIRE(mi.quads.size() == 1);
  CHECK(mi.quadratic == 1);
  CHECK_THROWS_WITH(read_mesh_file(write(dir, "short.inp", "*NODE\n1, 0, 0\n*ELEMENT, TYPE=CPS8\n1, 1, 1, 1\n")),
                    Catch::Contains("short.inp:4") && Catch::Contains("8 nodes"));

  const std::string vtu =
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\"><UnstructuredGrid><Piece NumberOfPoints=\"8\" NumberOfCells=\"1\">"
      "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">"
      "0 0 0 1 0 0 1 1 0 0 1 0 0.5 0 0 1 0.5 0 0.5 1 0 0 0.5 0</DataArray></Points><Cells>"
      "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3 4 5 6 7</DataArray>"
      "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">8</DataArray>"
      "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">23</DataArray></Cells></Piece></UnstructuredGrid></VTKFile>\n";
  const Read_mesh mv = read_mesh_file(write(dir, "q8.vtu", vtu));
  REQUIRE(mv.quads.size() == 1);
  CHECK(mv.quadratic == 1);
}

TEST_CASE("mesh readers: counts the file cannot hold are refused before allocating", "[readers]") {
  const std::string dir = gq_test::temp_dir("readers_counts");
  // ASCII 4.1: a block that declares 2e9 nodes, then ends.
  const std::string a = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2000000000 1 2000000000\n2 1 0 2000000000\n1\n2\n";
  CHECK_THROWS_WITH(read_mesh_file(write(dir, "big.msh", a)), Catch::Contains("big.msh:") && Catch::Contains("truncated"));
  // A node tag that is not a number: a message naming the line, not "stol".
  const std::string t = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1 1 1\n2 1 0 1\nabc\n0 0 0\n$EndNodes\n";
  CHECK_THROWS_WITH(read_mesh_file(write(dir, "tag.msh", t)), Catch::Contains("tag.msh:7") && Catch::Contains("integer"));
  // Binary 4.1 declaring 2e9 nodes in a few bytes.
  std::string b = "$MeshFormat\n4.1 1 8\n";
  const int one = 1;
  b.append(reinterpret_cast<const char*>(&one), sizeof one);
  b += "\n$EndMeshFormat\n$Nodes\n";
  for (std::uint64_t v : {std::uint64_t(1), std::uint64_t(2000000000), std::uint64_t(1), std::uint64_t(2000000000)})
    b.append(reinterpret_cast<const char*>(&v), sizeof v);
  CHECK_THROWS_WITH(read_mesh_file(write(dir, "bigbin.msh", b)), Catch::Contains("bigbin.msh") && Catch::Contains("2000000000 nodes"));
}
