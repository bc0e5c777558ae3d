// Internal: a cycle position's figures as JSON (DIR/pos_XXX/results.json) and back.
#pragma once
#include "gearquad/cycle.h"

#include <string>

namespace gearquad::cycle_detail {

std::string position_to_json(const Cycle_position& p);
/// Throws on a file that is not a complete position (missing keys, wrong types).
Cycle_position position_from_json(const std::string& text);

} // namespace gearquad::cycle_detail
