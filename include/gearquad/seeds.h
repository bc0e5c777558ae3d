// gearquad, stage 3: mesh seeds on the curves c1..c23 of the decomposition (paper §2.2, §3.3).
#pragma once
#include "gearquad/decomposition.h"

#include <array>
#include <string>
#include <vector>

namespace gearquad {

enum class Distribution { uniform, geometric };

/// Division of one curve: n segments, uniform or in geometric progression. For a geometric
/// division `ratio` is the size of the last segment over the first (along the curve's direction).
struct Curve_division {
  int n = 0;
  Distribution distribution = Distribution::uniform;
  double ratio = 1.0;
};

struct Seeding_options {
  /// Number of divisions of the curves of R1, R2 and R3 in the automatic scheme of §3.3.
  int nseg = 2;
  /// Counts of operations IIa (c18), IIIa (c19), IV (c3, c15, c6) and V (c11, c17, c12) as
  /// multiples of nseg (n_II = II * nseg, ...) instead of rounded from the progressions; the
  /// progressions' ratios are still computed from the adjacent segments. 0 = from the
  /// progression, as in §3.3. The paper's meshes have II = III = 2, IV = 6, V = 1.
  struct Counts_per_nseg { int II = 0, III = 0, IV = 0, V = 0; };
  Counts_per_nseg counts_per_nseg;
  /// The counts the scheme takes from progressions (II-V; not the given ones) are capped so
  /// that a curve's segments are on average no shorter than the element size across its patch
  /// over max_aspect: a narrow top land or a small fillet beside a long profile would otherwise
  /// give hundreds of segments per curve. The paper's tooth is far below the cap.
  double max_aspect = 4.0;
  /// When true, `divisions[1..23]` are used as given (validated against R1-R7); else the
  /// automatic scheme computes them from nseg.
  bool explicit_divisions = false;
  std::array<Curve_division, 24> divisions{};
  /// Base meshes with more elements than this (all teeth) are refused before anything is
  /// allocated, with the estimate in the message. The pipeline holds about 1.6 kB per element
  /// (mesh, property maps, refinement, quality, comparison): 10^7 elements is about 16 GB.
  double max_elements = 1e7;
};

/// The seeds of every curve: t in [0, 1] along the curve's own direction, t[0] = 0, t[n] = 1.
struct Seeds {
  std::array<std::vector<double>, 24> t; ///< t[1..23]
  int n(int curve) const { return static_cast<int>(t[curve].size()) - 1; }
};

/// Checks R1-R7 (and R8 = n9 = n10, n11 = n12 with identical distributions when the rim
/// sides are shared by neighbouring teeth). Returns an empty string when they hold, else a
/// message naming the requirement and the numbers, e.g. "R4 needs n4 = n18 = n20 = n9, got 6, 6, 5, 6".
std::string check_requirements(const std::array<int, 24>& n, bool shared_rim_sides);

/// Seeds from the options (automatic scheme or explicit divisions). `shared_rim_sides`
/// imposes R8 so that the seeds of neighbouring teeth match. Throws Error on violated requirements.
Seeds seed_curves(const Decomposition& d, const Seeding_options& options, bool shared_rim_sides);

/// Elements of one tooth's base mesh with these seeds: the sum over patches A-H of the counts
/// of their bottom and right sides (Table 1).
double base_elements_per_tooth(const Seeds& seeds);

/// Throws Error when `teeth` teeth of these seeds exceed `options.max_elements`, with the
/// estimate (elements per tooth x teeth) in the message. seed_curves checks one tooth; this
/// checks the section before its mesh is built.
void check_base_mesh_size(const Seeds& seeds, int teeth, const Seeding_options& options);

/// Parameters of n segments in geometric progression with last/first size ratio `ratio`.
std::vector<double> geometric_parameters(int n, double ratio);

} // namespace gearquad
