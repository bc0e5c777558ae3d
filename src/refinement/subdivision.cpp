// Phase 1 of the local refinement: quadtree subdivision where the areas and fields ask for it,
// then strong 2:1 balance (paper §3.1).
#include "detail/refiner.h"
#include "detail/side_work.h"
#include "gearquad/error.h"

#include <deque>
#include <optional>

namespace gearquad::detail {

void Refiner::split(int ci) {
  corner_nodes(cells[ci]); // children inherit them, and the frontier test needs every split cell's nodes
  const Cell c = cells[ci];
  split_log.push_back(ci);
  if (growth.nodes && (split_log.size() & 255) == 0) {
    growth.nodes->store(pos.size(), std::memory_order_relaxed);
    growth.leaves->store(input.number_of_faces() + 3 * split_log.size(), std::memory_order_relaxed);
  }
  if (c.level + 1 >= max_depth)
    throw Error("refinement deeper than " + std::to_string(max_depth - 1) + " levels below an element of the input mesh");
  const int first = static_cast<int>(cells.size());
  cells[ci].child = first;
  const std::uint32_t i2 = c.i * 2, j2 = c.j * 2;
  const int l = c.level + 1;
  // Children share the parent's corners; their other corners are found once here.
  const auto pn = c.nodes;
  cells.push_back({c.face, l, i2, j2, -1, {pn[0], -1, -1, -1}});
  cells.push_back({c.face, l, i2 + 1, j2, -1, {-1, pn[1], -1, -1}});
  cells.push_back({c.face, l, i2 + 1, j2 + 1, -1, {-1, -1, pn[2], -1}});
  cells.push_back({c.face, l, i2, j2 + 1, -1, {-1, -1, -1, pn[3]}});
  const std::uint32_t s = ONE >> l, u0 = i2 * s, v0 = j2 * s;
  for (const auto& uv : {std::array<std::uint32_t, 2>{u0 + s, v0}, {u0 + 2 * s, v0 + s}, {u0 + s, v0 + 2 * s}, {u0, v0 + s}})
    node_of.prefetch(key_of(c.face, uv[0], uv[1]));
  const int bottom = node(c.face, u0 + s, v0), right = node(c.face, u0 + 2 * s, v0 + s);
  const int top = node(c.face, u0 + s, v0 + 2 * s), left = node(c.face, u0, v0 + s);
  const int centre = centre_node(c.face, u0 + s, v0 + s);
  cells[first].nodes = {pn[0], bottom, centre, left};
  cells[first + 1].nodes = {bottom, pn[1], right, centre};
  cells[first + 2].nodes = {centre, right, pn[2], top};
  cells[first + 3].nodes = {left, centre, top, pn[3]};
}

void Refiner::flush_positions() {
  auto eval = [this](std::size_t from, std::size_t to) {
    std::optional<Side_cache> cache; // one per thread; worth its 0.8 MB for many nodes
    if (to - from >= 4096) cache.emplace();
    Side_cache* c = cache ? &*cache : nullptr;
    for (std::size_t i = from; i < to; ++i) pos[pending[i].id] = tfi_point(pending[i].face, pending[i].U, pending[i].V, c);
  };
  split_in_two(0, pending.size() / 2, pending.size(), 20000, eval);
  pending.clear();
}

// The split decisions of the first `round` cells of `work` (1: split). Without `pure`, in
// order on this thread, each test making its cell's corner nodes as it reads them (the first
// generation's cells have none yet). With `pure` (a test without side effects, safe on two
// threads, that splits no leaf at or above `top_level`), cells at or above it are not tested,
// and a generation of cells whose nodes are all made is tested in two halves on two threads.
void Refiner::test_round(const Split_test& needs_split, bool pure, int top_level, const std::deque<int>& work,
                         std::size_t round, std::vector<char>& wants) {
  wants.assign(round, 0);
  bool nodes_made = pure;
  for (std::size_t i = 0; i < round && nodes_made; ++i) nodes_made = cells[work[i]].nodes[0] >= 0;
  auto test = [&](std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to; ++i) {
      Cell& c = cells[work[i]];
      if (c.child >= 0) continue;
      const int level = absolute_level(c);
      if (pure && level >= top_level) {
        corner_nodes(c); // as the test would have (made already when nodes_made: nothing written)
        continue;
      }
      wants[i] = needs_split(quad_of(c), level);
    }
  };
  if (nodes_made && round >= 20000 && Side_work::parallel()) {
    Side_work second({}, [&](const Stage_progress&) { test((round + 1) / 2, round); });
    test(0, (round + 1) / 2);
    second.join();
  } else {
    test(0, round);
  }
}

