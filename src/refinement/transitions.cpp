// Phase 2 of the local refinement: hanging nodes removed with Schneiders' 2-refinement templates
// (paper §3.2). For each frontier Gamma_lvl, from the coarsest up:
//   frontier      the edges of depth-lvl leaves with finer leaves across (split edges), and the
//                 graph of their end nodes;
//   activation    transition nodes alternately active along Gamma (a BFS 2-colouring; of each
//                 frontier's two, the other where the first joins more template-1 centres to
//                 crowded nodes such as Q13 and the other's pieces are better);
//   transitions   the edges at each active corner split (coarser sides left to the closure);
//   closure       any leaf whose split edges fit neither template gets more split edges; a split
//                 that would put a node inside a coarser leaf's edge marks that leaf a conflict;
//   choice        template 1 (two adjacent split edges) or 2 (all four) per leaf.
// Conflicts are refined, the mesh balanced again, and the whole pass starts over. When nothing
// conflicts, every template's pieces are checked with their best centre (template_centre.cpp).
// A template 1 that no centre lifts above the shape floor (a stretched element: a piece spans the
// long edge with the short one halved, scaled Jacobian about the aspect ratio's inverse) is put
// at the other end of its split edge or made a template 2, whose pieces are the element's
// quarters: in the closure when it is chosen, and, should the final check still find one, by a
// further pass.
#include "detail/refiner.h"
#include "gearquad/error.h"
#include "gearquad/quality.h"

#include <algorithm>
#include <deque>
#include <string>

namespace gearquad::detail {
namespace {

// Every pass that does not end the loop splits a leaf or marks one upgraded, and leaves are
// split only up to the finest level present, so the loop ends; the bounds cap its work. Upgrades
// go on while the leaves stay within max_growth x the first pass's (seed 5's design 668, aspect
// 38 root elements: 2.2 x after 98 passes, valid), then the passes finish without them.
constexpr int max_passes = 512;
constexpr std::size_t max_growth = 4;

class Transition_pass {
public:
  Transition_pass(Refiner& r, std::vector<Template_choice>& choice, std::vector<int>& conflicts,
                  std::vector<char>& in_conflict, const std::vector<char>& upgraded, Key_map& fits_memo,
                  bool upgrades_on)
      : r_(r), choice_(choice), conflicts_(conflicts), in_conflict_(in_conflict), upgraded_(upgraded),
        fits_memo_(fits_memo), upgrades_on_(upgrades_on) {}

  /// Template-1 leaves made template 2 by the closure because no centre lifts them above the floor.
  std::size_t upgrades() const { return upgrades_; }

  /// Chooses the templates of the depth-lvl leaves L.
  void run(const std::vector<int>& L) {
    split_.clear();
    colour_.clear();
    gindex_.clear();
    gkey_.clear();
    gadj_.clear();
    std::vector<int> touched = frontier(L);
    if (split_.size() == 0) return;
    if (!activate(L)) {
      transitions(L, touched);
      closure(touched);
      choose(L);
      return;
    }
    // Some frontier's other colouring crowds fewer nodes: it is tried, and kept only if it makes no
    // more conflicts and the template pieces of L (centres at the patch map's points, before
    // smoothing) have a smaller f_O sum. Crowding alone was measured worse on the paper's example
    // (Q13 of its middle tooth: f_O max 2.13 -> 3.22 after smoothing); all such frontiers flipped
    // or none, worse on the tip-relief tooth (2.60 against 1.80 one at a time).
    const Key_map split0 = split_, halved0 = halved_;
    const std::size_t conflicts0 = conflicts_.size(), upgrades0 = upgrades_;
    auto attempt = [&](const std::vector<char>& flipped, double& score) {
      split_ = split0;
      halved_ = halved0;
      for (std::size_t i = conflicts0; i < conflicts_.size(); ++i) in_conflict_[conflicts_[i]] = 0;
      conflicts_.resize(conflicts0);
      upgrades_ = upgrades0;
      colour(flipped);
      std::vector<int> t = touched;
      transitions(L, t);
      closure(t);
      choose(L);
      score = pieces_oddy(L);
      return conflicts_.size() - conflicts0;
    };
    // One frontier at a time (in order), each flip kept when it is better with those kept so far.
    std::vector<char> kept(wants_.size(), 0);
    double s_best = 0;
    std::size_t c_best = attempt(kept, s_best);
    bool last_kept = false;
    for (std::size_t c = 0; c < wants_.size(); ++c) {
      if (!wants_[c]) continue;
      kept[c] = 1;
      double s = 0;
      const std::size_t n = attempt(kept, s);
      last_kept = n <= c_best && s < s_best;
      if (last_kept) { c_best = n; s_best = s; } else kept[c] = 0;
    }
    if (!last_kept) attempt(kept, s_best); // the state of the colouring kept
  }

private:
  Refiner& r_;
  std::vector<Template_choice>& choice_;
  std::vector<int>& conflicts_;
  std::vector<char>& in_conflict_;
  const std::vector<char>& upgraded_; // leaves that take template 2 once any edge is split
  std::size_t upgrades_ = 0;
  Key_map& fits_memo_; // (leaf, corner) -> whether template 1 there can be above the floor; (leaf, 4 + e % 2) halves
  bool upgrades_on_;
  Key_map halved_{64}; // leaves the closure halved because template 1 fits at neither end of their split edge
  Key_map split_{1024}, colour_{1024}, gindex_{1024}; // split edges by midpoint key; colours and graph index by node key
  std::vector<Key> gkey_;
  std::vector<std::vector<int>> gadj_;
  // Across-edge relations only where a decision needs them (transition candidates), memoized.
  Key_map across_memo_{1024};
  std::vector<std::array<Across, 4>> across_store_;
  Key_map crowding_memo_{256}; // node key -> crowding of a template 1 joined to it
  std::vector<int> touch_;
  std::vector<int> col_;        // the first colouring per graph node (1: active)
  std::vector<int> comp_;       // the frontier (connected component) of each graph node
  std::vector<char> wants_;     // per frontier: its other colouring crowds fewer nodes

