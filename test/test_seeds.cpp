#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/seeds.h"

#include <cmath>
#include <limits>

using namespace gearquad;
using Catch::Matchers::WithinAbs;

namespace {
std::array<int, 24> counts(const Seeds& s) {
  std::array<int, 24> n{};
  for (int c = 1; c <= 23; ++c) n[c] = s.n(c);
  return n;
}
} // namespace

TEST_CASE("seeds: requirement messages name the requirement and the numbers", "[seeds]") {
  std::array<int, 24> n{};
  n.fill(6);
  CHECK(check_requirements(n, false).empty());
  n[20] = 5;
  CHECK(check_requirements(n, false) == "R4 needs n4 = n18 = n20 = n9, got 6, 6, 5, 6");
  n.fill(6);
  n[10] = 4; n[5] = 4; n[19] = 4; n[21] = 4;
  CHECK(check_requirements(n, false).empty());
  CHECK(check_requirements(n, true).rfind("R8 needs n9 = n10, got 6, 4", 0) == 0);
  n.fill(2);
  n[3] = 3;
  CHECK(check_requirements(n, false).rfind("R6", 0) == 0);
}

TEST_CASE("seeds: explicit divisions are validated and distributed", "[seeds]") {
  const Decomposition d = decompose_tooth(make_rack_tooth(gq_test::paper_gear()));
  Seeding_options o;
  o.explicit_divisions = true;
  for (int c = 1; c <= 23; ++c) o.divisions[c] = {4, Distribution::uniform, 1.0};
  o.divisions[3] = o.divisions[15] = o.divisions[6] = {8, Distribution::geometric, 3.0};
  const Seeds s = seed_curves(d, o, true);
  CHECK(s.n(3) == 8);
  const auto& t = s.t[3];
  CHECK_THAT((t[8] - t[7]) / (t[1] - t[0]), WithinAbs(3.0, 1e-12));
  o.divisions[22].n = 5;
  CHECK_THROWS_WITH(seed_curves(d, o, false), Catch::Contains("R2 needs n1 = n22 = n13, got 4, 5, 4"));
}

TEST_CASE("seeds: the automatic scheme takes given counts and keeps its progressions", "[seeds]") {
  const Decomposition d = decompose_tooth(make_rack_tooth(gq_test::paper_gear()));
  Seeding_options o;
  o.nseg = 2;
  const Seeds own = seed_curves(d, o, true);
  CHECK(own.n(18) == 2);
  CHECK(own.n(3) == 13);
  o.counts_per_nseg = {2, 2, 6, 1};
  const Seeds paper = seed_curves(d, o, true);
  CHECK(paper.n(18) == 4);
  CHECK(paper.n(17) == 2);
  o.nseg = 3;
  o.counts_per_nseg = {2, 2, 6, 1};
  const Seeds s = seed_curves(d, o, true);
  for (int c : {4, 18, 20, 9, 5, 19, 21, 10}) CHECK(s.n(c) == 6);
  for (int c : {3, 15, 6}) CHECK(s.n(c) == 18);
  for (int c : {11, 17, 12}) CHECK(s.n(c) == 3);
  for (int c : {1, 2, 7, 8, 13, 14, 16, 22, 23}) CHECK(s.n(c) == 3);
  // c18 still grows from the c2 segment towards the c16 segment.
  const auto& t = s.t[18];
  CHECK(t[6] - t[5] > t[1] - t[0]);
  CHECK(s.t[9] == s.t[10]); // R8
  o.counts_per_nseg.III = 3;
  CHECK_THROWS_WITH(seed_curves(d, o, true), Catch::Contains("II = 2 and III = 3 differ"));
  CHECK_NOTHROW(seed_curves(d, o, false));
}

TEST_CASE("seeds: the automatic scheme satisfies R1-R8 over a sweep of gears", "[seeds]") {
  int seeded = 0;
  for (int z : {10, 20, 30, 60, 150})
    for (double aL : {14.5, 20.0, 25.0})
      for (double aR : {14.5, 22.0})
        for (double x : {-0.5, 0.0, 1.0})
          for (double rho : {0.1, 0.3})
            for (int nseg : {1, 2, 5, 8})
              for (bool shared : {false, true}) {
                auto p = gq_test::paper_gear();
                p.teeth = z;
                p.flank[0] = {aL, rho};
                p.flank[1] = {aR, rho};
                p.profile_shift = x;
                Tooth t;
                Decomposition d;
                try {
                  t = make_rack_tooth(p);
                  d = decompose_tooth(t);
                } catch (const Error&) {
                  continue;
                }
                Seeding_options o;
                o.nseg = nseg;
                const Seeds s = seed_curves(d, o, shared);
                CHECK(check_requirements(counts(s), shared).empty());
                if (shared) {
                  CHECK(s.t[9] == s.t[10]);
                  CHECK(s.t[11] == s.t[12]);
                }
                for (int c = 1; c <= 23; ++c) {
                  REQUIRE(s.n(c) >= 1);
                  CHECK(s.t[c].front() == 0.0);
                  CHECK(s.t[c].back() == 1.0);
                  for (int i = 0; i < s.n(c); ++i) CHECK(s.t[c][i + 1] > s.t[c][i]);
                }
                for (int c : {1, 2, 7, 8, 13, 14, 16, 22, 23}) CHECK(s.n(c) == nseg);
                ++seeded;
              }
  CHECK(seeded > 500);
}

