// gearquad: the job file (TOML) that describes gears, section and the later stages' options.
#pragma once
#include "gearquad/auto_areas.h"
#include "gearquad/contact_law.h"
#include "gearquad/geometry.h"
#include "gearquad/seeds.h"
#include "gearquad/smoothing_options.h"

#include <string>
#include <vector>

namespace gearquad {

struct Gear_spec {
  bool from_points = false;
  Rack_gear_params rack;          ///< when !from_points
  std::string profile_csv;        ///< when from_points (absolute, or relative to the job file)
  Profile_tooth_params profile;   ///< when from_points
  double facewidth = 20.0;        ///< mm
};

/// [refinement]: where the contact is, and the areas (Table 3).
struct Refinement_spec {
  bool at_pitch_point = true;     ///< contact = "pitch_point"; else rotation_deg of gear 1
  double rotation_deg = 0.0;
  int max_level = 16;
  std::vector<Area_spec> areas;
  bool enabled() const { return !areas.empty(); }
};

/// [model]: the finite element model of the pair (§5).
struct Model_spec {
  double penalty = Contact_law{}.penalty;   ///< linear pressure-overclosure slope, MPa/mm
  double overlap = Contact_law{}.overlap;   ///< initial interference, mm
  double friction = Contact_law{}.friction;
  /// Extra refinement around Q for the model only (0 = none): the contact needs about ten
  /// elements across its width for a converged penalty pressure.
  double contact_radius = 0.0;
  int contact_level = 0;
  /// Elements across the Hertz contact width for the automatic contact refinement (0 = off;
  /// contact_level / contact_radius override its level / radius).
  int contact_elements = 12;
};

struct Job {
  std::string path;
  std::vector<Gear_spec> gears;   ///< gear 1 (driving), optional gear 2
  int section_teeth = 1;
  double centre_distance = 0.0;   ///< mm, for a pair
  double torque = 0.0;            ///< N m on the driving gear
  double youngs_modulus = 210000.0; ///< MPa
  double poisson_ratio = 0.3;
  Seeding_options seeding;
  Refinement_spec refinement;
  bool smoothing_enabled = false; ///< [smoothing] present
  Smoothing_options smoothing;
  Model_spec model;
};

/// Reads a job file. Unknown keys and wrong types are errors naming the key.
Job read_job(const std::string& path);

/// Checks every number of a job (read or built in code) for finiteness and range; throws Error
/// naming the job key, e.g. "job key 'model.overlap' = inf: must be a finite number". The
/// bounds are those read_job applies (lengths within 10^6 mm, refinement levels <= 10,
/// smoothing.sweeps <= 10000, ...).
void check_job(const Job& job);

/// Builds the tooth of gear `gear` (1 or 2) of the job; checks the job first (check_job).
Tooth make_tooth(const Job& job, int gear);

} // namespace gearquad
