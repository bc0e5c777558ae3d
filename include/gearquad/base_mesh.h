// gearquad, stage 4: transfinite interpolation per patch, merged into one conformal
// CGAL::Surface_mesh of the section (paper §2.3, Fig. 4).
//
// The mesh type and its property maps are described in mesh.h.
#pragma once
#include "gearquad/error.h"
#include "gearquad/mesh.h"
#include "gearquad/seeds.h"
#include "gearquad/section.h"

#include <array>
#include <string>
#include <vector>

namespace gearquad {

struct Base_mesh_report {
  std::size_t nodes = 0, elements = 0, boundary_edges = 0;
  std::array<int, 24> divisions{}; ///< n1..n23
  int nseg = 0;                    ///< the seeds' nseg (0 for explicit divisions)
  double seconds_decomposition = 0, seconds_seeding = 0, seconds_meshing = 0;
  /// What the caller changed to make this mesh (the pipeline's run_base_mesh: a finer nseg where
  /// the one asked folds a patch); empty when the mesh is what was asked.
  std::vector<std::string> warnings;
};

/// Thrown by make_base_mesh when an element of a patch folds: the seeds' counts cannot map that
/// patch (one element across a curved patch at nseg 1, say). An Error whose message is fold(),
/// the gear's description and advice; its own type, with the fold as fields, so that a caller
/// can retry with other counts and report the fold in its own words.
class Patch_fold_error : public Error {
public:
  /// A message only (a caller's summary of several folds): fold() is empty, patch() is 0.
  using Error::Error;
  Patch_fold_error(char patch, int tooth, Vec2 near, const std::string& gear_description);
  char patch() const { return patch_; }   ///< 'A'..'H'
  int tooth() const { return tooth_; }    ///< the section's tooth index (-1, 0, 1, ...)
  Vec2 near() const { return near_; }     ///< the first corner of the folded element
  /// "patch D of tooth -1 folds: an element near (x, y) has a non-positive corner Jacobian".
  const std::string& fold() const { return fold_; }

private:
  char patch_ = 0;
  int tooth_ = 0;
  Vec2 near_{};
  std::string fold_;
};

/// The geometry model of a section, apart from any mesh (the role gmsh's GModel plays): the
/// section, its tooth's decomposition into patches A-H (the patch maps) and the seeds of its
/// curves. The base mesh is made from it, and the later stages take it with a mesh.
struct Gear_model {
  Section section;
  Decomposition decomposition;
  Seeds seeds;
};

/// Decomposes the section's tooth (§2.1) and seeds its curves (§2.2). Throws Error when the
/// decomposition or the seeds are invalid.
Gear_model make_gear_model(const Section& section, const Seeding_options& options,
                           Base_mesh_report* report = nullptr);

/// Seeds a decomposition made before (decompose_tooth or decompose_tooth_automatic of the
/// section's tooth, as the options' counts ask): a caller trying other counts on the same tooth
/// re-seeds without decomposing again.
Gear_model make_gear_model(const Section& section, Decomposition decomposition, const Seeding_options& options,
                           Base_mesh_report* report = nullptr);

/// Meshes every patch of every tooth of the model (§2.3) into one conformal mesh with the gq_
/// maps (mesh.h). Throws Error when a patch folds.
Mesh make_base_mesh(const Gear_model& model, Base_mesh_report* report = nullptr);

/// A model with its base mesh (what make_base_mesh(section, options) returns); it is a
/// Gear_model, so it can be passed wherever the model is asked for.
struct Base_mesh : Gear_model {
  Mesh mesh;
  Base_mesh_report report;
};

/// make_gear_model then make_base_mesh.
Base_mesh make_base_mesh(const Section& section, const Seeding_options& options);

/// The transfinite map of patch `patch` (0..7) of the tooth in its local frame:
/// (xi, eta) in the unit square to the plane. Exact on the patch's sides.
Vec2 patch_point(const Decomposition& d, int patch, double xi, double eta);

} // namespace gearquad
