// gearquad, stage 6b: refinement areas from a table like the paper's Table 3 (§3.4, Fig. 9).
#pragma once
#include "gearquad/contact.h"
#include "gearquad/refinement_area.h"
#include "gearquad/section.h"

#include <string>
#include <vector>

namespace gearquad {

/// One row of the table. The centre is a base point moved by `offset` along the outward normal
/// of the boundary curve there (positive outward, negative inward), or a given point.
struct Area_spec {
  std::string name;
  enum class Base { contact, tension_fillet, compression_fillet, curve_point, point, polygon } base = Base::contact;
  std::string curve;            ///< curve_point: boundary curve name
  double t = 0.0;               ///< curve_point: parameter on the curve
  int tooth = 0;                ///< curve_point: tooth index
  Vec2 centre;                  ///< point
  std::vector<Vec2> polygon;    ///< polygon
  double offset = 0.0, radius = 0.0;
  int level = 1;
};

/// Where the areas of a gear go: the tooth indices of the section that are in contact, with
/// the contact points (gear frame) on each gear's right_profile.
struct Area_context {
  std::vector<int> teeth_in_contact;           ///< empty: tooth 0
  std::vector<std::pair<int, double>> contacts; ///< (tooth index, t on right_profile)
};

/// Q (contact) areas go to every contact point, T and C (ISO 6336 30 deg points on the
/// loaded right fillet and on the left fillet) to every tooth in contact. Teeth outside the
/// section are skipped. Throws Error naming the row when its base point is unavailable.
std::vector<Refinement_area> resolve_areas(const std::vector<Area_spec>& specs, const Section& section,
                                           const Area_context& context);

/// The context of gear 1 or 2 from a contact analysis.
Area_context area_context(const Contact_result& contact, int gear);

} // namespace gearquad
