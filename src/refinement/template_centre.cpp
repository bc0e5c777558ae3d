// Repair of template centres (refinement/assembly.cpp): on a strongly skewed or curved element
// the patch map's centre can leave a template-1 piece (logical angle 135 degrees at the centre)
// or a template-2 piece non-convex, though the element itself is valid. The centre is used by
// the template's pieces only, so it can be moved without touching any neighbour.
#include "detail/refiner.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/quality.h"

#include <algorithm>
#include <cmath>

namespace gearquad::detail {
namespace {

struct Pieces {
  const std::vector<Vec2>& pos;
  const std::array<std::array<int, 4>, 4>& n;
  int count, centre;

  std::array<Vec2, 4> quad(int p, const Vec2& x) const {
    std::array<Vec2, 4> q;
    for (int k = 0; k < 4; ++k) q[k] = n[p][k] == centre ? x : pos[n[p][k]];
    return q;
  }
  bool valid(const Vec2& x) const {
    for (int p = 0; p < count; ++p) if (!quad_is_positive(quad(p, x))) return false;
    return true;
  }
  // What the search lowers: while a piece is invalid, one minus the smallest scaled Jacobian
  // of the corners at the centre (far above any f_O); then the largest f_O of the pieces,
  // which also keeps the centre from crowding an edge (the scaled Jacobian would not).
  double cost(const Vec2& x) const {
    if (!valid(x)) return 1e30 * (2.0 - worst(x));
    double f = 0;
    for (int p = 0; p < count; ++p) f = std::max(f, quad_oddy(quad(p, x)));
    return f;
  }
  // Smallest scaled Jacobian over the corners that involve the centre (the others do not
  // depend on it): continuous, negative where a corner turns right.
  double worst(const Vec2& x) const {
    double w = 1.0;
    for (int p = 0; p < count; ++p) {
      const auto q = quad(p, x);
      for (int k = 0; k < 4; ++k) {
        const int a = (k + 1) % 4, b = (k + 3) % 4;
        if (n[p][k] != centre && n[p][a] != centre && n[p][b] != centre) continue;
        const Vec2 u = q[a] - q[k], v = q[b] - q[k];
        const double l = norm(u) * norm(v);
        w = std::min(w, l > 0 ? cross(u, v) / l : -1.0);
      }
    }
    return w;
  }
};

} // namespace

bool place_template_centre(std::vector<Vec2>& pos, const std::array<std::array<int, 4>, 4>& n, int pieces, int centre) {
  const Pieces P{pos, n, pieces, centre};
  const Vec2 start = pos[centre];
  if (P.valid(start)) return false;
  // Candidates: the patch-map point, the mean of the template's other nodes; then a compass
  // search from the better one, the step halved when no direction improves.
  Vec2 mean{0, 0};
  int m = 0;
  double size = 0;
  for (int p = 0; p < pieces; ++p)
    for (int k = 0; k < 4; ++k)
      if (n[p][k] != centre) { mean += pos[n[p][k]]; ++m; size = std::max(size, norm(pos[n[p][k]] - start)); }
  mean = mean / m;
  Vec2 x = start;
  double best = P.cost(start);
  if (const double c = P.cost(mean); c < best) { x = mean; best = c; }
  double step = 0.25 * size;
  static const double dir[8][2] = {{1, 0}, {0.7071, 0.7071}, {0, 1}, {-0.7071, 0.7071},
                                   {-1, 0}, {-0.7071, -0.7071}, {0, -1}, {0.7071, -0.7071}};
  for (int it = 0; it < 400 && step > 1e-9 * size; ++it) {
    Vec2 bx = x;
    double bc = best;
    for (const auto& d : dir) {
      const Vec2 y = x + Vec2{d[0], d[1]} * step;
      if (const double c = P.cost(y); c < bc) { bc = c; bx = y; }
    }
    if (bc < best) { best = bc; x = bx; } else step *= 0.5;
  }
  pos[centre] = x;
  return true;
}

} // namespace gearquad::detail
