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
  /// when from_points: the tooth is the CSV's mirrored x -> -x (left and right curves swapped,
  /// the top land reversed); set by mirror_job, not a job-file key.
  bool mirror_points = false;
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
  /// [pair] driving_flanks: the flanks of gear 1 (its local frame, tooth 0 on +y: right = x > 0)
  /// that drive gear 2. right_flank (default): gear 1 turns clockwise; left_flank: counter-clockwise,
  /// asymmetric teeth loaded on their other flanks. The model stages run right-driving jobs:
  /// driving_frame_job turns a left-driving job into its mirror image.
  Flank driving_flanks = right_flank;
  /// True for a mirror image made by mirror_job: the stages' meshes, decks and results are the
  /// job file's pair mirrored x -> -x (the frame the outputs state as "mirrored").
  bool mirrored = false;
  double youngs_modulus = 210000.0; ///< MPa
  double poisson_ratio = 0.3;
  Seeding_options seeding;
  Refinement_spec refinement;
  bool smoothing_enabled = false; ///< read_job: always (the default smoothing without [smoothing]; sweeps = 0: none)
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

/// The mirror image of a job about the gears' tooth axes (x -> -x in each gear's frame and in the
/// pair's frame, where both tooth axes lie on the line of centres): rack flank parameters swapped,
/// profile-CSV teeth mirrored (Gear_spec::mirror_points), refinement areas mirrored (curve names
/// left <-> right, tooth k -> -k, top_land and bottom_rim t -> 1 - t, centres and polygons
/// x -> -x; Q, T and C follow the contact and the loaded fillet), refinement.rotation negated,
/// driving_flanks swapped and `mirrored` toggled. A mirrored pair driven clockwise through its
/// right flanks is the job's pair driven counter-clockwise through its left flanks.
Job mirror_job(const Job& job);

/// The points of a tooth mirrored x -> -x: left and right curves swapped (each keeps its sense:
/// profiles tip to root, fillets profile to rim side), the top land reversed (left to right).
Profile_points mirrored_profile_points(const Profile_points& points);

/// The job the model stages run (make_pair_model, the cycle): the job itself when gear 1 drives
/// through its right flanks, else mirror_job(job). Idempotent.
Job driving_frame_job(const Job& job);

/// A gear-1 rotation (deg or rad, counter-clockwise) of the job's frame in driving_frame_job's frame.
inline double driving_frame_rotation(const Job& job, double rotation) {
  return job.driving_flanks == left_flank ? -rotation : rotation;
}

/// "right" or "left"; parse_driving_flanks throws Error naming `what` (the job key or option).
const char* driving_flanks_name(Flank f);
Flank parse_driving_flanks(const std::string& value, const std::string& what);

/// The rack pressure angle (deg) of the driving flank of gear `gear` (1 or 2) as the job gives
/// it; NaN for a tooth from points.
double driving_pressure_angle_deg(const Job& job, int gear);

} // namespace gearquad
