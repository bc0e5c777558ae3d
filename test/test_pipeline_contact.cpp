// The automatic contact refinement's element size rule (contact_element_size, pipeline.h):
// unit level, no CalculiX.
#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/pipeline.h"

#include <cmath>

using namespace gearquad;
using Catch::Matchers::WithinRel;

TEST_CASE("contact rule: a convex-concave contact gets more elements than an involute one of the same Hertz width", "[contact_rule]") {
  const double b = 0.11;
  // The paper's involute pair at the pitch point (equal convex flanks, R = 10.26 mm): the
  // reference, 2 b / n exactly.
  const double involute = contact_element_size(b, 1 / 10.26, 1 / 10.26, 12);
  CHECK_THAT(involute, WithinRel(2 * b / 12, 1e-12));
  // The cycloidal pair's contacts (data/pairs/cycloidal.toml): convex 6.01 mm on concave
  // -10.81 mm, and concave -7.89 mm under convex 4.34 mm.
  for (const auto& [k1, k2] : {std::pair{1 / 6.01, -1 / 10.81}, std::pair{-1 / 7.89, 1 / 4.34}}) {
    const double cycloidal = contact_element_size(b, k1, k2, 12);
    const double r_eff = 1 / (k1 + k2), r_min = 1 / std::max(std::abs(k1), std::abs(k2));
    CHECK(cycloidal < involute / 4); // R_eff / min|R| = 2.25 and 2.22: n scaled by 4.5 and 4.4
    CHECK_THAT(2 * b / cycloidal, WithinRel(12 * 2 * r_eff / r_min, 1e-12));
  }
  // A small involute pinion on a large wheel (small_pinion_z8: 2.87 / 53.75 mm) is between.
  const double pinion = contact_element_size(b, 1 / 2.87, 1 / 53.75, 12);
  CHECK(pinion < involute);
  CHECK(pinion > involute / 2);
  // Equal convex flanks have the smallest ratio (1/2) any convex pair can have: unequal ones
  // (20 / 30 mm: R_eff / min|R| = 0.6) get n scaled by 1.2; a flat flank against a convex one by 2.
  CHECK_THAT(contact_element_size(b, 1 / 20.0, 1 / 30.0, 12), WithinRel(2 * b / (12 * 1.2), 1e-12));
  CHECK_THAT(contact_element_size(b, 1 / 10.0, 0.0, 12), WithinRel(2 * b / 24, 1e-12));
}

TEST_CASE("contact rule: twice contact_elements halves the size at every contact (--verify is one level finer)", "[contact_rule]") {
  for (const auto& [k1, k2] : {std::pair{1 / 10.26, 1 / 10.26}, std::pair{1 / 6.01, -1 / 10.81}, std::pair{1 / 2.87, 1 / 53.75}})
    for (int n : {6, 12, 20})
      CHECK_THAT(contact_element_size(0.2, k1, k2, 2 * n), WithinRel(contact_element_size(0.2, k1, k2, n) / 2, 1e-12));
}

TEST_CASE("contact rule: conforming flanks, no width and no elements are errors that say so", "[contact_rule]") {
  CHECK_THROWS_WITH(contact_element_size(0.1, 1 / 10.0, -1 / 10.0, 12), Catch::Contains("conforming"));
  CHECK_THROWS_WITH(contact_element_size(0.1, 1 / 10.0, -1 / 5.0, 12), Catch::Contains("conforming"));
  CHECK_THROWS_WITH(contact_element_size(0.0, 1 / 10.0, 1 / 10.0, 12), Catch::Contains("half-width"));
  CHECK_THROWS_WITH(contact_element_size(0.1, 1 / 10.0, 1 / 10.0, 0), Catch::Contains("contact_elements"));
}