  const std::array<Across, 4>& across(int ci) {
    const auto ins = across_memo_.insert(static_cast<Key>(ci), static_cast<int>(across_store_.size()));
    if (ins.second) across_store_.push_back({r_.across(ci, 0), r_.across(ci, 1), r_.across(ci, 2), r_.across(ci, 3)});
    return across_store_[*ins.first];
  }
  // Whether template 1 at `corner` of leaf ci has a centre that puts its pieces above the
  // shape floor (template_centre.cpp; nothing is created).
  // Memoized over the passes: a leaf's nodes do not move until assembly.
  bool fits(int ci, int corner) {
    if (!upgrades_on_) return true;
    const Key k = static_cast<Key>(ci) * 8 + static_cast<Key>(corner);
    if (const int* v = fits_memo_.find(k)) return *v != 0;
    Template_choice tc;
    tc.kind = 1;
    tc.corner = static_cast<std::uint8_t>(corner);
    const Template_pieces T = template_pieces(r_, ci, tc);
    const bool ok = fit_template_centre(T, T.q[0][T.at[0]], true).meets_floor;
    fits_memo_.insert(k, ok ? 1 : 0);
    return ok;
  }
  // Whether leaf ci split between the midpoints of edges e and e + 2 (halves) is above the floor
  // and cuts across its long direction (edges e and e + 2 the longer pair), so that the halves
  // are squarer than the leaf; halves along it would double the aspect ratio.
  bool halves_fit(int ci, int e) {
    if (!upgrades_on_) return false;
    const Key k = static_cast<Key>(ci) * 8 + 4 + static_cast<Key>(e % 2);
    if (const int* v = fits_memo_.find(k)) return *v != 0;
    Template_choice tc;
    tc.kind = 3;
    tc.corner = static_cast<std::uint8_t>(e % 2);
    const Template_pieces T = template_pieces(r_, ci, tc);
    const auto& q = T.q[0]; // leaf corner e, midpoints of e and e + 2, leaf corner e + 3
    const double split = 2 * (norm(q[1] - q[0]) + norm(q[3] - q[2])), across = norm(q[0] - q[3]) + norm(q[2] - q[1]);
    const bool ok = split > across && pieces_meet_floor(T);
    fits_memo_.insert(k, ok ? 1 : 0);
    return ok;
  }
  // Halves for leaf ci whose edges e and e + 2 are split: where template 1 fits at neither end of
  // e (the leaves the closure halves below when only e is split), template 2 would be the choice.
  bool halves_for(int ci, int e) {
    if (halved_.contains(static_cast<Key>(ci))) return true;
    return halves_fit(ci, e) && !fits(ci, e) && !fits(ci, (e + 1) % 4);
  }
  int graph_node(Key k) {
    const auto ins = gindex_.insert(k, static_cast<int>(gkey_.size()));
    if (ins.second) { gkey_.push_back(k); gadj_.emplace_back(); }
    return *ins.first;
  }
  bool active(int ci, int corner) const {
    const int* v = colour_.find(r_.corner_key(r_.cells[ci], corner));
    return v && *v == 1;
  }
  std::array<bool, 4> split_edges(int ci, int& n) const {
    std::array<bool, 4> sp;
    n = 0;
    for (int k = 0; k < 4; ++k) { sp[k] = split_.contains(r_.mid_key(r_.cells[ci], k)); n += sp[k]; }
    return sp;
  }

