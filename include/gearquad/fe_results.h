// gearquad, stage 9b: solving the pair's model with CalculiX and reading its results (§5,
// Table 4, Fig. 14-16), with Hertz's line-contact solution beside them.
#pragma once
#include "gearquad/calculix.h"
#include "gearquad/fe_model.h"
#include "gearquad/hertz.h"

#include <string>
#include <vector>

namespace gearquad {

/// Hertz line contact at the analysed contact point (frictionless, plane strain):
/// radii of curvature of both flanks there, normal load T / lever (lever = distance from O1 to
/// the contact normal), E* from E and nu of both gears, facewidth.
struct Hertz_result {
  double radius1 = 0, radius2 = 0, effective_radius = 0;
  double normal_load = 0, load_per_length = 0, e_star = 0;
  double p_max = 0, half_width = 0;
};
Hertz_result hertz_line_contact(const Fe_model& model);

/// The contact of the model the scalar results describe: the one of gear 1's tooth 0 when it
/// is in contact, the first one otherwise (index into model.contact.contacts).
std::size_t primary_contact(const Fe_model& model);

struct Pressure_point {
  std::size_t node = 0;
  Vec2 world;
  double s = 0;        ///< arc length along gear 1's flank from the contact point, mm (towards the tip negative)
  double pressure = 0; ///< MPa
};

/// One tooth pair in contact, from the FE results: the pressure along gear 1's flank of that
/// tooth (the slave side, CalculiX's CPRESS), its integral and Hertz at that integral.
struct Contact_fe_result {
  int tooth1 = 0, tooth2 = 0;
  Vec2 world;                           ///< the contact point of the unloaded analysis
  double radius1 = 0, radius2 = 0;      ///< of the contact point on each gear, mm
  double curvature1 = 0, curvature2 = 0; ///< signed flank curvatures there, 1/mm (convex > 0)
  double lever1 = 0, lever2 = 0;        ///< distance from O1 / O2 to the contact normal, mm
  std::vector<Pressure_point> pressure; ///< nodes of gear 1's right profile of tooth1, by s
  double p_max = 0, s_at_p_max = 0;
  double width_nodes = 0, width_fit = 0, p0_fit = 0, centre_fit = 0;
  /// FE normal force, N: CalculiX's total contact force on this tooth pair's slave surface
  /// (*CONTACT PRINT CF: the pressure at the slave integration points times their areas, the
  /// forces the solver balances), its in-plane magnitude.
  double normal_force = 0;
  Vec2 force;                           ///< that force on gear 1's flank, N (world)
  double moment_O1 = 0;                 ///< its moment about O1, N mm (counter-clockwise > 0)
  double width_area = 0;                ///< contact width from CalculiX's area in contact / facewidth, mm
  /// Trapezoid of the nodal CPRESS over the chords, times the facewidth, N: reads 1.5-2.5 % above
  /// normal_force on resolved contacts because the nodal values are extrapolated from the
  /// integration points and the nodes just outside the contact edge carry pressure; kept for
  /// comparison.
  double pressure_integral = 0;
  double share = 0;                     ///< of the sum over all contacts
  double avg_element_size = 0;          ///< sqrt(area) of gear 1's elements touching the loaded nodes
  /// Hertz at the FE force (normal_force / facewidth) with the signed curvatures; valid only
  /// when hertz_applies (a convex-convex or convex-concave, non-conforming contact with load).
  Hertz_line hertz;
  bool hertz_applies = false;
  std::string hertz_note;               ///< why not, when !hertz_applies
};

/// The integrated contact forces against the load: sum_i F_i lever1_i = T (torque load) or
/// |sum_i F_i n_i| = |F| (force load), within `tolerance`.
struct Force_balance {
  double applied = 0;                   ///< T (N mm) or |F| (N)
  double from_contacts = 0;             ///< sum_i F_i lever1_i (N mm) or sum_i F_i (N)
  double relative_error = 0;            ///< from_contacts / applied - 1
  double normal_load_total = 0;         ///< sum_i F_i, N
  double normal_load_expected = 0;      ///< T / (sum_i share_i lever1_i): the total normal load that transmits T at the FE shares
  double moment_O1 = 0;                 ///< sum of the contact forces' moments about O1 from CalculiX (N mm, torque load)
  double moment_relative_error = 0;     ///< |moment_O1| / T - 1 (torque load)
  double tolerance = 0.02;
  bool ok = false;
};

/// One gear's nodal fields from the .frd, indexed by Vertex_index::idx() of the body's mesh
/// (removed vertices hold zeros). Stresses are CalculiX's nodal (extrapolated, averaged) values.
struct Body_fields {
  std::vector<std::array<double, 2>> displacement; ///< ux, uy, mm
  std::vector<std::array<double, 6>> stress;       ///< xx, yy, zz, xy, yz, zx, MPa
  std::vector<double> von_mises, max_principal;    ///< MPa; the largest of the three principal stresses
  std::vector<double> contact_pressure;            ///< MPa on the contact flanks' nodes (gear 2: gear 1's pressure at the nearest point of its loaded flank), 0 elsewhere
};

/// Stress on one tagged fillet curve of one tooth (the nodes of that boundary curve, from the
/// end of the profile to the rim side).
struct Fillet_stress {
  int gear = 1, tooth = 0;
  Boundary_curve curve = Boundary_curve::right_fillet;
  double max_principal = 0, von_mises = 0;   ///< MPa, the largest over the curve's nodes
  Vec2 max_principal_at, von_mises_at;       ///< world, mm
  std::size_t nodes = 0;
};

struct Fe_results {
  /// Every contact of the model (m.contact.contacts, same order) with its own pressure, force and
  /// Hertz; `primary` is the contact the scalar fields below describe (tooth 0 of gear 1 when it
  /// is in contact, the first contact otherwise).
  std::vector<Contact_fe_result> contacts;
  std::size_t primary = 0;
  Force_balance force_balance;
  std::vector<Pressure_point> pressure; ///< nodes of gear 1's contact flank, by s
  double p_max = 0, s_at_p_max = 0;
  double width_nodes = 0;               ///< between the outermost nodes with pressure
  double width_fit = 0, p0_fit = 0, centre_fit = 0; ///< semi-ellipse least-squares fit
  double avg_element_size_contact = 0;  ///< sqrt(area) of gear 1's elements touching loaded nodes
  double von_mises_contact = 0, von_mises_contact_depth = 0;
  Vec2 von_mises_contact_at;
  std::array<double, 2> von_mises_fillet{};     ///< [0] loaded (right, tension T), [1] left (C)
  std::array<Vec2, 2> von_mises_fillet_at{};
  double rotation1 = 0;                 ///< rad, counter-clockwise
  double torque2 = 0;                   ///< N mm, from gear 2's nodal reactions about O2
  std::vector<double> von_mises_nodes1; ///< per node of gear 1 (in vertex order), MPa
  std::array<Body_fields, 2> fields;    ///< both gears' nodal results
  /// Both fillets of every tooth in contact on both gears (gear 1's teeth, then gear 2's), from
  /// the fillet curves' own nodes.
  std::vector<Fillet_stress> fillets;
  Hertz_result hertz;                   ///< at the primary contact, with the whole normal load T / lever1 on it
  std::string ccx_log;
};

/// Writes DIR/model.inp (CalculiX dialect), runs `ccx` there and reads model.frd / model.dat.
/// Throws Error naming the package when ccx is missing, or quoting ccx when it fails or its
/// results are incomplete; nothing is returned half-read.
/// `ccx` chooses the program and its thread count (calculix.h).
Fe_results solve_with_calculix(const Fe_model& model, const std::string& dir, const Ccx_options& ccx = {});
/// The reading half of solve_with_calculix: DIR/model.frd and model.dat of a ccx run of
/// write_inp(model, Dialect::calculix) made elsewhere (a cluster); `log` is kept as ccx_log.
Fe_results read_calculix_results(const Fe_model& model, const std::string& dir, const std::string& log = "");

/// One gear's results as an ASCII VTK unstructured grid (ParaView): point data displacement
/// (3 components, z = 0), stress (6: xx, yy, zz, xy, yz, zx), von_mises, max_principal,
/// contact_pressure; cell data the element averages of von_mises and max_principal, tooth and
/// level. `body` 0 or 1.
std::string results_vtu(const Fe_model& model, const Fe_results& results, int body);

/// Pictures: pressure along the flank against Hertz (Fig. 14a) and von Mises over gear 1 (Fig. 14b).
std::string pressure_svg(const Fe_results& r);
std::string von_mises_svg(const Fe_model& model, const Fe_results& r);

} // namespace gearquad
