// Internal: the quadtree of the local refinement (refinement.h). One tree per face of the input
// mesh, in the face's logical square [0, 2^20]^2 (dyadic coordinates U, V); nodes are identified
// across faces by a key: an input vertex, a dyadic position on an input edge, or a face interior
// point. New nodes are the patch's transfinite interpolation at the logical point, so that nodes
// on boundary curves lie on them.
//
// Cell levels here are depths below the input face; a face's absolute level is its input level
// (f:gq_level) plus the depth, which is what the level fields are compared with.
//
// The phases live in their own files: subdivision and balance (refinement/subdivision.cpp),
// the transition templates (refinement/transitions.cpp), assembly of the Surface_mesh
// (refinement/assembly.cpp); node identity is here and in refinement/refiner.cpp.
#pragma once
#include "gearquad/refinement.h"
#include "detail/key_map.h"

#include <array>
#include <atomic>
#include <deque>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <unordered_map>
#include <vector>

namespace gearquad::detail {

constexpr int max_depth = 20;             // dyadic resolution: depths up to 19 below an input face
constexpr std::uint32_t ONE = 1u << max_depth;

struct Cell {
  int face;                               // input face
  int level;                              // depth below the input face
  std::uint32_t i, j;                     // position among the 2^level x 2^level cells of the face
  int child = -1;                         // first of four consecutive children, or -1 for a leaf
  std::array<int, 4> nodes{-1, -1, -1, -1}; // corner node ids once known
};

/// What lies across an edge of a leaf: nothing, a leaf of the same depth, finer or coarser ones.
enum class Across { boundary, same, finer, coarser };

struct Face_info {
  std::array<Vertex_index, 4> v;          // corner k at the logical corner uv[k]
  std::array<Edge_index, 4> e;            // edge k joins v[k] and v[k+1]
  Corner_logical uv;
  int patch = 0, tooth = 0;
  int level = 0, transition = 0;          // of the input face
};

/// Tells whether a leaf must be split: its quad and absolute level in, true when some area or
/// field asks for more.
using Split_test = std::function<bool(const std::array<Vec2, 4>&, int)>;

/// The patch map's pieces (base_mesh.cpp; patch_point is patch_point_of_sides of the side points):
/// the bottom and top sides' points at xi (`xi_sides`), or the left and right sides' at eta.
void patch_side_points(const Decomposition& d, int patch, bool xi_sides, double u, std::array<Vec2, 2>& out);
Vec2 patch_point_of_sides(const Decomposition& d, int patch, double xi, double eta, const Vec2& B, const Vec2& T,
                          const Vec2& L, const Vec2& R);

/// patch_side_points memoized by their exact arguments (a direct-mapped cache, the newest kept):
/// the refinement's new nodes share logical coordinates along the quadtree's grid lines, so most
/// side points of a generation's nodes were just evaluated for a neighbour. The same doubles.
class Side_cache {
public:
  Side_cache() : slots_(std::size_t(1) << bits) {}
  std::array<Vec2, 2> at(const Decomposition& d, int patch, bool xi_sides, double u) {
    std::uint64_t b;
    std::memcpy(&b, &u, sizeof b);
    const int tag = 2 * patch + (xi_sides ? 0 : 1);
    Slot& s = slots_[((b ^ (static_cast<std::uint64_t>(tag) << 56)) * 0x9e3779b97f4a7c15ull) >> (64 - bits)];
    if (s.tag != tag || s.bits != b) {
      s.tag = tag;
      s.bits = b;
      patch_side_points(d, patch, xi_sides, u, s.p);
    }
    return s.p;
  }

private:
  static constexpr int bits = 14;
  struct Slot { std::uint64_t bits = 0; int tag = -1; std::array<Vec2, 2> p; };
  std::vector<Slot> slots_;
};

struct Refiner {
  const Gear_model& model;
  const Mesh& input;
  Gear_maps input_maps;
  std::vector<Face_info> faces;
  std::vector<Cell> cells;
  std::vector<int> root;                  // root cell of each input face
  Key_map node_of;
  std::vector<Vec2> pos;                  // node positions
  // Where a node lies: on input edge e (>= 0), at input vertex v (-2 - v), or inside a face (-1).
  std::vector<int> origin;
  static int input_vertex_of(int origin) { return -2 - origin; }
  std::vector<double> tooth_cos, tooth_sin;
  std::unordered_map<int, int> tooth_slot;
  std::vector<int> split_log;             // cells in the order they were split
  std::size_t balanced_upto = 0;          // split_log entries the balance has seen
  mutable std::vector<std::array<std::uint32_t, 3>> alias_buf;
  mutable std::vector<int> touch_buf;
  // While `defer_positions`, new face and edge nodes get their patch-map point later, from
  // flush_positions() (refinement/subdivision.cpp), which evaluates them in two halves on two
  // threads: the subdivision reads positions only a generation of cells later.
  struct Pending { int id, face; std::uint32_t U, V; };
  bool defer_positions = false;
  std::vector<Pending> pending;
  // The early storage's counts (Refined_mesh_storage::Early), published by split().
  struct Growth_target { std::atomic<std::size_t>* nodes; std::atomic<std::size_t>* leaves; };
  Growth_target growth{nullptr, nullptr};

