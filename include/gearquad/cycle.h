// gearquad: the pair through the mesh cycle (issue 12). A quasi-static loaded analysis at many
// positions of the driving gear: at each, the tooth contact analysis, both meshes refined at that
// position's contacts (automatic contact refinement) and at the job's fillet areas of every
// loaded tooth, the model and a CalculiX solve; then the loaded transmission error, the load share
// of each pair, the mesh stiffness, contact pressure against Hertz and root stress per position.
//
// Sign conventions (contact.h's layout): gear 1 drives clockwise, so its rotation1 *decreases* as
// the mesh runs; positions are numbered in the sense of motion and plotted against the roll angle
// psi = rotation1 at the pitch point - rotation1 (degrees of gear 1, increasing with time).
// Transmission error is gear 2's lag behind its rigid kinematic position (positive: behind), as
// an angle of gear 2 (µrad) and as a length along the line of action (µm, the angle times the
// contact normal's distance from O2, the base radius for involutes). The model holds gear 2 and
// turns gear 1 (its ROT node); gear 1's loaded rotation theta1 (< 0) and the initial overlap give
// the approach along the line of action delta = overlap - theta1 * lever1, i.e. a lag of gear 2 of
// delta / lever2. The unloaded transmission error is the lag from the contact analysis alone:
// -(rotation2 + z1/z2 rotation1), less its smallest value over the positions.
#pragma once
#include "gearquad/calculix.h"
#include "gearquad/fe_model.h"
#include "gearquad/job.h"

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace gearquad {

constexpr double cycle_nan = std::numeric_limits<double>::quiet_NaN();

struct Cycle_options {
  int positions = 24;
  /// Gear-1 rotations (deg, as [refinement] rotation) of the first and last position; both or
  /// neither. Default: one angular pitch p around the pitch point plus a margin, with the step
  /// p / (positions - 4) (so positions i and i + positions - 4 are one pitch apart: a periodicity check).
  std::optional<double> from_deg, to_deg;
  int jobs = 1;                     ///< positions solved at the same time (each ccx with ccx.threads)
  Ccx_options ccx;                  ///< threads 1 by default
  /// Use the automatic contact refinement ([model] contact_elements) at every contact even when
  /// the job gives [model] contact_level and contact_radius (a circle at Q sized for one position).
  bool automatic_contact = true;
  /// Read the ccx results a --plan run left in each position's directory (made elsewhere: GNU
  /// parallel, Slurm) instead of running ccx; the planned model.inp must be this position's deck.
  bool collect_only = false;
  /// Flank pairs that mesh with an unloaded gap up to this (mm along the normal) get contact
  /// pairs, open at the start (Model_options::open_contact_gap): loaded teeth touch outside
  /// their unloaded contact, tip relief's gaps close under load. Default: the approach of one
  /// tooth pair carrying the whole normal load at a stiffness of 10 N/(mm um) for steel (scaled
  /// with E; below ISO 6336-1's c' of solid spur gears, so above any approach the model shows).
  /// 0: touching pairs only (the earlier model).
  std::optional<double> open_contact_gap;
};

/// The cycle from the geometry alone: positions, section, single-contact limits, unloaded TE.
struct Cycle_setup {
  int z1 = 0, z2 = 0;
  double pitch1 = 0;                ///< angular pitch of gear 1, rad
  double rotation_pitch_point = 0;  ///< gear-1 rotation with tooth 0's contact at the pitch point, rad
  std::vector<double> rotations;    ///< gear-1 rotation of each position, rad, in the sense of motion
  std::vector<double> roll_deg;     ///< psi of each position
  double step_deg = 0;              ///< |psi_{i+1} - psi_i|
  int section_teeth = 0;            ///< teeth per gear in every position's model
  int job_section_teeth = 0;
  double contact_ratio = 0;         ///< drive side, from the flanks as they are (pair_analysis.h)
  double contact_start_rotation1 = 0, contact_end_rotation1 = 0; ///< of the tracked pair, rad
  /// Roll angles (deg) within the range where single contact begins (the lowest point of single
  /// tooth contact on gear 1, LPSTC) and where it ends (HPSTC on gear 1), from the geometry.
  std::vector<double> single_begin_deg, single_end_deg;
  double lpstc_radius1 = cycle_nan, hpstc_radius1 = cycle_nan; ///< gear-1 radius of those points, mm
  std::vector<double> te_unloaded_rad; ///< per position, gear 2 angle
  std::vector<int> pairs_unloaded;     ///< tooth pairs touching in the unloaded analysis, per position
  double open_contact_gap = 0;         ///< mm, Cycle_options::open_contact_gap as used
  /// The job's sense ([pair] driving_flanks). A left-driving job is run as its mirror image
  /// (driving_frame_job, job.h): rotations, roll angles, positions and every file are of the
  /// mirrored pair (frame "mirrored"; gear-1 rotations of the job's frame are the negatives).
  Flank driving_flanks = right_flank;
  bool mirrored = false;
  /// Rack pressure angle of the loaded flank of each gear (NaN for teeth from points), and the
  /// operating pressure angle of the loaded side (pair_analysis.h), deg.
  double loaded_pressure_angle_deg[2] = {cycle_nan, cycle_nan};
  double operating_pressure_angle_deg = cycle_nan;
};

/// Plans the cycle. Throws Error naming the option or job key when the job is no pair, the range
/// is empty or the positions are too few. A left-driving job (driving_flanks) is planned as its
/// mirror image, options.from_deg/to_deg negated into that frame; every function below takes
/// the job as read (or its driving_frame_job, the same).
Cycle_setup plan_cycle(const Job& job, const Cycle_options& options);

/// The job of position i: the position as [refinement] rotation, the cycle's section teeth, and
/// the automatic contact refinement (options.automatic_contact).
Job position_job(const Job& job, const Cycle_setup& setup, std::size_t i, const Cycle_options& options);

/// The model options a position's job asks for ([model] penalty, friction, overlap, contact_elements)
/// and the cycle's open_contact_gap.
Model_options position_model_options(const Job& position_job, const Cycle_setup& setup);

/// One tooth pair in contact at one position.
struct Cycle_pair {
  int tooth1 = 0, tooth2 = 0;
  double radius1 = 0, radius2 = 0;  ///< contact point radius on each gear (unloaded), mm
  double unloaded_gap = 0;          ///< mm along the normal before the load (0: touching; > 0: an open pair)
  double normal_force = 0;          ///< FE, N
  double share = 0;                 ///< F_i / sum F (adds up to 1)
  double torque_share = 0;          ///< F_i lever1_i / T: the part of the torque this pair carries
  double p_max = 0;                 ///< FE, MPa
  double hertz_p_max = cycle_nan;   ///< Hertz at the FE force, signed curvatures (NaN: does not apply)
  double contact_width = 0, elements_across = 0;
  double fillet_max_principal1 = cycle_nan, fillet_max_principal2 = cycle_nan; ///< loaded (right) fillets, MPa
  double sigma_F0_1 = cycle_nan, sigma_F0_2 = cycle_nan; ///< ISO 6336-3 method B at the FE force, MPa
};

struct Cycle_position {
  std::size_t index = 0;
  double rotation1 = 0, roll_deg = 0;
  bool ok = false;
  bool reused = false;              ///< results complete from an earlier run, not solved again
  std::string error;
  std::size_t elements1 = 0, elements2 = 0;
  double fe_rotation1 = 0;          ///< gear 1's loaded rotation, rad (ROT1 DOF 1)
  double lever1 = 0, lever2 = 0;    ///< of the primary contact's normal, mm
  double overlap_angle = 0;         ///< rad of gear 2
  double te_unloaded_urad = 0, te_unloaded_um = 0;
  double te_loaded_urad = 0, te_loaded_um = 0;
  double deflection_um = 0;         ///< elastic approach along the line of action
  double normal_load = 0;           ///< T / lever1, N
  double mesh_stiffness = 0;        ///< normal_load / (b deflection), N/(mm µm)
  double torque2 = 0, torque2_expected = 0, torque_balance_error = 0; ///< N mm, relative
  double force_balance_error = 0;   ///< sum F_i lever1_i / T - 1
  double seconds_model = 0, seconds_ccx = 0;
  std::string deck_hash;            ///< of model.inp: a rerun reuses results with the same deck
  std::vector<Cycle_pair> pairs;
};

/// Builds, solves and evaluates position i in DIR (model.inp, ccx files, results_gear1/2.vtu,
/// results.json written last and atomically). Reuses DIR/results.json when its deck hash equals
/// this position's deck and the .vtu files are there. Throws Error when the position fails.
Cycle_position run_cycle_position(const Job& job, const Cycle_setup& setup, std::size_t i, const std::string& dir,
                                  const Cycle_options& options);

/// ISO 6336-1 method B single stiffness c' and mesh stiffness c_gamma_alpha for the job's pair
/// (spur, solid gear bodies: C_R = 1, C_M = 0.8), N/(mm µm). NaN for teeth from points.
struct Iso6336_stiffness {
  double q_prime = cycle_nan, c_th = cycle_nan, C_M = 0.8, C_R = 1.0, C_B = cycle_nan;
  double load_factor = 1.0;         ///< (F_t / b) / 100 when below 100 N/mm
  double c_prime = cycle_nan, c_gamma_alpha = cycle_nan, contact_ratio = 0;
};
Iso6336_stiffness iso6336_mesh_stiffness(const Job& job, double contact_ratio);

struct Cycle_result {
  Cycle_setup setup;
  std::vector<Cycle_position> positions;
  Iso6336_stiffness iso;
  double wall_seconds = 0;
  int jobs = 1;
  std::size_t failed() const;
};

/// Every position in DIR/pos_XXX (options.jobs at a time); a failed position is recorded with its
/// error and the others go on. `report` (may be empty) is called after each position, from the
/// worker's thread under a lock.
Cycle_result run_cycle(const Job& job, const Cycle_options& options, const std::string& dir,
                       const std::function<void(const Cycle_position&, std::size_t done, std::size_t total)>& report = {});

/// Cycle outputs. Figures over the positions that solved:
/// peak-to-peak loaded TE, single-contact (largest over the positions where one pair carries the
/// load) and mean mesh stiffness over one pitch.
struct Cycle_summary {
  double te_loaded_ptp_urad = cycle_nan, te_loaded_ptp_um = cycle_nan, te_unloaded_ptp_um = cycle_nan;
  double te_loaded_mean_um = cycle_nan;
  double stiffness_single = cycle_nan, stiffness_mean = cycle_nan; ///< N/(mm µm)
  double max_torque_balance_error = 0, max_share_sum_error = 0;
};
Cycle_summary summarise_cycle(const Cycle_result& r);
std::string cycle_csv(const Cycle_result& r);
std::string cycle_json(const Cycle_result& r, const std::string& job_path);
std::string cycle_pvd(const Cycle_result& r);
/// Plots against the roll angle, single-contact limits marked: "te", "load_share",
/// "contact_pressure", "root_stress", "mesh_stiffness".
std::string cycle_svg(const Cycle_result& r, const std::string& what);

/// For running the positions elsewhere: DIR/pos_XXX/model.inp (self-contained CalculiX decks),
/// DIR/tasks.txt (one shell line per position: cd there, run ccx with options.ccx's program and
/// threads), DIR/run_parallel.sh (GNU parallel over the tasks; extra arguments such as
/// --sshloginfile go to parallel) and DIR/cycle.sbatch (a Slurm array job, one task per position).
/// Then run_cycle with collect_only (gearquad cycle --collect) reads the results.
Cycle_setup write_cycle_plan(const Job& job, const Cycle_options& options, const std::string& dir);

/// Position i's directory name under DIR: pos_000, pos_001, ...
std::string cycle_position_dir(std::size_t i);

} // namespace gearquad
