// The mesh cycle (cycle.h): the plan from the geometry, and a short cycle solved with CalculiX.
#include "gearquad/cycle.h"
#include "gearquad/job.h"

#include "test_common.h"

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace gearquad;

namespace {

Job paper_job() { return read_job(std::string(GEARQUAD_DATA_DIR) + "/paper_pair.toml"); }

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A short cycle of the paper's pair: double contact, the pitch point (single), double contact.
Cycle_options short_cycle(const Cycle_setup& plan) {
  Cycle_options o;
  const double p = plan.pitch1 * 180 / pi;
  const double single_half = 0.5 * (plan.single_end_deg.at(0) - plan.single_begin_deg.at(0));
  const double d = 0.5 * (single_half + 0.5 * p); // the middle of the double-contact zone
  const double pp = plan.rotation_pitch_point * 180 / pi;
  o.positions = 3;
  o.from_deg = pp + d;
  o.to_deg = pp - d;
  return o;
}

} // namespace

TEST_CASE("cycle: the plan from the geometry (positions, section, single-contact limits)", "[cycle]") {
  const Job job = paper_job();
  const Cycle_setup s = plan_cycle(job, Cycle_options{});
  REQUIRE(s.rotations.size() == 24);
  const double p = s.pitch1 * 180 / pi;
  CHECK(p == Approx(12.0));
  CHECK(s.step_deg == Approx(p / 20));
  // Positions i and i + 20 are one pitch apart, in the sense of motion (rotation1 decreasing).
  CHECK(s.rotations[0] - s.rotations[20] == Approx(s.pitch1));
  CHECK(s.roll_deg.back() > s.roll_deg.front());
  // Contact ratio about 1.7: up to two pairs, teeth -1..1 in contact, one more each side.
  CHECK(s.contact_ratio > 1.6);
  CHECK(s.contact_ratio < 1.8);
  CHECK(s.section_teeth == 5);
  // Single contact spans (2 - eps) pitches; gear 1's contact climbs from LPSTC to HPSTC.
  REQUIRE(s.single_begin_deg.size() >= 1);
  REQUIRE(s.single_end_deg.size() >= 1);
  CHECK(s.single_end_deg[0] - s.single_begin_deg[0] == Approx((2 - s.contact_ratio) * p).epsilon(1e-6));
  CHECK(s.lpstc_radius1 < 30.0);
  CHECK(s.hpstc_radius1 > 30.0);
  // The unloaded analysis agrees: one pair exactly between the limits, two outside.
  for (std::size_t i = 0; i < s.rotations.size(); ++i) {
    bool single = false;
    for (std::size_t k = 0; k < s.single_begin_deg.size(); ++k)
      for (double e : s.single_end_deg)
        single = single || (s.roll_deg[i] > s.single_begin_deg[k] && s.roll_deg[i] < e && e - s.single_begin_deg[k] < p);
    INFO("position " << i << " roll " << s.roll_deg[i]);
    CHECK(s.pairs_unloaded[i] == (single ? 1 : 2));
    // Unmodified involutes: no unloaded transmission error (gear 2 angle, rad).
    CHECK(std::abs(s.te_unloaded_rad[i]) < 1e-9);
  }
}

TEST_CASE("cycle: ISO 6336-1 method B stiffness of the paper's pair", "[cycle]") {
  const Job job = paper_job();
  const Iso6336_stiffness iso = iso6336_mesh_stiffness(job, 1.7);
  // q' = C1 + C2/30 + C3/30 for x = 0; C_B = 1 + 0.5 (1.2 - 1.25) for h_fP = 1.25 m, alpha 20 deg.
  CHECK(iso.q_prime == Approx(0.04723 + (0.15551 + 0.25791) / 30));
  CHECK(iso.C_B == Approx(0.975));
  CHECK(iso.c_prime == Approx(0.8 * 0.975 / iso.q_prime));
  CHECK(iso.c_gamma_alpha == Approx(iso.c_prime * (0.75 * 1.7 + 0.25)));
}

TEST_CASE("cycle: bad ranges are refused with the option named", "[cycle]") {
  const Job job = paper_job();
  Cycle_options o;
  o.positions = 4;
  CHECK_THROWS_WITH(plan_cycle(job, o), Catch::Contains("--positions 4"));
  o.from_deg = 1.0;
  CHECK_THROWS_WITH(plan_cycle(job, o), Catch::Contains("--from and --to"));
  o.to_deg = 1.0;
  CHECK_THROWS_WITH(plan_cycle(job, o), Catch::Contains("equal"));
}

