// Running CalculiX without a shell, and the .frd/.dat readers, with stand-in programs (no ccx
// needed).
#include "test_common.h"

#include "gearquad/calculix.h"
#include "gearquad/error.h"

#include <filesystem>
#include <fstream>

using namespace gearquad;

namespace {

std::string fake_program(const std::string& dir, const std::string& name, const std::string& body) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << "#!/bin/sh\n" << body;
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

} // namespace

TEST_CASE("calculix: the job runs in its directory without a shell, with paths holding spaces and quotes",
          "[calculix]") {
  const std::string root = gq_test::temp_dir("ccx run");
  const std::string dir = root + "/it's a \"dir\" with spaces";
  std::filesystem::create_directories(dir);
  Ccx_options o;
  o.program = fake_program(root, "fake ccx",
                           "echo \"args: $1 $2\"; echo \"threads: $OMP_NUM_THREADS $CCX_NPROC_EQUATION_SOLVER\"; "
                           "pwd; touch \"$2.frd\"; echo ' Job finished'\n");
  o.threads = 2;
  const std::string log = run_ccx(dir, "my model", o);
  CHECK_THAT(log, Catch::Contains("args: -i my model"));
  CHECK_THAT(log, Catch::Contains("threads: 2 2"));
  CHECK_THAT(log, Catch::Contains(dir));
  CHECK(std::filesystem::exists(dir + "/my model.frd"));
  CHECK(std::filesystem::exists(dir + "/ccx.log"));
}

TEST_CASE("calculix: a missing, failing or unfinished program is an error quoting the log", "[calculix]") {
  const std::string dir = gq_test::temp_dir("ccx_fail");
  Ccx_options o;
  o.program = dir + "/no such ccx";
  CHECK_FALSE(ccx_available(o));
  CHECK_THROWS_WITH(run_ccx(dir, "m", o), Catch::Contains("no such ccx") && Catch::Contains("not found"));
  o.program = fake_program(dir, "failing", "echo '*ERROR in reading the input'; exit 3\n");
  CHECK_THROWS_WITH(run_ccx(dir, "m", o), Catch::Contains("*ERROR in reading") && Catch::Contains("ccx.log"));
  o.program = fake_program(dir, "silent", "echo 'nothing done'\n");
  CHECK_THROWS_WITH(run_ccx(dir, "m", o), Catch::Contains("CalculiX failed"));
  o.program = fake_program(dir, "fine", "echo ' Job finished'\n");
  o.threads = 0;
  CHECK_THROWS_WITH(run_ccx(dir, "m", o), Catch::Contains("threads"));
}

TEST_CASE("calculix: .frd and .dat blocks are read, the last one of each kind", "[calculix]") {
  const std::vector<std::string> frd = {
      "    1C",
      " -4  DISP        4    1",
      " -1         1 1.00000E+00 2.00000E+00 0.00000E+00",
      " -3",
      " -4  DISP        4    1",
      " -1         1 3.00000E+00-4.00000E+00 0.00000E+00",
      " -1         7 5.00000E-01 6.00000E+00 0.00000E+00",
      " -3"};
  const auto d = frd_block(frd, "DISP");
  REQUIRE(d.size() == 2);
  CHECK(d.at(1).at(0) == 3.0);
  CHECK(d.at(1).at(1) == -4.0);
  CHECK(d.at(7).at(1) == 6.0);
  CHECK_THROWS_WITH(frd_block(frd, "STRESS"), Catch::Contains("no STRESS block"));
  const std::vector<std::string> dat = {
      " displacements (vx,vy,vz) for set REFS and time  0.5000000E+00", "", "      9  1.0E-03  2.0E-03  0.0E+00",
      " displacements (vx,vy,vz) for set REFS and time  1.0000000E+00", "", "      9  4.0E-03  5.0E-03  0.0E+00",
      " forces (fx,fy,fz) for set RIM and time  1.0000000E+00", "      9  7.0E+00  8.0E+00  0.0E+00"};
  const auto r = dat_block(dat, "displacements (vx,vy,vz) for set REFS");
  REQUIRE(r.count(9) == 1);
  CHECK(r.at(9).at(0) == 4.0e-3);
}