  Refiner(const Gear_model& model, const Mesh& input);

  // --- node identity (inline: the hot path of subdivision and balance) ---
  std::array<double, 2> logical_at(int f, std::uint32_t U, std::uint32_t V) const {
    const double u = static_cast<double>(U) / ONE, v = static_cast<double>(V) / ONE;
    const auto& c = faces[f].uv.uv;
    return {(1 - u) * (1 - v) * c[0][0] + u * (1 - v) * c[1][0] + u * v * c[2][0] + (1 - u) * v * c[3][0],
            (1 - u) * (1 - v) * c[0][1] + u * (1 - v) * c[1][1] + u * v * c[2][1] + (1 - u) * v * c[3][1]};
  }
  Key key_of(int f, std::uint32_t U, std::uint32_t V, int* edge = nullptr, std::uint32_t* epos = nullptr) const {
    const Face_info& fi = faces[f];
    int corner = -1;
    if (U == 0 && V == 0) corner = 0;
    else if (U == ONE && V == 0) corner = 1;
    else if (U == ONE && V == ONE) corner = 2;
    else if (U == 0 && V == ONE) corner = 3;
    if (corner >= 0) return static_cast<Key>(fi.v[corner].idx());
    int k = -1;
    std::uint32_t s = 0;
    if (V == 0) { k = 0; s = U; }
    else if (U == ONE) { k = 1; s = V; }
    else if (V == ONE) { k = 2; s = ONE - U; }
    else if (U == 0) { k = 3; s = ONE - V; }
    if (k >= 0) {
      const bool forward = fi.v[k].idx() < fi.v[(k + 1) % 4].idx();
      const std::uint32_t cs = forward ? s : ONE - s;
      if (edge) { *edge = static_cast<int>(fi.e[k].idx()); *epos = cs; }
      return (Key(1) << 62) | (static_cast<Key>(fi.e[k].idx()) << 21) | cs;
    }
    return (Key(2) << 62) | (static_cast<Key>(f) << 40) | (static_cast<Key>(U) << 20) | V;
  }
  int node(int f, std::uint32_t U, std::uint32_t V) {
    int edge = -1;
    std::uint32_t epos = 0;
    const Key k = key_of(f, U, V, &edge, &epos);
    const int id = static_cast<int>(pos.size());
    const auto ins = node_of.insert(k, id);
    if (!ins.second) return *ins.first;
    if ((k >> 62) == 0) {
      const Vertex_index v(static_cast<Mesh::size_type>(k));
      pos.push_back({input.point(v).x(), input.point(v).y()});
      origin.push_back(-2 - static_cast<int>(v.idx()));
      return id;
    }
    place(id, f, U, V);
    origin.push_back(edge);
    return id;
  }
  // The centre of a cell being split: inside the cell, so only its children ever use it (they
  // get it here) and nothing looks it up by key: it skips the node table.
  int centre_node(int f, std::uint32_t U, std::uint32_t V) {
    const int id = static_cast<int>(pos.size());
    place(id, f, U, V);
    origin.push_back(-1);
    return id;
  }
  // The position of new node `id` (= pos.size()), now or, while deferred, at the next flush.
  void place(int id, int f, std::uint32_t U, std::uint32_t V) {
    if (!defer_positions) { pos.push_back(tfi_point(f, U, V)); return; }
    pos.push_back({0.0, 0.0});
    pending.push_back({id, f, U, V});
  }
  Vec2 tfi_point(int f, std::uint32_t U, std::uint32_t V, Side_cache* cache = nullptr) const {
    const Face_info& fi = faces[f];
    const auto lg = logical_at(f, U, V);
    Vec2 p;
    if (cache) {
      const auto bt = cache->at(model.decomposition, fi.patch, true, lg[0]), lr = cache->at(model.decomposition, fi.patch, false, lg[1]);
      p = patch_point_of_sides(model.decomposition, fi.patch, lg[0], lg[1], bt[0], bt[1], lr[0], lr[1]);
    } else {
      p = patch_point(model.decomposition, fi.patch, lg[0], lg[1]);
    }
    const int ts = tooth_slot.at(fi.tooth);
    return {tooth_cos[ts] * p.x - tooth_sin[ts] * p.y, tooth_sin[ts] * p.x + tooth_cos[ts] * p.y};
  }
  // Dyadic corners of a cell: (0,0), (1,0), (1,1), (0,1) in its face's local square.
  void corners(const Cell& c, std::array<std::uint32_t, 4>& U, std::array<std::uint32_t, 4>& V) const {
    const std::uint32_t s = ONE >> c.level, u0 = c.i * s, v0 = c.j * s;
    U = {u0, u0 + s, u0 + s, u0};
    V = {v0, v0, v0 + s, v0 + s};
  }
  std::array<int, 4> corner_nodes(Cell& c) {
    if (c.nodes[0] >= 0) return c.nodes;
    std::array<std::uint32_t, 4> U, V;
    corners(c, U, V);
    c.nodes = {node(c.face, U[0], V[0]), node(c.face, U[1], V[1]), node(c.face, U[2], V[2]), node(c.face, U[3], V[3])};
    return c.nodes;
  }
  std::array<Vec2, 4> quad_of(Cell& c) {
    const auto n = corner_nodes(c);
    return {pos[n[0]], pos[n[1]], pos[n[2]], pos[n[3]]};
  }
  // Leaves of face f whose closed square contains (U, V); with `below`, only those of depth
  // below it (in the same order: the subtrees left out hold only deeper leaves).
  void leaves_at(int f, std::uint32_t U, std::uint32_t V, std::vector<int>& out, int below = max_depth + 1) const {
    int stack[4 * max_depth + 8];
    int top = 0;
    stack[top++] = root[f];
    while (top > 0) {
      const int ci = stack[--top];
      const Cell& c = cells[ci];
      if (c.level >= below) continue;
      const std::uint32_t s = ONE >> c.level, u0 = c.i * s, v0 = c.j * s;
      if (U < u0 || U > u0 + s || V < v0 || V > v0 + s) continue;
      if (c.child < 0) out.push_back(ci);
      else for (int k = 0; k < 4; ++k) stack[top++] = c.child + k;
    }
  }
  // Dyadic coordinates of the midpoint of edge k (corner k to k+1) of a cell.
  static std::array<std::uint32_t, 2> edge_mid(const Cell& c, int k) {
    static const std::uint32_t du[4] = {1, 2, 1, 0}, dv[4] = {0, 1, 2, 1};
    const std::uint32_t s = ONE >> c.level, h = s / 2;
    return {c.i * s + du[k] * h, c.j * s + dv[k] * h};
  }
  // Key of the midpoint of edge k of a cell: it identifies the edge.
  Key mid_key(const Cell& c, int k) const {
    const auto m = edge_mid(c, k);
    return key_of(c.face, m[0], m[1]);
  }
  Key corner_key(const Cell& c, int k) const {
    std::array<std::uint32_t, 4> U, V;
    corners(c, U, V);
    return key_of(c.face, U[k], V[k]);
  }
  int absolute_level(const Cell& c) const { return faces[c.face].level + c.level; }

