// gearquad, stage 9: the finite element model of a gear pair (paper §5, Fig. 10), written as
// an Abaqus input file or in the dialect CalculiX 2.20 reads. Units: mm, N, MPa (torque N mm).
//
// The model takes both gears' meshes in their own frames (from the pipeline, or your own meshes
// of the sections made with the library: they need the gq_ maps for the boundary curves), places
// them at their centres and turns them to the analysed position of the contact analysis; gear 2
// is turned a little further into gear 1 (`overlap`), because contact must be closed at the
// start. The Job overload (pipeline.h) meshes both gears of a job and calls this.
// The rim (bottom rim and the section's outer rim sides) is tied rigidly to a reference node at
// each centre: x, y fixed at both, rotation free at O1 (where the torque acts, clockwise so that
// gear 1 drives through its right flanks) and fixed at O2. Contact: the right profiles of the
// teeth that the tooth contact analysis puts in contact, and of the flank pairs that mesh with
// a gap of at most Model_options::open_contact_gap (open at the start, closed by the load),
// gear 1's (slave) against gear 2's (master), frictionless unless a coefficient is given.
//
// Dialects differ only in the writer:
//   rigid rim     Abaqus: *RIGID BODY, REF NODE, TIE NSET; rotation = DOF 6 of the reference node
//                 CalculiX: two nodes per gear, REF (translation) and TH (its DOF 1 is the
//                 rotation), rim tied by linear *EQUATIONs (u - u_REF + (y - yc) TH = 0, ...)
//   contact       Abaqus: the *SURFACE INTERACTION data line is the out-of-plane thickness;
//                 LINEAR pressure-overclosure takes the slope only.
//                 CalculiX: no data line; LINEAR takes slope and tension at large clearance.
//   output        Abaqus: *OUTPUT, FIELD with *NODE OUTPUT, *ELEMENT OUTPUT, *CONTACT OUTPUT
//                 CalculiX: *NODE FILE, *EL FILE, *CONTACT FILE (ASCII .frd) and *NODE PRINT
#pragma once
#include "gearquad/contact.h"
#include "gearquad/contact_law.h"
#include "gearquad/mesh.h"
#include "gearquad/pair_analysis.h"
#include "gearquad/refinement_area.h"
#include "gearquad/section.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gearquad {

enum class Dialect { abaqus, calculix };

struct Model_options {
  std::string method = "proposed";  ///< how the meshes were made ("proposed" or "argyris"), for the record
  double penalty = Contact_law{}.penalty;   ///< linear pressure-overclosure slope, MPa/mm
  double overlap = Contact_law{}.overlap;   ///< initial interference at the contact, mm
  double friction = Contact_law{}.friction; ///< Coulomb coefficient; 0 = frictionless
  // Used by the Job overload (pipeline.h) only:
  int nseg = 0;                     ///< override the job's seeding (0 = the job's)
  bool refine = true, smooth = true;
  /// Contact resolved automatically: at every contact point, on both gears, a circle whose level
  /// makes the flank's element size there about 2 b / contact_elements (b Hertz's half-width
  /// for the pair's estimated load). 0 = none. [model] contact_level / contact_radius override
  /// the level / the radius; both given: the job's circle only (the earlier behaviour).
  int contact_elements = 12;
  /// Flank pairs that mesh at the position without touching (unloaded) get their own contact
  /// pair too, with the gap open at the start, when that gap along the contact normal is at most
  /// this (mm); they get the contact refinement of a touching pair (the Job overload). Loaded
  /// teeth touch before and after their unloaded contact, and tip relief opens a gap that the
  /// load closes. 0: the touching pairs only.
  double open_contact_gap = 0.0;
};

/// One gear as the model takes it: its section and a mesh of it in the gear's own frame (gear
/// centre at the origin, tooth 0 on +y), with the gq_ maps.
struct Pair_gear {
  Section section;
  Mesh mesh;
};

/// The pair's data apart from the meshes.
struct Pair_data {
  double centre_distance = 0;      ///< mm
  double torque = 0;               ///< N mm on gear 1
  double youngs_modulus = 0, poisson_ratio = 0;
  double facewidth = 0;            ///< mm
  /// The contact analysis given to make_pair_model holds the open flank pairs already
  /// (open_flank_contacts, as the Job overload finds them): not searched for again.
  bool open_contacts_included = false;
};

/// One gear in the pair's frame.
struct Model_body {
  std::string name;                ///< "G1", "G2"
  Mesh mesh;                       ///< world coordinates; property maps as the pipeline's
  Section section;                 ///< local frame
  Gear_pose pose;                  ///< local -> world
  bool rotation_free = false;
};

