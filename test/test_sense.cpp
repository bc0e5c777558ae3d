// Either sense of rotation (issue 12): a job driven through gear 1's left flanks is run as its
// mirror image (job.h mirror_job / driving_frame_job). The mirrored job's values, its teeth
// against the mirrored teeth, the reversed deck against the deck of the job swapped by hand,
// and a reversed position solved with CalculiX.
#include "gearquad/cycle.h"
#include "gearquad/error.h"
#include "gearquad/fe_model.h"
#include "gearquad/job.h"
#include "gearquad/pipeline.h"

#include "test_common.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

using namespace gearquad;

namespace {

const std::string data = GEARQUAD_DATA_DIR;

Job asym() { return read_job(data + "/pairs/asymmetric_35_20.toml"); }

std::string write_file(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// Largest distance between tooth a's curves and tooth b's curves mirrored (x -> -x), the names
// swapped left <-> right and the top land and bottom rim reversed, over `n` samples per curve.
double mirror_distance(const Tooth& a, const Tooth& b, int n = 50) {
  using C = Boundary_curve;
  auto partner = [](C c) {
    switch (c) {
    case C::left_fillet: return C::right_fillet;
    case C::right_fillet: return C::left_fillet;
    case C::left_profile: return C::right_profile;
    case C::right_profile: return C::left_profile;
    case C::left_rim_side: return C::right_rim_side;
    case C::right_rim_side: return C::left_rim_side;
    default: return c;
    }
  };
  double worst = 0;
  for (int k = 0; k < boundary_curve_count; ++k) {
    const C c = static_cast<C>(k);
    const bool reversed = c == C::top_land || c == C::bottom_rim;
    for (int i = 0; i <= n; ++i) {
      const double t = double(i) / n;
      const Vec2 p = a.curve(c).point(t), q = b.curve(partner(c)).point(reversed ? 1 - t : t);
      worst = std::max(worst, norm(p - Vec2{-q.x, q.y}));
    }
  }
  return worst;
}

} // namespace

TEST_CASE("sense: the mirrored job's values (flanks swapped, areas mirrored, rotation negated)", "[sense]") {
  Job job = asym();
  CHECK(job.driving_flanks == right_flank);
  CHECK(!job.mirrored);
  CHECK(driving_pressure_angle_deg(job, 1) == 20.0);
  job.refinement.at_pitch_point = false;
  job.refinement.rotation_deg = 1.25;
  Area_spec curve;
  curve.base = Area_spec::Base::curve_point;
  curve.curve = "left_fillet";
  curve.t = 0.3;
  curve.tooth = 1;
  curve.radius = 0.5;
  Area_spec land = curve;
  land.curve = "top_land";
  land.tooth = -1;
  Area_spec point;
  point.base = Area_spec::Base::point;
  point.centre = {1.5, 30.0};
  point.radius = 0.5;
  Area_spec poly;
  poly.base = Area_spec::Base::polygon;
  poly.polygon = {{1, 30}, {2, 30}, {2, 31}};
  for (const Area_spec& a : {curve, land, point, poly}) job.refinement.areas.push_back(a);
  job.driving_flanks = left_flank;

  const Job m = driving_frame_job(job);
  CHECK(m.driving_flanks == right_flank);
  CHECK(m.mirrored);
  for (int g = 0; g < 2; ++g) {
    CHECK(m.gears[g].rack.flank[right_flank].pressure_angle_deg == 35.0);
    CHECK(m.gears[g].rack.flank[left_flank].pressure_angle_deg == 20.0);
    CHECK(driving_pressure_angle_deg(m, g + 1) == 35.0);
    CHECK(driving_pressure_angle_deg(job, g + 1) == 35.0); // the job's loaded flank, as the job gives it
  }
  CHECK(m.refinement.rotation_deg == -1.25);
  const std::size_t n0 = job.refinement.areas.size() - 4; // the file's Q, T, C: the same roles
  for (std::size_t i = 0; i < n0; ++i) CHECK(m.refinement.areas[i].base == job.refinement.areas[i].base);
  const Area_spec& mc = m.refinement.areas[n0];
  CHECK(mc.curve == "right_fillet");
  CHECK(mc.t == 0.3);
  CHECK(mc.tooth == -1);
  const Area_spec& ml = m.refinement.areas[n0 + 1];
  CHECK(ml.curve == "top_land");
  CHECK(ml.t == Approx(0.7).margin(1e-15));
  CHECK(ml.tooth == 1);
  CHECK(m.refinement.areas[n0 + 2].centre.x == -1.5);
  CHECK(m.refinement.areas[n0 + 2].centre.y == 30.0);
  const auto& mp = m.refinement.areas[n0 + 3].polygon;
  REQUIRE(mp.size() == 3);
  CHECK((mp[0].x == -2 && mp[0].y == 31 && mp[2].x == -1 && mp[2].y == 30));
  // Idempotent, and the mirror of the mirror is the job.
  const Job mm = driving_frame_job(m);
  CHECK(mm.refinement.rotation_deg == m.refinement.rotation_deg);
  const Job back = mirror_job(m);
  CHECK(back.driving_flanks == left_flank);
  CHECK(!back.mirrored);
  CHECK(back.refinement.rotation_deg == 1.25);
  CHECK(back.refinement.areas[n0].curve == "left_fillet");
  CHECK(back.refinement.areas[n0 + 1].t == Approx(0.3).margin(1e-15));
  CHECK(back.refinement.areas[n0 + 3].polygon[0].x == 1);
  CHECK(back.gears[0].rack.flank[right_flank].pressure_angle_deg == 20.0);
  // A right-driving job is its own frame.
  job.driving_flanks = right_flank;
  CHECK(driving_frame_job(job).refinement.rotation_deg == 1.25);
  CHECK(!driving_frame_job(job).mirrored);
}

TEST_CASE("sense: the mirrored teeth are the teeth mirrored (rack and profile CSV)", "[sense]") {
  // Rack teeth: swapping the flank parameters mirrors the tooth, curve for curve.
  for (const char* f : {"/pairs/asymmetric_35_20.toml", "/asymmetric.toml"}) {
    INFO(f);
    const Job job = read_job(data + f);
    const Job m = mirror_job(job);
    for (int g = 1; g <= static_cast<int>(job.gears.size()); ++g) {
      const Tooth a = make_tooth(job, g), b = make_tooth(m, g);
      CHECK(mirror_distance(a, b) < 1e-9 * a.tip_radius);
      CHECK(a.base_radius[left_flank] == b.base_radius[right_flank]);
    }
  }
  // A tooth from points: the asymmetric 20/30 rack tooth sampled into a profile CSV, read
  // mirrored, against the rack tooth with its flanks swapped.
  const Job rack = read_job(data + "/asymmetric.toml");
  const Tooth t = make_tooth(rack, 1);
  std::string csv = "curve,x,y\n";
  using C = Boundary_curve;
  for (C c : {C::top_land, C::left_profile, C::right_profile, C::left_fillet, C::right_fillet})
    for (int i = 0; i <= 80; ++i) {
      const Vec2 p = t.curve(c).point(i / 80.0);
      char b[120];
      std::snprintf(b, sizeof b, "%s,%.17g,%.17g\n", to_string(c), p.x, p.y);
      csv += b;
    }
  const std::string dir = gq_test::temp_dir("sense_csv");
  Job pts;
  pts.gears.resize(1);
  pts.gears[0].from_points = true;
  pts.gears[0].profile_csv = write_file(dir, "tooth.csv", csv);
  pts.gears[0].profile.teeth = rack.gears[0].rack.teeth;
  pts.gears[0].profile.rim_inner_radius = t.rim_radius;
  const Tooth from_points = make_tooth(pts, 1);
  const Job mpts = mirror_job(pts);
  CHECK(mpts.gears[0].mirror_points);
  const Tooth mirrored = make_tooth(mpts, 1);
  CHECK(mirror_distance(from_points, mirrored) < 1e-9 * t.tip_radius);
  // and the mirrored points follow the rack tooth with swapped flanks (within the spline's fit)
  const Tooth swapped = make_tooth(mirror_job(rack), 1);
  const Curve& a = mirrored.curve(C::right_profile);
  const Curve& b = swapped.curve(C::right_profile);
  for (double s : {0.1, 0.5, 0.9}) CHECK(norm(a.point(s) - b.point(s)) < 1e-4);
  CHECK(!mirror_job(mpts).gears[0].mirror_points);
}

TEST_CASE("sense: driving_flanks errors name the key and the values", "[sense]") {
  const std::string dir = gq_test::temp_dir("sense_errors");
  std::ifstream in(data + "/pairs/asymmetric_35_20.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string key = "torque = 300.0\n";
  REQUIRE(text.find(key) != std::string::npos);
  auto with = [&](const std::string& line) {
    std::string t = text;
    t.replace(t.find(key), key.size(), key + line + "\n");
    return write_file(dir, "job.toml", t);
  };
  CHECK_THROWS_WITH(read_job(with("driving_flanks = \"up\"")),
                    Catch::Contains("'pair.driving_flanks' = 'up'") && Catch::Contains("\"right\"") && Catch::Contains("\"left\""));
  CHECK_THROWS_WITH(read_job(with("driving_flanks = 1")), Catch::Contains("'pair.driving_flanks' must be a string"));
  CHECK_THROWS_WITH(parse_driving_flanks("Left", "--driving-flanks"), Catch::Contains("--driving-flanks = 'Left'"));
  Job bad = asym();
  bad.driving_flanks = static_cast<Flank>(2);
  CHECK_THROWS_WITH(check_job(bad), Catch::Contains("'pair.driving_flanks' = 2"));
  CHECK_THROWS_WITH(make_tooth(bad, 1), Catch::Contains("'pair.driving_flanks' = 2"));
  CHECK(read_job(with("driving_flanks = \"left\"")).driving_flanks == left_flank);
  CHECK(read_job(with("driving_flanks = \"right\"")).driving_flanks == right_flank);
}

TEST_CASE("sense: the reversed deck is the deck of the job with its flanks swapped by hand", "[sense]") {
  Job reversed = asym();
  reversed.driving_flanks = left_flank;
  const Job hand = read_job(data + "/pairs/asymmetric_20_35.toml");
  const Model_options mo;
  const std::string deck = write_inp(make_pair_model(driving_frame_job(reversed), mo), Dialect::calculix);
  CHECK(deck == write_inp(make_pair_model(hand, mo), Dialect::calculix));
  // ... and not the forward deck (the 35 deg flanks carry the load, not the 20 deg ones).
  CHECK(deck != write_inp(make_pair_model(asym(), mo), Dialect::calculix));
  // Off the pitch point: the job's rotation r is the hand-swapped job's -r.
  Job r2 = reversed, h2 = hand;
  r2.refinement.at_pitch_point = h2.refinement.at_pitch_point = false;
  const double pp = rotation_at_pitch_point(make_tooth(hand, 1), make_tooth(hand, 2), hand.centre_distance) * 180 / pi;
  h2.refinement.rotation_deg = pp - 2.0;
  r2.refinement.rotation_deg = -(pp - 2.0);
  CHECK(write_inp(make_pair_model(driving_frame_job(r2), mo), Dialect::calculix) ==
        write_inp(make_pair_model(h2, mo), Dialect::calculix));
  // The cycle plans the reversed job as the hand-swapped one, --from/--to negated.
  Cycle_options o;
  o.positions = 2;
  o.from_deg = -(pp + 1.0);
  o.to_deg = -(pp - 1.0);
  const Cycle_setup sr = plan_cycle(reversed, o);
  Cycle_options oh = o;
  oh.from_deg = pp + 1.0;
  oh.to_deg = pp - 1.0;
  const Cycle_setup sh = plan_cycle(hand, oh);
  CHECK(sr.rotations == sh.rotations);
  CHECK(sr.contact_ratio == sh.contact_ratio);
  CHECK(sr.driving_flanks == left_flank);
  CHECK(sr.mirrored);
  CHECK(sr.loaded_pressure_angle_deg[0] == 35.0);
  CHECK(sh.driving_flanks == right_flank);
  const Cycle_setup sf = plan_cycle(asym(), Cycle_options{});
  CHECK(sf.loaded_pressure_angle_deg[1] == 20.0);
  CHECK(sf.contact_ratio > sr.contact_ratio); // the 20 deg flanks have the longer path of contact
  CHECK(position_job(reversed, sr, 0, o).refinement.rotation_deg == position_job(hand, sh, 0, oh).refinement.rotation_deg);
}

TEST_CASE("sense: a pair of asymmetric teeth from points: the reversed deck is the deck of the points mirrored by hand", "[sense]") {
  // The 20/30 deg rack tooth of data/asymmetric.toml (0.05 mm thinning) as points, both gears.
  Job rack = read_job(data + "/asymmetric.toml");
  rack.gears[0].rack.thinning = 0.05;
  const Tooth t = make_tooth(rack, 1);
  using C = Boundary_curve;
  auto csv = [&](bool mirrored) {
    std::string out = "curve,x,y\n";
    for (C c : {C::top_land, C::left_profile, C::right_profile, C::left_fillet, C::right_fillet}) {
      C name = c; // mirrored by hand: x -> -x, left <-> right, the top land from left to right again
      if (mirrored && c == C::left_profile) name = C::right_profile;
      if (mirrored && c == C::right_profile) name = C::left_profile;
      if (mirrored && c == C::left_fillet) name = C::right_fillet;
      if (mirrored && c == C::right_fillet) name = C::left_fillet;
      for (int i = 0; i <= 60; ++i) {
        const double u = (c == C::top_land && mirrored ? 60 - i : i) / 60.0; // the same samples, reversed
        const Vec2 p = t.curve(c).point(u);
        char b[120];
        std::snprintf(b, sizeof b, "%s,%.17g,%.17g\n", to_string(name), mirrored ? -p.x : p.x, p.y);
        out += b;
      }
    }
    return out;
  };
  const std::string dir = gq_test::temp_dir("sense_csv_pair");
  auto pair = [&](const std::string& file) {
    Job j = read_job(data + "/paper_pair.toml");
    for (Gear_spec& g : j.gears) {
      g = Gear_spec{};
      g.from_points = true;
      g.profile_csv = file;
      g.profile.teeth = 30;
      g.profile.rim_inner_radius = t.rim_radius;
    }
    j.smoothing_enabled = false;
    return j;
  };
  Job reversed = pair(write_file(dir, "tooth.csv", csv(false)));
  reversed.driving_flanks = left_flank;
  const Job hand = pair(write_file(dir, "tooth_mirrored.csv", csv(true)));
  Model_options mo;
  mo.contact_elements = 6;
  const std::string deck = write_inp(make_pair_model(driving_frame_job(reversed), mo), Dialect::calculix);
  const std::string hand_deck = write_inp(make_pair_model(hand, mo), Dialect::calculix);
  CHECK(deck == hand_deck);
  reversed.driving_flanks = right_flank;
  CHECK(deck != write_inp(make_pair_model(reversed, mo), Dialect::calculix));
}

TEST_CASE("sense: a reversed position solved, forces and torque balanced", "[sense][ccx]") {
  Job reversed = asym();
  reversed.driving_flanks = left_flank;
  reversed.smoothing_enabled = false;
  reversed.model.contact_elements = 6; // coarse and quick, as test_cycle's short cycle
  const Job hand = read_job(data + "/pairs/asymmetric_20_35.toml");
  const double pp = rotation_at_pitch_point(make_tooth(hand, 1), make_tooth(hand, 2), hand.centre_distance) * 180 / pi;
  Cycle_options o;
  o.positions = 1;
  o.from_deg = o.to_deg = -pp; // the job's own frame: the pitch point of the 35 deg flanks
  const std::string dir = std::string(GEARQUAD_BINARY_DIR) + "/test_sense_out";
  std::filesystem::remove_all(dir);
  const Cycle_result r = run_cycle(reversed, o, dir);
  REQUIRE(r.positions.size() == 1);
  const Cycle_position& p = r.positions[0];
  INFO(p.error);
  REQUIRE(p.ok);
  CHECK(r.setup.rotations[0] == Approx(pp * pi / 180).epsilon(1e-12));
  CHECK(std::abs(p.torque_balance_error) < 0.005);
  CHECK(std::abs(p.force_balance_error) < 0.01);
  double torque_shares = 0;
  for (const Cycle_pair& q : p.pairs) torque_shares += q.torque_share;
  CHECK(std::abs(torque_shares - 1.0) < 0.01);
  // One pair at the pitch point carries the load: Hertz at its force (few elements across here).
  REQUIRE(!p.pairs.empty());
  const Cycle_pair& main_pair = *std::max_element(p.pairs.begin(), p.pairs.end(),
                                                  [](const Cycle_pair& a, const Cycle_pair& b) { return a.normal_force < b.normal_force; });
  CHECK(main_pair.torque_share > 0.95);
  CHECK(std::abs(main_pair.p_max / main_pair.hertz_p_max - 1.0) < 0.05);
  CHECK(p.te_loaded_um > 0);
  const std::string json = cycle_json(r, "reversed");
  CHECK(json.find("\"driving_flanks\": \"left\"") != std::string::npos);
  CHECK(json.find("\"frame\": \"mirrored\"") != std::string::npos);
}

TEST_CASE("sense: make_pair_model and run_mesh take a left-driving job's mirror image themselves, IIa and IIIa swapped", "[sense]") {
  Job reversed = asym();
  reversed.driving_flanks = left_flank;
  const Job hand = read_job(data + "/pairs/asymmetric_20_35.toml");
  const Model_options mo;
  // The library's entry points, not driving_frame_job by the caller.
  const std::string deck = write_inp(make_pair_model(reversed, mo), Dialect::calculix);
  CHECK(deck == write_inp(make_pair_model(hand, mo), Dialect::calculix));
  // Side-specific counts (one tooth: several teeth share their rim sides and need II = III).
  Job r1 = reversed, h1 = hand, u1 = hand;
  r1.section_teeth = h1.section_teeth = u1.section_teeth = 1;
  r1.seeding.counts_per_nseg = {2, 3, 6, 1}; // IIa (c18, left side) != IIIa (c19, right side)
  h1.seeding.counts_per_nseg = {3, 2, 6, 1}; // the mirror's sides
  u1.seeding.counts_per_nseg = {2, 3, 6, 1};
  Run_options ro;
  ro.gear = 2;
  auto same_mesh = [](const Mesh_run& a, const Mesh_run& b) {
    if (a.mesh().number_of_vertices() != b.mesh().number_of_vertices() || a.mesh().number_of_faces() != b.mesh().number_of_faces())
      return false;
    for (Vertex_index v : a.mesh().vertices())
      if (a.mesh().point(v) != b.mesh().point(v)) return false;
    return true;
  };
  const Mesh_run m = run_mesh(r1, ro);
  CHECK(same_mesh(m, run_mesh(h1, ro)));
  CHECK(!same_mesh(m, run_mesh(u1, ro)));
  // Explicit divisions are per side of the decomposition: refused, not silently left unmirrored.
  Job explicit_div = reversed;
  explicit_div.seeding.explicit_divisions = true;
  CHECK_THROWS_WITH(driving_frame_job(explicit_div), Catch::Matchers::Contains("mesh.divisions"));
}

TEST_CASE("sense: a left-driving job's profile-CSV errors name the file's own curves", "[sense]") {
  // The CSV's left_profile ends 0.05 mm away from its left_fillet's start: the left-driving job
  // meshes the mirror image, but the message must name the curves as the file has them.
  const std::string src = gq_test::file_contents(data + "/profiles/tip_relief.csv");
  std::istringstream in(src);
  std::string line, csv;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  std::size_t last_left_profile = 0;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind("left_profile,", 0) == 0) last_left_profile = i;
  REQUIRE(last_left_profile > 0);
  {
    std::string& l = lines[last_left_profile];
    const auto c1 = l.find(','), c2 = l.find(',', c1 + 1);
    const double x = std::stod(l.substr(c1 + 1, c2 - c1 - 1)) + 0.05;
    l = "left_profile," + std::to_string(x) + l.substr(c2);
  }
  for (const auto& l2 : lines) csv += l2 + "\n";
  const std::string dir = gq_test::temp_dir("sense_csv_error");
  Job job;
  job.gears.resize(1);
  job.gears[0].from_points = true;
  job.gears[0].profile_csv = write_file(dir, "gap.csv", csv);
  job.gears[0].profile.teeth = 20;
  for (const Flank f : {right_flank, left_flank}) {
    job.driving_flanks = f;
    const Job frame = driving_frame_job(job);
    CHECK(frame.gears[0].mirror_points == (f == left_flank));
    try {
      (void)make_tooth(frame, 1);
      FAIL("a 0.05 mm gap between left_profile and left_fillet was accepted");
    } catch (const Error& e) {
      const std::string m = e.what();
      INFO(m);
      CHECK(m.find("left_fillet must start where left_profile ends") != std::string::npos);
      CHECK(m.find("right_fillet") == std::string::npos);
    }
  }
}
