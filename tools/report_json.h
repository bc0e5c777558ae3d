// The JSON sections that the commands write (report.json, results.json).
#pragma once
#include "gearquad/fe_model.h"
#include "gearquad/pair_analysis.h"
#include "gearquad/pipeline.h"
#include "gearquad/quality.h"

#include <nlohmann/json.hpp>

namespace gearquad::cli {

using Json = nlohmann::ordered_json;

Json refinement_json(const Mesh_run& run);
Json contact_json(const Contact_result& c);
Json quality_json(const Quality_summary& q);
/// `job` is the job the model was made of (driving_frame_job): a mirrored job's drive side is
/// named by the job file's flanks (left).
Json model_json(const Fe_model& fm, const Job* job = nullptr);
/// The pair analysis (pair_analysis.h): operating pressure angles, contact ratios, backlash,
/// every contact with signed curvature radii; NaN and infinities as null. `mirrored`: the
/// analysis is of a mirrored job, whose right (drive) flanks are the job file's left ones.
Json pair_json(const Pair_analysis& p, bool mirrored = false);
/// The sense of the load: driving flanks, gear 1's sense of rotation, the frame of the outputs
/// ("job", or "mirrored" for a left-driving job), the rack pressure angle of each gear's loaded
/// flank and the operating pressure angle of the loaded side. `job`: the model's (driving frame).
Json loading_json(const Job& job, const Fe_model& fm);

} // namespace gearquad::cli