struct Fe_model {
  std::array<Model_body, 2> body;
  /// At the analysed position (before the overlap turn): every tooth pair with a contact pair in
  /// the deck, the touching ones and the open ones (Model_options::open_contact_gap).
  Contact_result contact;
  /// Per contact.contacts: its unloaded gap along the normal, mm (0: touching; > 0: open at the start).
  std::vector<double> contact_gap;
  double youngs_modulus = 0, poisson_ratio = 0, facewidth = 0;
  double torque = 0;               ///< N mm, magnitude on gear 1
  /// Instead of the torque: a force on O1 (N) with both rotations fixed and O1 free along the
  /// force, for contact checks on bodies that transmit no torque (two discs).
  bool force_load = false;
  Vec2 force;
  Model_options options;
  double overlap_angle = 0;        ///< rad, gear 2 turned into gear 1
  std::optional<Pair_analysis> pair; ///< the pair analysis at the position, when the caller made one
  /// The model's own contact refinement of each gear (the Job overload: automatic or [model]
  /// contact_level/contact_radius), gear frame; empty when none.
  std::array<std::vector<Refinement_area>, 2> contact_areas;
};

/// Builds the model of a pair from both gears' meshes and the contact analysis at the position
/// (tooth_contact_analysis of the two sections' teeth at the centre distance). Throws Error for
/// non-positive loads or material data, a contact analysis with no contact, or meshes without
/// the gq_ maps.
Fe_model make_pair_model(Pair_gear gear1, Pair_gear gear2, const Contact_result& contact, const Pair_data& data,
                         const Model_options& options);

/// The input file. Numbering is contiguous from 1: gear 1's nodes and elements, then gear 2's,
/// then the reference nodes.
std::string write_inp(const Fe_model& model, Dialect dialect);

/// One *CONTACT PAIR of the deck: a tooth pair of the contact analysis, gear 1's right profile of
/// tooth1 (slave surface, e.g. "G1_T0_CONTACT") against gear 2's of tooth2 (master). One pair per
/// tooth pair, so that CalculiX reports each one's total contact force (*CONTACT PRINT CF).
struct Model_contact_pair {
  int tooth1 = 0, tooth2 = 0;
  std::string slave, master;
};
/// The deck's contact pairs, in the order of the first contact of each tooth pair in
/// model.contact.contacts.
std::vector<Model_contact_pair> model_contact_pairs(const Fe_model& model);

/// `touching` (a tooth contact analysis) with its tooth pairs in the sections' own indices
/// (Section::index_of: on a full gear tooth -1 is tooth z - 1). Throws Error naming the pair and
/// the section teeth that would hold it when a section does not hold a touching pair's tooth: the
/// load would have no path in the model.
Contact_result contacts_in_sections(const Section& gear1, const Section& gear2, const Contact_result& touching);

/// The flank pairs that mesh at the position of `touching` (a tooth contact analysis of the same
/// teeth) but do not touch, with an unloaded gap along the contact normal of at most `max_gap`
/// mm, at their closest approach (the contact analysis' point), teeth of both sections only (in
/// the sections' own indices); sorted by gear 1's tooth. Empty for max_gap <= 0.
std::vector<Pair_contact> open_flank_contacts(const Section& gear1, const Section& gear2, double centre_distance,
                                              const Contact_result& touching, double max_gap);

/// The unloaded gap of a flank pair at a contact point of a contact analysis: gear 2's flank
/// behind gear 1's point, along the contact normal, mm (0 for the binding pairs).
double flank_gap(const Tooth& gear1, const Tooth& gear2, double centre_distance, const Contact_result& c,
                 const Contact_point& p);

/// Node numbers of the reference nodes and per-body offsets, as write_inp numbers them.
struct Model_numbering {
  std::array<std::size_t, 2> node_offset{}, element_offset{};
  std::size_t ref1 = 0, rot1 = 0, ref2 = 0, rot2 = 0;
};
Model_numbering model_numbering(const Fe_model& model, Dialect dialect);

/// The node number of each vertex of each body (indexed by Vertex_index::idx()), as write_inp
/// numbers them; 0 for removed vertices.
std::array<std::vector<std::size_t>, 2> model_node_ids(const Fe_model& model, Dialect dialect);


/// A coordinate or coefficient as write_inp prints it: printf's "%.15g" (fewer digits until it
/// fits CalculiX's 20 characters, at least 6), with a decimal point added when it has none.
std::string inp_real20(double v);

} // namespace gearquad
