// gearquad: a refinement area (refinement.h), apart from the mesh types so that the job and
// the automatic areas can name it without including CGAL's Surface_mesh.
#pragma once
#include "gearquad/curve.h"

#include <string>
#include <vector>

namespace gearquad {

/// A refinement area: a circle or a closed polygon (gear frame, mm) with a level.
struct Refinement_area {
  enum class Kind { circle, polygon } kind = Kind::circle;
  Vec2 centre;                 ///< circle
  double radius = 0.0;         ///< circle
  std::vector<Vec2> polygon;   ///< polygon, either orientation, simple
  int level = 1;
  std::string name;            ///< for reports ("RA1")
};

} // namespace gearquad
