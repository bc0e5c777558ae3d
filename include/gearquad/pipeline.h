// gearquad: the stages run in order for one gear of a job (what `gearquad mesh` does).
#pragma once
#include "gearquad/auto_areas.h"
#include "gearquad/base_mesh.h"
#include "gearquad/fe_model.h"
#include "gearquad/job.h"
#include "gearquad/quality.h"
#include "gearquad/refinement.h"
#include "gearquad/smoothing.h"

#include <functional>
#include <optional>
#include <string>

namespace gearquad {

/// Progress of a run's stages, as they happen (for a command line's progress on long runs):
/// called with seconds < 0 when a stage starts and with its seconds and a detail (e.g. the
/// element count) when it is done. Stages: "base mesh", "refinement", "smoothing", "quality".
using Stage_progress = std::function<void(const std::string& stage, double seconds, const std::string& detail)>;

struct Run_options {
  int gear = 1;
  int teeth = 0;        ///< section teeth, 0 = the job's
  int nseg = 0;         ///< 0 = the job's seeding
  bool refine = true;   ///< run refinement when the job has areas
  bool smooth = true;   ///< run smoothing unless the job turns it off (`[smoothing] sweeps = 0`)
  Stage_progress progress; ///< optional
};

struct Mesh_run {
  Base_mesh base;
  std::optional<Contact_result> contact; ///< when the job describes a pair
  std::vector<Refinement_area> areas;
  std::optional<Refined_mesh> refined;
  std::optional<Smoothing_report> smoothing;
  Quality_summary quality;             ///< of the final mesh (f:gq_quality holds f_O)
  const Mesh& mesh() const { return refined ? refined->mesh : base.mesh; }
  Mesh& mesh() { return refined ? refined->mesh : base.mesh; }
};

/// Contact analysis of the job's pair at its refinement position (pitch point or rotation).
/// Empty when the job has no second gear or no centre distance.
std::optional<Contact_result> job_contact(const Job& job);
/// The same for teeth already made from the job (make_tooth), so that nothing is made twice.
std::optional<Contact_result> job_contact(const Job& job, const Tooth& gear1, const Tooth& gear2);

/// Geometry -> decomposition -> seeds -> base mesh -> (contact, areas) -> refinement ->
/// smoothing -> quality.
/// Errors name the gear's parameters. A job whose gear 1 drives through its left flanks
/// ([pair] driving_flanks = "left") is meshed as its mirror image (driving_frame_job, job.h).
Mesh_run run_mesh(const Job& job, const Run_options& options);
/// The same from the gear's tooth (make_tooth(job, options.gear)) and the pair's contact
/// analysis (job_contact), made once by the caller.
Mesh_run run_mesh(const Job& job, const Tooth& tooth, const std::optional<Contact_result>& contact,
                  const Run_options& options);

/// The base mesh run_mesh would build for this gear (its section with options.teeth, the job's
/// seeding or options.nseg); errors name the gear's parameters.
Base_mesh run_base_mesh(const Job& job, const Tooth& tooth, const Run_options& options);
/// run_mesh from that base mesh, built once by the caller (e.g. to measure it first): the
/// refinement, smoothing and quality stages; the same result as run_mesh(job, tooth, contact,
/// options).
Mesh_run run_mesh(const Job& job, const Tooth& tooth, Base_mesh base, const std::optional<Contact_result>& contact,
                  const Run_options& options);

/// The automatic contact refinement's target flank element size at one contact (mm): 2 b / n
/// for the contact width 2 b to hold n = contact_elements elements, with n scaled up by
/// (R_eff / min|R|) / (1/2) where the flanks (signed curvatures, 1/mm, convex > 0) are more
/// tightly curved than equal convex cylinders, e.g. convex-concave contacts (their straight
/// element faces ripple the pressure by about pi R_eff / (4 n min|R|) of p0). Throws Error for
/// b <= 0, n <= 0 or conforming flanks.
double contact_element_size(double half_width, double curvature1, double curvature2, int contact_elements);

/// Flank node spacing of a mesh (gear frame, the gq_ maps) at parameter t of tooth k's right
/// profile: the distance between the two right-profile nodes of that tooth around t; beyond the
/// flank's first or last node (a tip corner touching: its node belongs to the top land) the end
/// edge's length; 0 when the tooth has fewer than two right-profile nodes. The automatic contact
/// refinement measures the base meshes with it.
double flank_node_spacing(const Mesh& mesh, int tooth, double t);

/// The job's pair data for make_pair_model of fe_model.h: centre distance, torque (N mm), gear
/// 1's facewidth, the material; open_contacts_included false (that overload finds the open pairs).
Pair_data job_pair_data(const Job& job);

/// The job's pair as a finite element model: the contact analysis once, both gears meshed by
/// run_mesh (with the [model] contact refinement on top of the job's areas, or as Argyris
/// meshes of about as many elements with options.method = "argyris"), then make_pair_model of
/// fe_model.h. Throws Error naming the job key when the job has no pair or bad data.
/// `progress` as in Run_options, for both gears' stages (the stage names prefixed "gear 1: ",
/// "gear 2: ") and "pair analysis". A left-driving job is modelled as its mirror image driven
/// clockwise (driving_frame_job, job.h): the model's meshes and contacts are of that image.
Fe_model make_pair_model(const Job& job, const Model_options& options, const Stage_progress& progress = {});

} // namespace gearquad