TEST_CASE("calculix: contact force totals are read per contact pair, the last time of each", "[calculix]") {
  // As CalculiX 2.20 prints *CONTACT PRINT, SLAVE=..., MASTER=... / CF in the .dat file.
  auto block = [](const std::string& slave, const std::string& time, const std::string& forces, const std::string& area) {
    return std::vector<std::string>{"", " statistics for slave set " + slave + ", master set G2_T0_CONTACT and time  " + time, "",
                                    "   total surface force (fx,fy,fz) and moment about the origin (mx,my,mz)", "",
                                    "   " + forces, "", "   center of gravity and mean normal", "",
                                    "    4.274110E-03  3.000345E+01  0.0E+00  9.394465E-01  3.426944E-01  0.0E+00", "",
                                    "   moment about the center of gravity(mx,my,mz)", "", "    0.0E+00  0.0E+00 -6.611803E+00", "",
                                    "   area,  normal force (+ = tension) and shear force (size)", "", "    " + area};
  };
  std::vector<std::string> dat = block("G1_T0_CONTACT", "0.5000000E+00", "-1.0E+03 -2.0E+02 0.0E+00 0.0E+00 0.0E+00 3.0E+04",
                                       "1.0E+00 -1.0E+03 1.0E-01");
  for (const auto& l : block("G1_T0_CONTACT", "0.1000000E+01", "-3.999732E+03 -1.458795E+03 -8.9E-15 7.3E-06 -2.0E-05 1.199929E+05",
                             "4.318702E+00 -4.257455E+03 2.262152E-01"))
    dat.push_back(l);
  for (const auto& l : block("G1_TM1_CONTACT", "0.1000000E+01", "-1.0E+00 -2.0E+00 0.0E+00 0.0E+00 0.0E+00 5.0E+01", "2.0E-01 -2.2E+00 0.0E+00"))
    dat.push_back(l);
  const auto f = dat_contact_forces(dat);
  REQUIRE(f.size() == 2);
  CHECK(f[0].slave == "G1_T0_CONTACT");
  CHECK(f[0].master == "G2_T0_CONTACT");
  CHECK(f[0].time == 1.0);
  CHECK(f[0].force[0] == -3.999732e3);
  CHECK(f[0].force[1] == -1.458795e3);
  CHECK(f[0].moment[2] == 1.199929e5);
  CHECK(f[0].centroid[1] == 3.000345e1);
  CHECK(f[0].area == 4.318702);
  CHECK(f[0].normal_force == -4.257455e3);
  CHECK(f[1].slave == "G1_TM1_CONTACT");
  CHECK(f[1].moment[2] == 50.0);
  // A block cut short is an error, not a silent zero.
  dat.resize(dat.size() - 4);
  CHECK_THROWS_WITH(dat_contact_forces(dat), Catch::Contains("cut short"));
}

TEST_CASE("calculix: ccx's progress lines and the likely cause of a failure are read from its log", "[calculix]") {
  Ccx_progress p;
  CHECK_FALSE(p.feed(" increment 3 attempt 1 "));
  CHECK_FALSE(p.feed(" actual step time=3.500000e-01"));
  CHECK_FALSE(p.feed(" iteration 1"));
  CHECK_FALSE(p.feed(" no convergence"));
  CHECK_FALSE(p.feed(" iteration 2"));
  const auto done = p.feed(" convergence; the increment size is increased to 2.250000e-01");
  REQUIRE(done);
  CHECK(*done == "increment 3 (attempt 1): step time 0.35 of 1, converged in 2 iterations");
  const auto cut = p.feed(" the increment size is decreased to 3.125000e-03");
  REQUIRE(cut);
  CHECK_THAT(*cut, Catch::Contains("decreased"));
  // Causes, from logs as ccx 2.20 writes them.
  const std::string start = " increment 1 attempt 1 \n iteration 1\n Number of contact spring elements=";
  CHECK_THAT(ccx_failure_hint(start + "0\n no convergence\n *ERROR: too many cutbacks\n"), Catch::Contains("no contact closed at the start"));
  CHECK_THAT(ccx_failure_hint(start + "320\n no convergence\n *ERROR: too many cutbacks\n"),
             Catch::Contains("too many cutbacks before the first increment converged"));
  CHECK_THAT(ccx_failure_hint(start + "320\n convergence\n increment 2 attempt 1 \n *ERROR: too many cutbacks\n"),
             Catch::Contains("too coarse"));
  CHECK_THAT(ccx_failure_hint(start + "320\n *ERROR in spooles: matrix found to be singular\n"), Catch::Contains("rigid-body motion"));
  CHECK_THAT(ccx_failure_hint(" *ERROR reading *BOUNDARY: node 12 is not defined\n\n"),
             Catch::Contains("rejected the input") && Catch::Contains("node 12 is not defined"));
  CHECK_THAT(ccx_failure_hint(" *ERROR in e_c3d: nonpositive jacobian determinant in element 7\n"), Catch::Contains("inverted"));
  CHECK_THAT(ccx_failure_hint(start + "320\n"), Catch::Contains("stopped before the end"));
}
