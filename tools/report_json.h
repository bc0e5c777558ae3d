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
Json model_json(const Fe_model& fm);
/// The pair analysis (pair_analysis.h): operating pressure angles, contact ratios, backlash,
/// every contact with signed curvature radii; NaN and infinities as null.
Json pair_json(const Pair_analysis& p);

} // namespace gearquad::cli