  // Gamma_lvl: edges of depth-lvl leaves with finer leaves across. An edge has finer leaves
  // across iff its midpoint is a node: only a split cell on the other side can have made it (it
  // is no corner of this leaf or of its ancestors' children).
  std::vector<int> frontier(const std::vector<int>& L) {
    std::vector<int> touched;
    for (int ci : L) {
      bool t = false;
      for (int k = 0; k < 4; ++k) {
        if (!r_.node_of.contains(r_.mid_key(r_.cells[ci], k))) continue;
        split_.insert(r_.mid_key(r_.cells[ci], k), 1);
        const int p = graph_node(r_.corner_key(r_.cells[ci], k)), q = graph_node(r_.corner_key(r_.cells[ci], (k + 1) % 4));
        gadj_[p].push_back(q);
        gadj_[q].push_back(p);
        t = true;
      }
      if (t) touched.push_back(ci);
    }
    return touched;
  }

  // How much a template 1 at `corner` of leaf ci crowds the node across from it, to which its
  // centre is joined (one element more there): 0 up to one element beyond a regular node's
  // count (4 inside, 2 on the boundary), then one per element more. A node where six patches
  // meet (Q13) or a boundary node with several elements is where the worst template-1 pieces
  // of bench/quality.py were (data/asymmetric.toml 4.82, shifted pinion 4.61, tip relief 4.48,
  // all at Q13).
  int crowding(int ci, int corner) {
    const Cell& c = r_.cells[ci];
    const int k = (corner + 2) % 4;
    const Key b = r_.corner_key(c, k);
    if (const int* v = crowding_memo_.find(b)) return *v;
    std::array<std::uint32_t, 4> U, V;
    r_.corners(c, U, V);
    r_.leaves_touching(c.face, U[k], V[k], touch_);
    const int kind = static_cast<int>(b >> 62);
    const Key idx = b & ((Key(1) << 62) - 1);
    const bool border = kind == 0   ? r_.input.is_border(Vertex_index(static_cast<Mesh::size_type>(idx)))
                        : kind == 1 ? r_.input.is_border(Edge_index(static_cast<Mesh::size_type>(idx >> 21)))
                                    : false;
    const int v = std::max(0, static_cast<int>(touch_.size()) - (border ? 2 : 4) - 1);
    crowding_memo_.insert(b, v);
    return v;
  }

