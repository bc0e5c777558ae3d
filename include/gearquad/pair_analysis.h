// gearquad: checks and figures of a gear pair at its centre distance (issue 10, item 1).
//
// Layout and conventions as in contact.h: gear 1 at the origin drives clockwise through its
// right flanks, gear 2 at (0, a) takes the load on its right flanks; rotation1 turns gear 1
// counter-clockwise. "Drive" is the side of the right flanks of both gears, "coast" the side of
// the left flanks (the side that carries the load when the torque reverses). The coast side is
// analysed as the drive side of the mirrored pair (x -> -x), so both use the same code.
//
// Every figure is computed from the flanks as they are (involutes ending at the form circle,
// splines of a profile CSV), by the unloaded contact of tooth pairs over positions:
//   - contact ratio: the range of gear-1 rotations over which one tooth pair touches on both
//     active profiles (not at an end of either), divided by the angular pitch 2 pi / z1; the
//     unloaded contact ratio also requires that pair to bind (no other pair holding gear 2 off);
//   - backlash: with the drive flanks touching, the further rotation of gear 2 until its coast
//     flanks touch (negative: the coast flanks overlap, interference);
//   - zero-backlash centre distance: where that rotation vanishes, at the pitch-point position.
// For involute teeth the closed forms are given beside them (to check, and to explain).
#pragma once
#include "gearquad/contact.h"

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace gearquad {

struct Pair_analysis_options {
  bool at_pitch_point = true;        ///< the position: tooth 0 of gear 1 at the operating pitch point
  double rotation1 = 0.0;            ///< rad, gear 1's rotation when !at_pitch_point
  /// Interference the job accepts (mm along the coast line of action, >= 0): the coast flanks
  /// may overlap by up to this much when the drive flanks touch (press-fit tests).
  double allowed_interference = 0.0;
  double contact_tolerance = 1e-7;   ///< rad of gear 2: pairs this close to touching are in contact
};

enum Mesh_side : int { drive_side = 0, coast_side = 1 };

constexpr double pair_analysis_nan = std::numeric_limits<double>::quiet_NaN();

struct Side_analysis {
  /// acos((rb1 + rb2) / a) of this side's flanks, degrees; NaN when a base radius is unknown
  /// (teeth from points).
  double operating_pressure_angle_deg = pair_analysis_nan;
  /// Transverse contact ratio from the sweep over positions, the flanks as they are: the
  /// rotations over which one tooth pair (on its own) touches with both contact points strictly
  /// inside the two profiles (tangent flanks, not an edge), over the angular pitch.
  double contact_ratio = 0.0;
  /// The same, counting only positions where that pair also binds, i.e. no other pair holds
  /// gear 2 off it by more than options.contact_tolerance: the unloaded contact ratio. Equal
  /// to contact_ratio for conjugate flanks; shorter with tip relief or other modifications.
  double contact_ratio_unloaded = 0.0;
  /// Involute closed forms, NaN for teeth from points:
  /// tip circles: (sqrt(ra1^2 - rb1^2) + sqrt(ra2^2 - rb2^2) - a sin(alpha_w)) / (2 pi rb1 / z1);
  /// active: the same path of contact also limited by each gear's form circle (P3/P4 radius).
  double contact_ratio_tip_circles = pair_analysis_nan;
  double contact_ratio_active = pair_analysis_nan;
  /// Gear-1 rotations (rad) at which the tracked tooth pair enters and leaves contact.
  double contact_start_rotation1 = 0.0, contact_end_rotation1 = 0.0;
  int tooth1 = 0, tooth2 = 0;        ///< the tracked pair (its partners follow: tooth1 + k, tooth2 - k)
};

/// One contact at the analysed position (drive side), with what Hertz and load sharing need.
struct Pair_contact {
  Contact_point point;
  bool on_profiles = true;           ///< false: an edge (an end of a profile) touches the other flank
  double curvature1 = 0, curvature2 = 0; ///< signed curvatures of both flanks there, 1/mm (convex > 0)
  double lever1 = 0, lever2 = 0;     ///< distance from O1 / O2 to the contact normal, mm
  double pressure_angle_deg = 0;     ///< between the normal and the tangent of gear 1's circle through the point
};

struct Pair_analysis {
  double centre_distance = 0.0;
  double rotation1 = 0.0, rotation2 = 0.0;       ///< the analysed position (as tooth_contact_analysis)
  double operating_pitch_radius1 = 0.0, operating_pitch_radius2 = 0.0; ///< a z1/(z1+z2), a z2/(z1+z2)
  std::array<Side_analysis, 2> side;             ///< [drive_side], [coast_side]
  /// Backlash with the drive flanks touching: gear 2's free rotation (rad), that length on
  /// gear 2's operating pitch circle (mm), and along the coast line of action (mm: the angle
  /// times the distance from O2 to the coast contact normal, rb2 for involutes). Negative values
  /// are interference (accepted only up to options.allowed_interference).
  double backlash_angle2 = 0.0, backlash_circumferential = 0.0, backlash_normal = 0.0;
  double zero_backlash_centre_distance = 0.0;    ///< mm
  std::vector<Pair_contact> contacts;            ///< every pair touching at the position
  bool contact_ratio_below_one = false;          ///< drive side
  std::vector<std::string> warnings;
};

/// Analyses the pair at its centre distance. Throws Error, naming the centre distance and the
/// fix, when the tip circles do not reach each other or a tip reaches below the other root
/// circle (with the range of centre distances that mesh), when the active profiles never meet,
/// when the coast flanks interfere beyond options.allowed_interference (with the smallest
/// centre distance that removes it), and when no pair touches on its profiles at the requested
/// position (with the rotations that bring tooth 0 into contact). A contact ratio below 1 is a
/// warning (contact_ratio_below_one, warnings).
Pair_analysis analyse_pair(const Tooth& gear1, const Tooth& gear2, double centre_distance,
                           const Pair_analysis_options& options = {});

/// A contact point `cp` of tooth_contact_analysis at gear-1 rotation `rotation1` (O1 at the
/// origin, O2 at (0, centre_distance)) as the pair sees it: whether it lies on both profiles,
/// the signed flank curvatures, the levers about O1 and O2, the pressure angle. analyse_pair,
/// open_flank_contacts and the FE results describe every contact with it.
Pair_contact describe_contact(const Tooth& gear1, const Tooth& gear2, double centre_distance, double rotation1,
                              const Contact_point& cp);

/// Backlash along the coast line of action (mm, negative: interference) at centre distance a
/// with the drive flanks touching, gear 1 at its pitch-point rotation (or `rotation1` when the
/// operating pitch circle misses gear 1's profile).
double pair_backlash_normal(const Tooth& gear1, const Tooth& gear2, double centre_distance, double rotation1 = 0.0);

/// Transverse contact ratio of one side at centre distance a (the sweep of analyse_pair).
double pair_contact_ratio(const Tooth& gear1, const Tooth& gear2, double centre_distance, Mesh_side side = drive_side);

/// Centre distances at which the pair meshes: from `min` (the larger of the tip/root clearance
/// limit and the distance where the coast interference equals `allowed_interference`) to
/// `max_contact_ratio_one` (drive-side contact ratio down to 1; NaN when it is below 1 already
/// at `min`), and on to `max_meshing` where the active profiles stop meeting (contact ratio 0;
/// NaN when they never meet); the tip circles overlap up to `max_tips` = ra1 + ra2.
struct Centre_distance_range {
  double min = 0.0, max_contact_ratio_one = pair_analysis_nan, max_meshing = pair_analysis_nan, max_tips = 0.0;
  double tip_root_limit = 0.0, zero_backlash = 0.0;
  double contact_ratio_at_min = 0.0; ///< drive side, at `min`
};
Centre_distance_range centre_distance_range(const Tooth& gear1, const Tooth& gear2, double allowed_interference = 0.0);

/// ISO 6336-3 method B nominal tooth-root stress, sigma_F0 = F_t / (b m_n) Y_F Y_S, for a normal
/// load at a given point of the loaded flank's profile, from the tooth's own geometry:
///   - the critical section joins the two 30-degree tangent points of the fillets (the points of
///     iso6336_fillet_t); s_Fn is its length;
///   - the load line (the flank normal at the load point, into the tooth) meets the section's
///     mid-normal (the tooth centreline of a symmetric tooth) at height h_F above the section,
///     at angle alpha_Fen to the section; the bending moment is F_n cos(alpha_Fen) h_F;
///   - rho_F is the radius of curvature of the tension fillet (the loaded flank's) at its 30-degree
///     point, q_s = s_Fn / (2 rho_F), L = s_Fn / h_F, Y_S = (1.2 + 0.13 L) q_s^(1 / (1.21 + 2.3 / L));
///   - Y_F = 6 (h_F / m) cos(alpha_Fen) / ((s_Fn / m)^2 cos(alpha_n)), alpha_n the loaded flank's
///     rack pressure angle, F_t = F_n cos(alpha_n).
/// For a symmetric tooth this is ISO's construction exactly (load at the tip: Y_Fa, Y_Sa). For an
/// asymmetric tooth it is generalised: the section is the chord between the two (different)
/// 30-degree points, no longer perpendicular to Y_L, heights and angles are measured against the
/// chord and its mid-normal, and alpha_n, rho_F are the loaded side's. sigma_F0 = 6 F_n cos(alpha_Fen)
/// h_F Y_S / (b s_Fn^2) holds for teeth from points too (Y_F and F_t then need the module: NaN).
struct Iso6336_root_stress {
  Vec2 tension_point, compression_point; ///< 30-degree points of the loaded and the other fillet (tooth frame)
  Vec2 load_point, load_direction;       ///< on the loaded profile; unit, into the tooth
  double s_Fn = 0, h_F = 0, alpha_Fen_deg = 0, rho_F = 0;
  double L = 0, q_s = 0;
  bool q_s_in_range = true;              ///< ISO's range of Y_S: 1 <= q_s < 8
  double Y_F = pair_analysis_nan, Y_S = 0;
  double normal_force = 0, tangential_force = pair_analysis_nan; ///< F_n (given) and F_t = F_n cos(alpha_n), N
  double bending_moment = 0;             ///< F_n cos(alpha_Fen) h_F, N mm
  double sigma_F0 = 0;                   ///< MPa
};
/// `t_on_profile`: parameter on the loaded flank's profile (right_profile for right_flank, as
/// Contact_point::t1 / t2); `normal_force` N; `facewidth` mm. Throws Error naming what is wrong
/// (a fillet without a concave 30-degree point, a load line parallel to the centreline).
Iso6336_root_stress iso6336_root_stress(const Tooth& tooth, Flank loaded, double t_on_profile, double normal_force,
                                        double facewidth);

} // namespace gearquad