TEST_CASE("cycle: short cycle, load shares add up to 1, torque balance, --jobs 2 equals --jobs 1", "[cycle][ccx]") {
  Job job = paper_job();
  // Coarse and quick: the automatic contact refinement with 6 elements across the contact (half
  // the default), no smoothing. (The job's level-4 circle at every contact is too coarse at the
  // double-contact positions: the pressure integral then misses 6-17 % of the torque.)
  job.smoothing_enabled = false;
  job.model.contact_elements = 6;
  const Cycle_options o = short_cycle(plan_cycle(job, Cycle_options{}));
  const std::string base = std::string(GEARQUAD_BINARY_DIR) + "/test_cycle_out";
  std::filesystem::remove_all(base);
  Cycle_options o2 = o, o1 = o;
  o2.jobs = 2;
  o1.jobs = 1;
  const Cycle_result par = run_cycle(job, o2, base + "/jobs2");
  const Cycle_result ser = run_cycle(job, o1, base + "/jobs1");
  REQUIRE(par.positions.size() == 3);
  for (const Cycle_position& p : par.positions) {
    INFO("position " << p.index << ": " << p.error);
    REQUIRE(p.ok);
    // The pairs carry the torque: sum F_i lever1_i / T = 1 within 1 % (CalculiX's own contact
    // forces: the long cycle holds 0.14 %; the nodal pressure integral read 5-7 % high here).
    double shares = 0, torque_shares = 0;
    for (const Cycle_pair& q : p.pairs) { shares += q.share; torque_shares += q.torque_share; }
    CHECK(shares == Approx(1.0).epsilon(1e-12));
    CHECK(std::abs(torque_shares - 1.0) < 0.01);
    // Gear 2's rim reaction balances the torque the contacts transmit.
    CHECK(std::abs(p.torque_balance_error) < 0.005);
    CHECK(p.te_loaded_um > 0);
    CHECK(p.mesh_stiffness > 5);
    CHECK(p.mesh_stiffness < 40);
  }
  // Double, single, double contact: shares about 0.5 / 1 / 0.5.
  CHECK(par.positions[0].pairs.size() == 2);
  REQUIRE(par.positions[1].pairs.size() == 1);
  CHECK(par.positions[1].pairs[0].torque_share == Approx(1.0).margin(0.01));
  CHECK(par.positions[2].pairs.size() == 2);
  for (std::size_t i : {0, 2})
    for (const Cycle_pair& q : par.positions[i].pairs) {
      CHECK(q.share > 0.2);
      CHECK(q.share < 0.8);
    }
  // Single contact deflects more than double: the stiffness is lower there.
  CHECK(par.positions[1].mesh_stiffness < par.positions[0].mesh_stiffness);
  CHECK(par.positions[1].mesh_stiffness < par.positions[2].mesh_stiffness);
  // Parallel and serial give the same results, file for file.
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string d = "/" + cycle_position_dir(i) + "/results.json";
    std::string a = slurp(base + "/jobs2" + d), b = slurp(base + "/jobs1" + d);
    auto strip = [](std::string s) { // timings differ, nothing else may
      std::string out;
      std::istringstream in(s);
      for (std::string line; std::getline(in, line);)
        if (line.find("\"seconds_") == std::string::npos) out += line + "\n";
      return out;
    };
    CHECK(strip(a) == strip(b));
    CHECK(!a.empty());
  }
  CHECK(cycle_csv(par) == cycle_csv(ser));
  // A rerun reuses every complete position without solving.
  const Cycle_result again = run_cycle(job, o2, base + "/jobs2");
  for (const Cycle_position& p : again.positions) {
    CHECK(p.reused);
    CHECK(p.seconds_ccx == par.positions[p.index].seconds_ccx);
  }
  CHECK(cycle_csv(again) == cycle_csv(par));
  // One row per position and pair, and a time series of both gears' fields.
  const std::string csv = cycle_csv(par);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 2 + 1 + 2);
  const std::string pvd = cycle_pvd(par);
  CHECK(pvd.find("pos_002/results_gear2.vtu") != std::string::npos);
  CHECK(std::filesystem::file_size(base + "/jobs2/pos_001/results_gear1.vtu") > 1000);
}

TEST_CASE("cycle: --plan writes self-contained decks and task lists, --collect names what is missing", "[cycle]") {
  const Job job = paper_job();
  Cycle_options o;
  o.positions = 2;
  o.from_deg = 3.3;
  o.to_deg = 2.7;
  o.automatic_contact = false;
  o.ccx.program = "my ccx";
  const std::string dir = std::string(GEARQUAD_BINARY_DIR) + "/test_cycle_plan/it's here";
  std::filesystem::remove_all(std::string(GEARQUAD_BINARY_DIR) + "/test_cycle_plan");
  const Cycle_setup s = write_cycle_plan(job, o, dir);
  REQUIRE(s.rotations.size() == 2);
  const std::string tasks = slurp(dir + "/tasks.txt");
  CHECK(std::count(tasks.begin(), tasks.end(), '\n') == 2);
  // Paths and the program quoted for the shell (a space and a quote in them).
  CHECK(tasks.find("cd '" + std::string(GEARQUAD_BINARY_DIR) + "/test_cycle_plan/it'\\''s here/pos_001' && ") != std::string::npos);
  CHECK(tasks.find("'my ccx' -i model") != std::string::npos);
  CHECK(slurp(dir + "/cycle.sbatch").find("#SBATCH --array=0-1") != std::string::npos);
  CHECK(slurp(dir + "/run_parallel.sh").find("parallel --joblog parallel.log") != std::string::npos);
  CHECK(slurp(dir + "/pos_000/model.inp").find("*CONTACT PAIR") != std::string::npos);
  // Collecting before the decks ran: every position fails, naming the task list.
  Cycle_options c = o;
  c.collect_only = true;
  const Cycle_result r = run_cycle(job, c, dir);
  REQUIRE(r.failed() == 2);
  CHECK_THAT(r.positions[0].error, Catch::Contains("tasks.txt"));
  // A deck planned with another job is refused.
  Job other = job;
  other.torque *= 2;
  const Cycle_result w = run_cycle(other, c, dir);
  CHECK_THAT(w.positions[1].error, Catch::Contains("not this job's model"));
}
