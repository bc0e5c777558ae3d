// Smoothing fit of measured profile points (profile_csv with profile_fit): a discrete cubic
// smoothing spline, the Whittaker-Reinsch penalised least squares on chord-length spacing.
#pragma once

#include "gearquad/curve.h"

#include <vector>

namespace gearquad::detail {

struct Profile_fit {
  std::vector<Vec2> points; ///< the fitted points, one per given point, ends kept
  double rms = 0.0;         ///< RMS distance of the given points from the fit, normal to it (mm)
  double max = 0.0;         ///< largest distance of a fitted point from its given one (mm)
};

/// Moves the interior points of an open polyline so that the given points' RMS distance from
/// the fit, measured normal to it, is `rms_target` (mm) and the second differences are as small
/// as that allows: the minimiser of sum |f_i - p_i|^2 + lambda sum w_i |f''_i|^2, lambda found
/// by bisection (the discrepancy principle). The
/// end points stay where they are (they are snapped to the neighbouring curves). A polyline
/// that lies within `rms_target` of the straight chord becomes that chord.
Profile_fit fit_profile_points(const std::vector<Vec2>& points, double rms_target);

} // namespace gearquad::detail
