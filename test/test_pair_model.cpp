// The pair model of a job checks the pair first (pair_analysis.h) and carries the analysis.
#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/pipeline.h"

using namespace gearquad;
using Catch::Matchers::Contains;

namespace {
Model_options coarse() {
  Model_options o;
  o.refine = false;
  o.smooth = false;
  return o;
}
} // namespace

TEST_CASE("pair model: the job's pair analysis is carried by the model", "[pair_model]") {
  const Fe_model m = make_pair_model(read_job(GEARQUAD_DATA_DIR "/paper_pair.toml"), coarse());
  REQUIRE(m.pair.has_value());
  CHECK(m.pair->side[drive_side].contact_ratio == Approx(1.6535).epsilon(1e-4));
  CHECK(m.pair->contacts.size() == m.contact.contacts.size());
  CHECK_FALSE(m.pair->contact_ratio_below_one);
}

TEST_CASE("pair model: interference and unreachable centre distances are refused before meshing", "[pair_model]") {
  Job job = read_job(GEARQUAD_DATA_DIR "/paper_pair.toml");
  job.centre_distance = 59.8;
  CHECK_THROWS_WITH(make_pair_model(job, coarse()), Contains("interfer"));
  job.centre_distance = 64.5;
  CHECK_THROWS_WITH(make_pair_model(job, coarse()), Contains("tip circles"));
}

TEST_CASE("pair model: an undercut pinion's contact ratio below 1 is reported with a warning", "[pair_model]") {
  const Fe_model m = make_pair_model(read_job(GEARQUAD_DATA_DIR "/pairs/undercut_pinion.toml"), coarse());
  REQUIRE(m.pair.has_value());
  CHECK(m.pair->contact_ratio_below_one);
  CHECK(m.pair->side[drive_side].contact_ratio < 1.0);
  CHECK_FALSE(m.pair->warnings.empty());
}