TEST_CASE("seeds: progression helpers", "[seeds]") {
  const auto t = geometric_parameters(5, 16.0);
  CHECK_THAT((t[5] - t[4]) / (t[1] - t[0]), WithinAbs(16.0, 1e-12));
  CHECK_THAT((t[2] - t[1]) / (t[1] - t[0]), WithinAbs(2.0, 1e-12));
  CHECK(geometric_parameters(3, 1.0) == std::vector<double>{0.0, 1.0 / 3, 2.0 / 3, 1.0});
}

TEST_CASE("seeds: sizes that cannot fit in memory are refused before allocating, with the estimate", "[seeds]") {
  const Decomposition d = decompose_tooth(make_rack_tooth(gq_test::paper_gear()));
  Seeding_options o;
  // nseg 2^31 - 1: `n + 1` overflowed int (UBSan) before; now the estimate refuses it.
  o.nseg = std::numeric_limits<int>::max();
  CHECK_THROWS_WITH(seed_curves(d, o, true), Catch::Contains("nseg = 2147483647") && Catch::Contains("at least 1.29e+10") &&
                                                 Catch::Contains("base elements per tooth") && Catch::Contains("1e+07"));
  // given.II * nseg overflowed int with huge counts.
  o.nseg = 1000;
  o.counts_per_nseg = {std::numeric_limits<int>::max(), 2, 6, 1};
  CHECK_THROWS_WITH(seed_curves(d, o, false), Catch::Contains("counts_per_nseg") && Catch::Contains("base elements per tooth"));
  o.counts_per_nseg = {-1, 0, 0, 0};
  o.nseg = 2;
  CHECK_THROWS_WITH(seed_curves(d, o, false), Catch::Contains("counts_per_nseg II = -1"));
  // The paper's counts: 34 nseg^2 per tooth, exact when all counts are given.
  o.counts_per_nseg = {2, 2, 6, 1};
  o.nseg = 600; // 1.224e7
  CHECK_THROWS_WITH(seed_curves(d, o, true), Catch::Contains("give 1.22e+07 base elements per tooth"));
  o.nseg = 2;
  o.max_elements = 135;
  CHECK_THROWS_WITH(seed_curves(d, o, true), Catch::Contains("136 base elements per tooth") && Catch::Contains("limit of 135"));
  o.max_elements = 136;
  const Seeds s = seed_curves(d, o, true);
  CHECK(base_elements_per_tooth(s) == 136);
  CHECK_NOTHROW(check_base_mesh_size(s, 1, o));
  CHECK_THROWS_WITH(check_base_mesh_size(s, 2, o), Catch::Contains("136 base elements per tooth x 2 teeth = 272"));
  o.max_elements = 1e7;
  CHECK_THROWS_WITH(check_base_mesh_size(s, 100000, o), Catch::Contains("x 100000 teeth = 1.36e+07"));
  o.max_elements = std::nan("");
  CHECK_THROWS_WITH(seed_curves(d, o, true), Catch::Contains("max_elements"));
  // Explicit divisions: the counts' products, before the seeds are allocated.
  Seeding_options e;
  e.explicit_divisions = true;
  for (int c = 1; c <= 23; ++c) e.divisions[c] = {100000, Distribution::uniform, 1.0};
  CHECK_THROWS_WITH(seed_curves(d, e, true), Catch::Contains("the divisions give 8e+10 base elements per tooth"));
  for (int c = 1; c <= 23; ++c) e.divisions[c] = {4, Distribution::uniform, 1.0};
  e.divisions[3].distribution = Distribution::geometric;
  e.divisions[3].ratio = std::nan("");
  CHECK_THROWS_WITH(seed_curves(d, e, false), Catch::Contains("n3 ratio = nan"));
  CHECK_THROWS_WITH(geometric_parameters(std::numeric_limits<int>::max(), 2.0), Catch::Contains("limit of 100000000"));
  CHECK_THROWS_WITH(geometric_parameters(4, std::numeric_limits<double>::infinity()), Catch::Contains("ratio = inf"));
}