  // --- refinement/refiner.cpp ---
  void setup_face(Face_index f);
  void aliases(int f, std::uint32_t U, std::uint32_t V, std::vector<std::array<std::uint32_t, 3>>& out) const;
  void leaves_touching(int f, std::uint32_t U, std::uint32_t V, std::vector<int>& out, int below = max_depth + 1) const;
  std::vector<int> leaves() const;
  int same_level_across(int ci, int k) const;
  Across across(int ci, int k) const;
  void node_maps(int n, int f, std::uint32_t U, std::uint32_t V, Logical& lgc, Boundary_param& b) const;
  Boundary_param boundary_param(const Face_info& fi, const std::array<double, 2>& lg) const;

  // --- refinement/subdivision.cpp ---
  /// The positions of the pending nodes (the same doubles as evaluated at once).
  void flush_positions();
  void split(int ci);
  /// Splits leaves while `needs_split` asks, then balances; returns the balance splits.
  /// `before_balance`, when given, is called once the split tests are done (to start work that
  /// runs beside the balance: it must not touch the refiner). `top_level` >= 0: the test has no
  /// side effects, may run on two threads, and splits no leaf at or above this absolute level.
  std::size_t subdivide(const Split_test& needs_split, const std::function<void()>& before_balance = {},
                        int top_level = -1);
  void test_round(const Split_test& needs_split, bool pure, int top_level, const std::deque<int>& work, std::size_t round,
                  std::vector<char>& wants);
  /// Strong 2:1 balance over the cells split since the last call; returns the splits it made.
  std::size_t balance();
  bool coarser_at_corners(const Cell& c, std::vector<std::array<std::uint32_t, 3>>& al, std::vector<int>& out) const;
};

/// kind 0: no template; 1: template 1 at `corner`; 2: template 2; 3: halves, the element split
/// between the midpoints of edges `corner` and `corner` + 2 (transitions.cpp: stretched elements).
struct Template_choice { std::uint8_t kind = 0, corner = 0; };

/// Transition templates for every leaf (refinement/transitions.cpp): Gamma_i from the coarsest
/// up, alternate activation, closure; refines coarser neighbours where a template would split
/// their edge, and starts over until nothing conflicts. Returns the final leaves.
std::vector<int> choose_templates(Refiner& refiner, std::vector<Template_choice>& choice, Refinement_report& report);

using Dyadic = std::array<std::uint32_t, 2>;

/// The pieces of template `tc` on cell c as dyadic points of its face, and the index of the
/// centre in each piece (-1: none, for halves); returns the number of pieces
/// (refinement/template_centre.cpp).
int template_layout(const Cell& c, Template_choice tc, std::array<std::array<Dyadic, 4>, 4>& d, std::array<int, 4>& at);

/// A template's pieces as points (the centre at its patch-map point) and the centre's index in each.
struct Template_pieces {
  int count = 0;
  std::array<std::array<Vec2, 4>, 4> q;
  std::array<int, 4> at{};
};
/// The pieces of template `tc` on leaf ci; creates no node (refinement/template_centre.cpp).
Template_pieces template_pieces(Refiner& refiner, int ci, Template_choice tc);

/// Where a template's centre goes: `start` (the patch-map point) when every piece is valid and
/// at twice the shape floor (mesh_checks.h, a margin for smoothing) there; else the best point of the kernel (the centres
/// that keep every piece valid, exact): largest smallest scaled Jacobian, then smallest largest
/// f_O. `valid` false: the kernel is empty; `meets_floor` false: no centre gives pieces above
/// the floor (refinement/template_centre.cpp). `until_floor`: stop at the first point above the
/// floor (for a yes or no).
struct Centre_fit {
  Vec2 at;
  bool moved = false, valid = false, meets_floor = false;
  double scaled_jacobian = 0; ///< the smallest over the pieces at `at`
};
Centre_fit fit_template_centre(const Template_pieces& pieces, const Vec2& start, bool until_floor = false);

/// Whether pieces without a centre (halves) are valid and at twice the shape floor, as
/// fit_template_centre holds template pieces.
bool pieces_meet_floor(const Template_pieces& pieces);

class Side_work;

/// The refined mesh's storage: the Surface_mesh with its gq_ maps, allocated and first touched
/// (the kernel zeroes every new page: about 240 MB at 10^6 elements) on a second thread, started
/// before the subdivision's balance so that it runs beside the balance and the templates
/// (refinement/assembly.cpp). Sized for the leaves and nodes the subdivision made, with
/// capacity for the templates' pieces and nodes beyond; the assembly grows it to its bounds.
class Refined_mesh_storage {
public:
  explicit Refined_mesh_storage(const Refiner& refiner);
  /// Started before the subdivision (big input meshes): the second thread grows the storage as
  /// the subdivision's counts grow (Refiner::growth, published every 256 splits), so that its
  /// pages are touched beside the split tests too, until size_final() gives the counts the
  /// one-shot constructor would have sized it for (same sizes, larger untouched capacity).
  struct Early {};
  Refined_mesh_storage(const Refiner& refiner, Early);
  /// The counts at which the early storage stops growing: the refiner's now (after the tests).
  void size_final(const Refiner& refiner);
  ~Refined_mesh_storage(); // waits for the second thread
  Refined_mesh_storage(const Refined_mesh_storage&) = delete;
  Refined_mesh_storage& operator=(const Refined_mesh_storage&) = delete;
  /// Waits for the storage (rethrows its error, e.g. bad_alloc).
  void join();

  Mesh mesh;
  Gear_maps maps;
  struct Growth { std::atomic<std::size_t> nodes{0}, leaves{0}; std::atomic<bool> final{false}; };
  Growth growth;
private:
  std::unique_ptr<Side_work> work_;
};

/// The Surface_mesh of the leaves and their templates, with the gq_ maps (refinement/assembly.cpp),
/// built in `storage` (made after the subdivision, before the templates).
Mesh assemble_refined_mesh(Refiner& refiner, const std::vector<int>& leaves, const std::vector<Template_choice>& choice,
                           Refinement_report& report, Refined_mesh_storage& storage);

} // namespace gearquad::detail