  // Alternate activation: BFS 2-colouring in key order (deterministic). Each connected frontier
  // has two colourings; the other one is taken where its templates 1 crowd fewer nodes
  // (crowding), so that on most frontiers (no crowded node near) the colouring is the first.
  bool activate(const std::vector<int>& L) {
    std::vector<int> order(gkey_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::sort(order.begin(), order.end(), [&](int x, int y) { return gkey_[x] < gkey_[y]; });
    std::vector<int> col(gkey_.size(), -1), comp(gkey_.size(), -1);
    int ncomp = 0;
    for (int s0 : order) {
      if (col[s0] >= 0) continue;
      std::deque<int> q{s0};
      col[s0] = 1;
      comp[s0] = ncomp;
      while (!q.empty()) {
        const int x = q.front();
        q.pop_front();
        auto nb = gadj_[x];
        std::sort(nb.begin(), nb.end(), [&](int u, int w) { return gkey_[u] < gkey_[w]; });
        for (int y : nb) if (col[y] < 0) { col[y] = 1 - col[x]; comp[y] = ncomp; q.push_back(y); }
      }
      ++ncomp;
    }
    // Crowding of each colouring per frontier: the transition leaves at its nodes of each colour.
    std::vector<std::array<long, 2>> cost(ncomp, {0, 0});
    for (int ci : L)
      for (int k = 0; k < 4; ++k) {
        const int* g = gindex_.find(r_.corner_key(r_.cells[ci], k));
        if (g) cost[comp[*g]][col[*g]] += crowding(ci, k);
      }
    col_ = std::move(col);
    comp_ = std::move(comp);
    wants_.assign(ncomp, 0);
    bool any = false;
    for (int c = 0; c < ncomp; ++c) {
      wants_[c] = cost[c][0] < cost[c][1];
      any = any || wants_[c];
    }
    colour(std::vector<char>(ncomp, 0));
    return any;
  }
  // The first colouring, with the frontiers marked in `flipped` the other way.
  void colour(const std::vector<char>& flipped) {
    colour_.clear();
    for (std::size_t i = 0; i < gkey_.size(); ++i) colour_.insert(gkey_[i], flipped[comp_[i]] ? 1 - col_[i] : col_[i]);
  }
  // The f_O sum of the template pieces chosen for L (centres at the patch map's points).
  double pieces_oddy(const std::vector<int>& L) {
    double s = 0;
    for (int ci : L) {
      if (choice_[ci].kind == 0) continue;
      const Template_pieces T = template_pieces(r_, ci, choice_[ci]);
      for (int p = 0; p < T.count; ++p) s += std::min(quad_oddy(T.q[p]), 1e6);
    }
    return s;
  }

  // Transition elements: depth-lvl leaves with a corner on Gamma; split the edges at their
  // active corners (coarser sides are left to the closure).
  void transitions(const std::vector<int>& L, std::vector<int>& touched) {
    for (int ci : L)
      for (int k = 0; k < 4; ++k) {
        if (!active(ci, k)) continue;
        bool any = false;
        for (int e : {(k + 3) % 4, k}) {
          if (across(ci)[e] == Across::coarser) continue;
          split_.insert(r_.mid_key(r_.cells[ci], e), 1);
          any = true;
        }
        if (any) touched.push_back(ci);
      }
  }

  void add_edge(int ci, int e, std::deque<int>& work) {
    const Key mk = r_.mid_key(r_.cells[ci], e);
    if (split_.contains(mk)) return;
    split_.insert(mk, 1);
    if (across(ci)[e] == Across::coarser) {
      // Splitting would put a node inside a coarser element's edge: refine that one.
      const Cell& c = r_.cells[ci];
      const auto mid = Refiner::edge_mid(c, e);
      std::vector<int> t;
      r_.leaves_touching(c.face, mid[0], mid[1], t);
      for (int x : t) if (r_.cells[x].level < c.level && !in_conflict_[x]) { in_conflict_[x] = 1; conflicts_.push_back(x); }
      return;
    }
    const int other = r_.same_level_across(ci, e);
    if (other >= 0) work.push_back(other);
  }

  // Closure over the touched leaves and whatever the splits reach.
  void closure(const std::vector<int>& touched) {
    std::deque<int> work(touched.begin(), touched.end());
    while (!work.empty()) {
      const int ci = work.front();
      work.pop_front();
      int n = 0;
      const auto sp = split_edges(ci, n);
      if (n == 0 || n == 4) continue;
      const bool upgraded = static_cast<std::size_t>(ci) < upgraded_.size() && upgraded_[ci];
      // Opposite edges split on a stretched leaf: halves, which split no further edge.
      if (n == 2 && sp[0] == sp[2] && !upgraded && halves_for(ci, sp[0] ? 0 : 1)) continue;
      if (n == 2 && !upgraded) {
        int corner = -1;
        for (int k = 0; k < 4; ++k) if (sp[k] && sp[(k + 1) % 4]) corner = (k + 1) % 4;
        if (corner >= 0 && fits(ci, corner)) continue;
        if (corner >= 0) ++upgrades_;
      }
      if (n == 1 && !upgraded) {
        int e = 0;
        for (int k = 0; k < 4; ++k) if (sp[k]) e = k;
        // Template 1 at one end of the split edge: prefer the active end, then the end whose
        // other edge lies on the boundary (no propagation), then one not facing a coarser leaf.
        const int c0 = e, c1 = (e + 1) % 4;
        const int other0 = (e + 3) % 4, other1 = (e + 1) % 4;
        int pick;
        if (active(ci, c0) != active(ci, c1)) pick = active(ci, c0) ? other0 : other1;
        else if (across(ci)[other0] == Across::boundary) pick = other0;
        else if (across(ci)[other1] == Across::boundary) pick = other1;
        else if (across(ci)[other0] != Across::coarser) pick = other0;
        else pick = other1;
        // The corner between e and pick; the other end when template 1 there cannot be put
        // above the shape floor, and template 2 when neither can.
        const int corner = pick == other0 ? c0 : c1;
        // Neither end: halves across to the opposite edge when they are above the floor (they
        // split one edge, template 2 three), else template 2.
        if (!fits(ci, corner)) {
          if (fits(ci, corner == c0 ? c1 : c0)) pick = pick == other0 ? other1 : other0;
          else if (halves_fit(ci, e)) { pick = (e + 2) % 4; halved_.insert(static_cast<Key>(ci), 1); }
          else { pick = -1; ++upgrades_; }
        }
        if (pick >= 0) add_edge(ci, pick, work);
        else for (int k = 0; k < 4; ++k) if (!sp[k]) add_edge(ci, k, work);
      } else {
        for (int k = 0; k < 4; ++k) if (!sp[k]) add_edge(ci, k, work);
      }
      work.push_back(ci);
    }
  }

  void choose(const std::vector<int>& L) {
    for (int ci : L) {
      int n = 0;
      const auto sp = split_edges(ci, n);
      Template_choice tc;
      if (n == 4) tc.kind = 2;
      else if (n == 2 && sp[0] == sp[2]) { tc.kind = 3; tc.corner = sp[0] ? 0 : 1; }
      else if (n == 2)
        for (int k = 0; k < 4; ++k)
          if (sp[k] && sp[(k + 1) % 4]) { tc.kind = 1; tc.corner = static_cast<std::uint8_t>((k + 1) % 4); }
      choice_[ci] = tc;
    }
  }
};

// Template-1 leaves whose pieces no centre lifts above the shape floor, marked in `upgraded`;
// returns how many were marked.
std::size_t upgrade_stretched(Refiner& r, const std::vector<int>& leaves, const std::vector<Template_choice>& choice,
                              std::vector<char>& upgraded) {
  std::size_t n = 0;
  for (int ci : leaves) {
    if (choice[ci].kind != 1) continue;
    const Template_pieces T = template_pieces(r, ci, choice[ci]);
    if (fit_template_centre(T, T.q[0][T.at[0]]).meets_floor) continue;
    if (upgraded.size() <= static_cast<std::size_t>(ci)) upgraded.resize(r.cells.size(), 0);
    upgraded[ci] = 1;
    ++n;
  }
  return n;
}

} // namespace

std::vector<int> choose_templates(Refiner& r, std::vector<Template_choice>& choice, Refinement_report& report) {
  std::vector<char> upgraded;
  Key_map fits_memo{1024};
  std::size_t first_leaves = 0, upgrades_off_at = 0;
  for (int pass = 0;; ++pass) {
    std::vector<int> leaves = r.leaves();
    if (pass == 0) first_leaves = leaves.size();
    if (pass > max_passes || (upgrades_off_at > 0 && static_cast<std::size_t>(pass) > upgrades_off_at + max_passes / 4))
      throw Error("internal: hanging-node removal did not converge after " + std::to_string(pass) + " passes");
    choice.assign(r.cells.size(), Template_choice{});
    int max_level = 0;
    for (int ci : leaves) max_level = std::max(max_level, r.cells[ci].level);
    std::vector<std::vector<int>> by_level(max_level + 1);
    for (int ci : leaves) by_level[r.cells[ci].level].push_back(ci);
    std::vector<int> conflicts;
    std::vector<char> in_conflict(r.cells.size(), 0);
    // Upgrades can keep making conflicts (template 2 splits the edges of coarser neighbours); past
    // the growth bound the rest go on without them and the shape floor check reports what is left.
    if (upgrades_off_at == 0 && (leaves.size() > max_growth * first_leaves || pass >= max_passes / 2))
      upgrades_off_at = static_cast<std::size_t>(pass);
    const bool upgrades_on = upgrades_off_at == 0;
    if (!upgrades_on && report.templates_upgraded > 0) {
      upgraded.assign(upgraded.size(), 0); // the earlier upgrades are dropped: the report says none
      report.templates_upgraded = 0;
    }
    Transition_pass frontier_pass(r, choice, conflicts, in_conflict, upgraded, fits_memo, upgrades_on);
    for (int lvl = 0; lvl < max_level; ++lvl)
      if (!by_level[lvl].empty()) frontier_pass.run(by_level[lvl]);
    if (conflicts.empty()) {
      // Each upgrade round takes a pass; past the bound the shape floor check reports what is left.
      const std::size_t up = upgrades_on ? upgrade_stretched(r, leaves, choice, upgraded) : 0;
      if (up == 0) { report.templates_upgraded += frontier_pass.upgrades(); return leaves; }
      report.templates_upgraded += up;
      continue;
    }
    for (int x : conflicts) if (r.cells[x].child < 0) { r.split(x); ++report.closure_splits; }
    report.balance_splits += r.balance();
  }
}

} // namespace gearquad::detail
