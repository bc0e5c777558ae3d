// gearquad: the contact law of the pair model and its defaults, in one place (the job's
// [model] section, Model_options and the command line all start from these).
#pragma once

namespace gearquad {

/// Linear penalty (pressure-overclosure LINEAR) with Coulomb friction.
struct Contact_law {
  double penalty = 1e8;   ///< slope, MPa/mm
  double overlap = 5e-4;  ///< initial interference at the contact, mm (closes the contact at the start)
  double friction = 0.0;  ///< Coulomb coefficient; 0 = frictionless
};

} // namespace gearquad
