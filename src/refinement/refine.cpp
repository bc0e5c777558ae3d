// The local refinement (refinement.h): inputs checked, then the phases in order: subdivision
// and balance, transition templates, assembly (detail/refiner.h).
#include "detail/refiner.h"
#include "detail/exact.h"
#include "detail/side_work.h"
#include "gearquad/error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

namespace gearquad {
namespace {

using Clock = std::chrono::steady_clock;

void check_areas(const Refinement_options& o) {
  const int top = std::min(o.max_level, detail::max_depth - 1);
  for (const auto& a : o.areas) {
    if (a.level < 0 || a.level > top)
      throw Error("refinement area " + a.name + ": level " + std::to_string(a.level) + " must be within 0.." +
                  std::to_string(top));
    if (a.kind == Refinement_area::Kind::circle) {
      if (!std::isfinite(a.centre.x) || !std::isfinite(a.centre.y))
        throw Error("refinement area " + a.name + ": the centre must be a finite point");
      if (!(a.radius > 0.0) || !std::isfinite(a.radius))
        throw Error("refinement area " + a.name + ": the radius must be positive and finite");
    }
    if (a.kind == Refinement_area::Kind::polygon) {
      if (a.polygon.size() < 3) throw Error("refinement area " + a.name + ": a polygon needs at least 3 vertices");
      for (const Vec2& p : a.polygon)
        if (!std::isfinite(p.x) || !std::isfinite(p.y))
          throw Error("refinement area " + a.name + ": every polygon vertex must be a finite point");
      if (detail::first_self_crossing(a.polygon).first >= 0)
        throw Error("refinement area " + a.name + ": the polygon is not simple");
    }
  }
}

// A leaf is split when an area or a field asks for a level above its own. Areas are tried in
// order with a bounding-box rejection before the exact test, and only those above the leaf's
// level.
detail::Split_test split_test(const Refinement_options& o) {
  struct Box { double x0, y0, x1, y1; };
  std::vector<Box> boxes;
  for (const auto& a : o.areas) {
    if (a.kind == Refinement_area::Kind::circle)
      boxes.push_back({a.centre.x - a.radius, a.centre.y - a.radius, a.centre.x + a.radius, a.centre.y + a.radius});
    else {
      Box b{1e300, 1e300, -1e300, -1e300};
      for (const auto& p : a.polygon) { b.x0 = std::min(b.x0, p.x); b.y0 = std::min(b.y0, p.y); b.x1 = std::max(b.x1, p.x); b.y1 = std::max(b.y1, p.y); }
      boxes.push_back(b);
    }
  }
  return [&o, boxes](const std::array<Vec2, 4>& q, int level) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& p : q) { x0 = std::min(x0, p.x); y0 = std::min(y0, p.y); x1 = std::max(x1, p.x); y1 = std::max(y1, p.y); }
    for (std::size_t a = 0; a < o.areas.size(); ++a) {
      if (level >= o.areas[a].level) continue;
      const Box& b = boxes[a];
      const double m = 1e-9 * (1 + std::abs(b.x1) + std::abs(b.y1));
      if (x1 < b.x0 - m || x0 > b.x1 + m || y1 < b.y0 - m || y0 > b.y1 + m) continue;
      if (quad_meets_area(q, o.areas[a])) return true;
    }
    for (std::size_t f = 0; f < o.fields.size(); ++f) {
      const int want = o.fields[f](q);
      if (want > o.max_level)
        throw Error("level field " + std::to_string(f) + " asks for level " + std::to_string(want) +
                    " near (" + std::to_string(q[0].x) + ", " + std::to_string(q[0].y) + "), above max_level " +
                    std::to_string(o.max_level));
      if (want > level) return true;
    }
    return false;
  };
}

// With areas only, split_test is a pure function (the exact tests, on two threads too) that
// splits no leaf at or above the areas' highest level: that level. With fields (user callbacks,
// which may throw for a level above max_level at any leaf): -1, every leaf tested in order.
int pure_split_top(const Refinement_options& o) {
  if (!o.fields.empty()) return -1;
  int top = 0;
  for (const auto& a : o.areas) top = std::max(top, a.level);
  return top;
}

} // namespace

Refined_mesh refine_locally(const Gear_model& model, const Mesh& mesh, const Refinement_options& o) {
  const auto t0 = Clock::now();
  check_areas(o);
  for (std::size_t f = 0; f < o.fields.size(); ++f)
    if (!o.fields[f]) throw Error("level field " + std::to_string(f) + " is empty");
  // The node table (32 MB at 10^6 elements, its pages zeroed by the kernel on first touch) is
  // made on a second thread beside the refiner's per-face setup.
  const std::size_t nf = mesh.number_of_faces(), nv = mesh.number_of_vertices();
  detail::Key_map node_table;
  std::optional<detail::Side_work> table_work;
  auto make_table = [&node_table, nv](const Stage_progress&) { node_table = detail::Key_map(8 * nv); };
  if (nv >= 20000) table_work.emplace(Stage_progress{}, make_table); // runs here when there is no second core
  detail::Refiner R(model, mesh);
  // Capacity for deep refinement up front: reserved pages that are never touched cost nothing,
  // while regrowing these arrays copies them and faults their pages twice.
  R.cells.reserve(32 * nf + 1024);
  R.pos.reserve(32 * nv + 1024);
  R.origin.reserve(32 * nv + 1024);
  if (table_work) table_work->join();
  else make_table({});
  R.node_of = std::move(node_table);

  Refined_mesh out;
  // The output mesh's storage is allocated on a second thread, sized for the leaves before the
  // balance (with room for more). For big input meshes it is started now and grows with the
  // subdivision (its pages touched beside the split tests too), else it is made beside the
  // balance and the templates.
  std::optional<detail::Refined_mesh_storage> storage;
  if (nf >= 20000 && detail::Side_work::parallel()) {
    storage.emplace(R, detail::Refined_mesh_storage::Early{});
    R.growth = {&storage->growth.nodes, &storage->growth.leaves};
  }
  auto before_balance = [&] {
    if (storage) {
      storage->size_final(R);
      R.growth = {nullptr, nullptr}; // the balance's splits are the assembly's to size
    } else {
      storage.emplace(R);
    }
  };
  out.report.balance_splits = R.subdivide(split_test(o), before_balance, pure_split_top(o));
  if (!storage) storage.emplace(R);
  std::vector<detail::Template_choice> choice;
  const std::vector<int> leaves = detail::choose_templates(R, choice, out.report);
  out.mesh = detail::assemble_refined_mesh(R, leaves, choice, out.report, *storage);
  out.report.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

Refined_mesh refine_locally(const Base_mesh& base, const Refinement_options& options) {
  return refine_locally(base, base.mesh, options);
}

} // namespace gearquad
