// gearquad, stage 5: local refinement (paper §3.1-3.2, Fig. 5-7).
//
// Elements of the base mesh are split into four in logical space (quadtree per base element;
// new nodes are logical midpoints mapped by the patch's transfinite interpolation, so new
// boundary nodes lie on their curves) until every element that meets a refinement area has
// the area's level; the mesh is then made strongly balanced (levels of elements sharing an edge
// or a corner differ by at most one) and the hanging nodes are removed with Schneiders'
// 2-refinement templates: template 1 splits a transition element into three quads through its
// centre and the midpoints of the two edges at its active corner, template 2 splits it into four.
// Frontiers Gamma_i are handled from the coarsest up; transition nodes on each are alternately
// deactivated (a 2-colouring along Gamma_i), and a closure pass upgrades any element whose split
// edges fit neither template (odd cycles, non-manifold frontiers, overlaps) and refines a
// coarser neighbour whenever a template would split its edge. The result is all-quad and
// conformal.
//
// Where to refine is said by areas (circles, polygons) and by level fields: any callable that
// takes a face's straight-edged quad (gear frame, mm, counter-clockwise) and returns the level
// the face needs. Levels are absolute and accumulate: refining a refined mesh again starts from
// its f:gq_level, and a face is split while its level is below what an area or field asks for.
// Refine before smoothing: new nodes are placed by the patches' transfinite maps, which a
// smoothed mesh's nodes no longer follow.
#pragma once
#include "gearquad/base_mesh.h"
#include "gearquad/refinement_area.h"

#include <CGAL/Polygon_2.h>

#include <functional>
#include <string>
#include <vector>

namespace gearquad {


/// A circle area from CGAL types (the radius is the square root of the squared radius).
Refinement_area circle_area(const Kernel::Circle_2& circle, int level, std::string name = "");
Refinement_area circle_area(const Point_2& centre, double radius, int level, std::string name = "");
/// A polygon area from a simple CGAL polygon (either orientation).
Refinement_area polygon_area(const CGAL::Polygon_2<Kernel>& polygon, int level, std::string name = "");

/// A level field: the level a face needs, from its quad (gear frame, mm, counter-clockwise).
/// Every leaf of the quadtree is tested with its own quad; the transition pieces made from a leaf
/// keep its level, so a field should ask no more of a part of a quad than of the quad (as
/// "meets an area" does) for its levels to hold on every final face.
using Level_field = std::function<int(const std::array<Vec2, 4>& quad)>;
/// The area's level where the quad meets the area (quad_meets_area), 0 elsewhere.
Level_field level_field(const Refinement_area& area);
/// The largest of the fields' levels.
Level_field max_of(std::vector<Level_field> fields);

struct Refinement_options {
  std::vector<Refinement_area> areas;  ///< tested exactly, cheapest first (bounding boxes)
  std::vector<Level_field> fields;     ///< further level fields (user callbacks, max_of, ...)
  int max_level = 16;          ///< levels above this are an error (19 below the input mesh at most)
};

struct Refinement_report {
  std::vector<std::size_t> elements_by_level; ///< final elements per level (template pieces keep their element's level)
  std::size_t subdivided_elements = 0, subdivided_nodes = 0; ///< after subdivision and balance, hanging nodes counted
  std::size_t new_elements_templates = 0, new_nodes_templates = 0;
  std::size_t template1 = 0, template2 = 0;
  std::array<std::size_t, 4> template1_by_corner{}; ///< template 1 by the active corner's index in its element
  std::size_t balance_splits = 0, closure_splits = 0;
  /// Templates whose centre node left the patch map's point because a piece would have
  /// inverted there (strongly curved or skewed elements): moved to the best point for its pieces.
  std::size_t template_centres_moved = 0;
  /// Template-1 elements made template 2 because no centre put their pieces above the shape
  /// floor (mesh_checks.h; stretched elements).
  std::size_t templates_upgraded = 0;
  /// Stretched elements (template 1 below the shape floor at every corner) split in two between
  /// the midpoints of opposite edges instead of template 2, which would split their other edges too.
  std::size_t halves = 0;
  double seconds = 0.0;
};

struct Refined_mesh {
  Mesh mesh;  ///< same property maps as the base mesh; f:gq_level and f:gq_transition (1, 2; 3 for halves) set
  Refinement_report report;
};

/// Refines `mesh`, a mesh of `model` made by make_base_mesh or refine_locally (it needs the gq_
/// maps), where the areas and fields ask for it; `mesh` is left as it is. Throws Error for an
/// area with a bad level or shape, a field that asks for more than max_level, or a mesh that is
/// not the model's.
Refined_mesh refine_locally(const Gear_model& model, const Mesh& mesh, const Refinement_options& options);

/// refine_locally(base, base.mesh, options).
Refined_mesh refine_locally(const Base_mesh& base, const Refinement_options& options);

/// True when the quad (straight edges) meets the area (exact predicates; a quad that straddles
/// the area with no vertex inside counts).
bool quad_meets_area(const std::array<Vec2, 4>& quad, const Refinement_area& area);

} // namespace gearquad
