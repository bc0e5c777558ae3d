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

TEST_CASE("pair model: every tooth pair in contact is its own contact pair with its force printed", "[pair_model]") {
  // The paper's pair 3 degrees before the pitch point: two tooth pairs in contact.
  Job job = read_job(GEARQUAD_DATA_DIR "/paper_pair.toml");
  job.refinement.at_pitch_point = false;
  job.refinement.rotation_deg = -3.0;
  const Fe_model m = make_pair_model(job, coarse());
  REQUIRE(m.contact.contacts.size() == 2);
  const std::vector<Model_contact_pair> pairs = model_contact_pairs(m);
  REQUIRE(pairs.size() == 2);
  const std::string inp = write_inp(m, Dialect::calculix);
  for (const Model_contact_pair& p : pairs) {
    INFO(p.slave << " / " << p.master);
    CHECK(p.slave == "G1_" + std::string(p.tooth1 < 0 ? "TM" : "T") + std::to_string(std::abs(p.tooth1)) + "_CONTACT");
    CHECK(inp.find("*SURFACE, NAME=" + p.slave + ", TYPE=ELEMENT\n") != std::string::npos);
    CHECK(inp.find("*SURFACE, NAME=" + p.master + ", TYPE=ELEMENT\n") != std::string::npos);
    CHECK(inp.find("*CONTACT PAIR, INTERACTION=SI1, TYPE=SURFACE TO SURFACE\n" + p.slave + ", " + p.master + "\n") != std::string::npos);
    CHECK(inp.find("*CONTACT PRINT, SLAVE=" + p.slave + ", MASTER=" + p.master + "\nCF\n") != std::string::npos);
  }
  // The Abaqus dialect has the same contact pairs and no CalculiX print request.
  const std::string abq = write_inp(m, Dialect::abaqus);
  CHECK(abq.find("*CONTACT PAIR, INTERACTION=SI1, TYPE=SURFACE TO SURFACE\n" + pairs[1].slave + ", " + pairs[1].master) != std::string::npos);
  CHECK(abq.find("*CONTACT PRINT") == std::string::npos);
}
