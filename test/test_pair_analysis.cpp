#include "test_common.h"
#include "gearquad/pair_analysis.h"
using namespace gearquad;
TEST_CASE("pair analysis placeholder", "[pair]") { CHECK(true); }