// Breadth first: the cells of one generation are tested (their corners' positions made by the
// previous generation's splits, flushed before), their children queued for the next. A test
// reads only its cell's corners, which no split of the same generation changes, so a
// generation's tests come before its splits (the first generation's interleaved with them: its
// tests make the corner nodes, in order).
std::size_t Refiner::subdivide(const Split_test& needs_split, const std::function<void()>& before_balance, int top_level) {
  std::deque<int> work;
  for (std::size_t ci = 0; ci < cells.size(); ++ci) if (cells[ci].child < 0) work.push_back(static_cast<int>(ci));
  struct Deferred { // positions deferred within this call, also when a test throws
    Refiner& r;
    explicit Deferred(Refiner& r_) : r(r_) { r.defer_positions = true; }
    ~Deferred() { r.defer_positions = false; }
  };
  const bool pure = top_level >= 0;
  std::size_t splits = 0;
  {
    const Deferred deferred(*this);
    std::vector<char> wants;
    for (bool first = true; !work.empty(); first = false) {
      flush_positions();
      const std::size_t round = work.size();
      if (!first) test_round(needs_split, pure, top_level, work, round, wants);
      for (std::size_t i = 0; i < round; ++i) {
        const int ci = work.front();
        work.pop_front();
        if (first) { // test and split in turn: the tests make the corner nodes, in this order
          if (cells[ci].child >= 0) continue;
          const int level = absolute_level(cells[ci]);
          if (pure && level >= top_level) { corner_nodes(cells[ci]); continue; }
          if (!needs_split(quad_of(cells[ci]), level)) continue;
        } else if (!wants[i]) {
          continue;
        }
        split(ci);
        for (int k = 0; k < 4; ++k) work.push_back(cells[ci].child + k);
      }
    }
    if (before_balance) before_balance();
    splits = balance(); // reads no position
  }
  flush_positions();
  return splits;
}

// Whether a leaf coarser than split cell c touches one of its corners other than the one at its
// parent's centre (which only the parent's other children touch). Reads only; the buffers are
// the caller's, so that two threads can ask at once.
bool Refiner::coarser_at_corners(const Cell& c, std::vector<std::array<std::uint32_t, 3>>& al, std::vector<int>& out) const {
  std::array<std::uint32_t, 4> U, V;
  corners(c, U, V);
  const int at_parent_centre = (c.i & 1) ? ((c.j & 1) ? 0 : 3) : ((c.j & 1) ? 1 : 2);
  for (int k = 0; k < 4; ++k) {
    if (k == at_parent_centre) continue;
    out.clear();
    aliases(c.face, U[k], V[k], al);
    for (const auto& a : al) leaves_at(static_cast<int>(a[0]), a[1], a[2], out, c.level);
    if (!out.empty()) return true;
  }
  return false;
}

// Strong 2:1 balance as a ripple over the cells split since the last call: the children of a
// split cell P are one level deeper, so every leaf touching P must be at least as deep as P. A
// leaf touching a child also touches P, and a coarser leaf touching P contains a corner of P (its
// edge holds P's whole edge), so P's corners are the only places to look. Splits only make
// leaves finer, so a cell with no coarser leaf at its corners now has none later: the cells
// split so far are asked first (in two halves on two threads for many) and those with none
// skipped in the ripple, which makes the same splits in the same order.
std::size_t Refiner::balance() {
  const std::size_t from = balanced_upto, known = split_log.size();
  std::vector<char> coarser(known - from, 1);
  auto ask = [&](std::size_t a, std::size_t b) {
    std::vector<std::array<std::uint32_t, 3>> al;
    std::vector<int> out;
    for (std::size_t i = a; i < b; ++i) {
      const Cell& c = cells[split_log[i]];
      coarser[i - from] = c.level > 0 && coarser_at_corners(c, al, out);
    }
  };
  split_in_two(from, from + (known - from) / 2, known, 20000, ask);
  std::size_t splits = 0;
  std::vector<int> touching;
  for (; balanced_upto < split_log.size(); ++balanced_upto) {
    if (balanced_upto < known && !coarser[balanced_upto - from]) continue;
    const Cell c = cells[split_log[balanced_upto]];
    if (c.level == 0) continue;
    std::array<std::uint32_t, 4> U, V;
    corners(c, U, V);
    // The corner at the parent's centre is touched only by the parent's other children.
    const int at_parent_centre = (c.i & 1) ? ((c.j & 1) ? 0 : 3) : ((c.j & 1) ? 1 : 2);
    for (int k = 0; k < 4; ++k)
      for (bool again = k != at_parent_centre; again;) { // a split leaf's children may still be too coarse here
        again = false;
        leaves_touching(c.face, U[k], V[k], touching, c.level); // only the coarser ones matter
        for (int t : touching)
          if (cells[t].level < c.level && cells[t].child < 0) { // split() appends t to the log
            split(t);
            ++splits;
            again = true;
          }
      }
  }
  return splits;
}

} // namespace gearquad::detail
