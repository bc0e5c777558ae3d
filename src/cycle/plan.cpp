// The cycle from the geometry: positions, the section that holds every pair in contact, the
// single-contact limits, the unloaded transmission error; ISO 6336-1's stiffness for comparison.
#include "gearquad/cycle.h"
#include "gearquad/contact.h"
#include "gearquad/error.h"
#include "gearquad/pair_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace gearquad {

namespace {

double deg(double rad) { return rad * 180.0 / pi; }
double rad(double d) { return d * pi / 180.0; }

std::vector<double> position_rotations(const Cycle_options& o, double theta_pp, double pitch) {
  std::vector<double> r;
  const int n = o.positions;
  if (o.from_deg.has_value() != o.to_deg.has_value()) throw Error("cycle: give both --from and --to, or neither");
  if (o.from_deg) {
    if (n < 1) throw Error("cycle: --positions must be at least 1");
    if (n == 1 && *o.from_deg != *o.to_deg) throw Error("cycle: one position needs --from equal to --to");
    if (n > 1 && !(*o.from_deg != *o.to_deg)) throw Error("cycle: --from and --to are equal: give one position or a range");
    for (int i = 0; i < n; ++i)
      r.push_back(rad(n == 1 ? *o.from_deg : *o.from_deg + (*o.to_deg - *o.from_deg) * i / (n - 1)));
    return r;
  }
  if (n < 5) throw Error("cycle: --positions " + std::to_string(n) + " is too few for the default range (one pitch and a margin): give at least 5, or --from and --to");
  // Step pitch/(n-4): positions i and i+n-4 are one pitch apart, half a step of margin beyond.
  const double step = pitch / (n - 4);
  for (int i = 0; i < n; ++i) r.push_back(theta_pp + (0.5 * (n - 1) - i) * step); // decreasing: the sense of motion
  return r;
}

// Smallest section (teeth -floor((N-1)/2) .. ceil((N-1)/2)) holding [lo, hi].
int teeth_for(int lo, int hi) {
  for (int n = 1;; ++n)
    if (-((n - 1) / 2) <= lo && (n - 1) - (n - 1) / 2 >= hi) return n;
}

// Roll angles (deg) within [a, b] congruent to psi0 modulo the pitch.
std::vector<double> marks(double psi0, double pitch_deg, double a, double b) {
  std::vector<double> out;
  for (double k = std::ceil((a - psi0) / pitch_deg); psi0 + k * pitch_deg <= b; k += 1) out.push_back(psi0 + k * pitch_deg);
  return out;
}

double radius_at(const Tooth& t1, const Tooth& t2, double a, double rotation1, int tooth1) {
  const Contact_result c = tooth_contact_analysis(t1, t2, a, rotation1);
  for (const Contact_point& p : c.contacts)
    if (p.tooth1 == tooth1) return p.radius1;
  return cycle_nan;
}

} // namespace

Cycle_setup plan_cycle(const Job& user_job, const Cycle_options& user_options) {
  // A left-driving job runs as its mirror image driven clockwise: its rotations are the negatives.
  const Job job = driving_frame_job(user_job);
  Cycle_options o = user_options;
  if (o.from_deg) o.from_deg = driving_frame_rotation(user_job, *o.from_deg);
  if (o.to_deg) o.to_deg = driving_frame_rotation(user_job, *o.to_deg);
  if (job.gears.size() < 2 || !(job.centre_distance > 0.0))
    throw Error("the job '" + job.path + "' describes no pair: give [gear2] and [pair] centre_distance");
  if (o.jobs < 1) throw Error("cycle: --jobs must be at least 1");
  const Tooth t1 = make_tooth(job, 1), t2 = make_tooth(job, 2);
  const double a = job.centre_distance;
  Cycle_setup s;
  s.z1 = t1.teeth;
  s.z2 = t2.teeth;
  s.pitch1 = 2 * pi / s.z1;
  s.job_section_teeth = job.section_teeth;
  s.driving_flanks = job.mirrored ? left_flank : right_flank; // of the job file's pair
  s.mirrored = job.mirrored;
  for (int g = 0; g < 2; ++g) s.loaded_pressure_angle_deg[g] = driving_pressure_angle_deg(job, g + 1);
  const Pair_analysis pa = analyse_pair(t1, t2, a); // at the pitch point; errors for pairs that cannot mesh
  s.rotation_pitch_point = pa.rotation1;
  const Side_analysis& D = pa.side[drive_side];
  s.operating_pressure_angle_deg = D.operating_pressure_angle_deg;
  s.contact_ratio = D.contact_ratio;
  s.contact_start_rotation1 = D.contact_start_rotation1;
  s.contact_end_rotation1 = D.contact_end_rotation1;
  if (o.open_contact_gap && !(*o.open_contact_gap >= 0.0 && *o.open_contact_gap < 0.5 * job.centre_distance))
    throw Error("cycle: the open-contact gap (--open-gap, or plan.json's open_contact_gap) is " +
                std::to_string(*o.open_contact_gap) + " mm; give 0 (touching pairs only) or a gap in mm below half the centre distance (" +
                std::to_string(0.5 * job.centre_distance) + " mm)");
  if (o.open_contact_gap) {
    s.open_contact_gap = *o.open_contact_gap;
  } else if (!pa.contacts.empty() && pa.contacts.front().lever1 > 0) {
    // One pair at the whole normal load T / lever1 at 10 N/(mm um) for steel (210 GPa).
    const double c_low = 10.0 * job.youngs_modulus / 210000.0;                         // N/(mm um)
    const double load = job.torque * 1000.0 / pa.contacts.front().lever1 / job.gears[0].facewidth; // N/mm
    s.open_contact_gap = load / c_low / 1000.0;                                          // mm
  }
  s.rotations = position_rotations(o, s.rotation_pitch_point, s.pitch1);
  for (double r : s.rotations) s.roll_deg.push_back(deg(s.rotation_pitch_point - r));
  s.step_deg = s.rotations.size() > 1 ? std::abs(s.roll_deg[1] - s.roll_deg[0]) : 0.0;
  // Unloaded analysis at every position: the pairs that touch (for the section) and gear 2's lag.
  int lo1 = 0, hi1 = 0, lo2 = 0, hi2 = 0;
  bool any = false;
  std::vector<double> lag;
  const double p2 = 2 * pi / s.z2;
  for (std::size_t i = 0; i < s.rotations.size(); ++i) {
    const Contact_result c = tooth_contact_analysis(t1, t2, a, s.rotations[i]);
    if (c.contacts.empty())
      throw Error("cycle: no tooth pair touches at gear-1 rotation " + std::to_string(deg(s.rotations[i])) +
                  " deg (position " + std::to_string(i) + "): choose --from/--to within the mesh");
    for (const Contact_point& p : c.contacts) {
      if (!any) { lo1 = hi1 = p.tooth1; lo2 = hi2 = p.tooth2; any = true; }
      lo1 = std::min(lo1, p.tooth1); hi1 = std::max(hi1, p.tooth1);
      lo2 = std::min(lo2, p.tooth2); hi2 = std::max(hi2, p.tooth2);
    }
    s.pairs_unloaded.push_back(static_cast<int>(c.contacts.size()));
    double l = -(c.rotation2 + static_cast<double>(s.z1) / s.z2 * s.rotations[i]);
    if (!lag.empty()) l -= p2 * std::round((l - lag.front()) / p2); // the same tooth space of gear 2
    lag.push_back(l);
  }
  const double lag_min = *std::min_element(lag.begin(), lag.end());
  for (double l : lag) s.te_unloaded_rad.push_back(l - lag_min);
  // Every pair in contact over the range and one tooth each side, on both gears.
  s.section_teeth = std::max({job.section_teeth, teeth_for(lo1 - 1, hi1 + 1), teeth_for(lo2 - 1, hi2 + 1)});
  if (s.section_teeth > std::min(s.z1, s.z2))
    throw Error("cycle: the pairs in contact over the range need " + std::to_string(s.section_teeth) +
                " teeth per gear, more than the smaller gear has (" + std::to_string(std::min(s.z1, s.z2)) + "): shorten --from/--to");
  // Single contact of the tracked pair (in contact for rotations [lo, hi]) runs from lo + p (the
  // pair ahead leaves: LPSTC on gear 1) to hi - p (the pair behind enters: HPSTC), when 1 < eps < 2.
  const double lo = s.contact_start_rotation1, hi = s.contact_end_rotation1, p = s.pitch1;
  if (s.contact_ratio > 1.0 && s.contact_ratio < 2.0) {
    const double a0 = std::min(s.roll_deg.front(), s.roll_deg.back()), b0 = std::max(s.roll_deg.front(), s.roll_deg.back());
    s.single_begin_deg = marks(deg(s.rotation_pitch_point - (lo + p)), deg(p), a0, b0);
    s.single_end_deg = marks(deg(s.rotation_pitch_point - (hi - p)), deg(p), a0, b0);
    s.lpstc_radius1 = radius_at(t1, t2, a, lo + p - 1e-9, D.tooth1);
    s.hpstc_radius1 = radius_at(t1, t2, a, hi - p + 1e-9, D.tooth1);
  }
  return s;
}

Model_options position_model_options(const Job& pj, const Cycle_setup& s) {
  Model_options mo;
  mo.open_contact_gap = s.open_contact_gap;
  mo.penalty = pj.model.penalty;
  mo.friction = pj.model.friction;
  mo.overlap = pj.model.overlap;
  mo.contact_elements = pj.model.contact_elements;
  return mo;
}

Job position_job(const Job& job, const Cycle_setup& s, std::size_t i, const Cycle_options& o) {
  Job j = driving_frame_job(job); // the setup's rotations are of that frame
  j.refinement.at_pitch_point = false;
  j.refinement.rotation_deg = deg(s.rotations.at(i));
  j.section_teeth = s.section_teeth;
  if (o.automatic_contact) {
    j.model.contact_level = 0;
    j.model.contact_radius = 0.0;
  }
  return j;
}

Iso6336_stiffness iso6336_mesh_stiffness(const Job& user_job, double contact_ratio) {
  const Job job = driving_frame_job(user_job); // its right flanks are the loaded ones
  Iso6336_stiffness s;
  s.contact_ratio = contact_ratio;
  if (job.gears.size() < 2 || job.gears[0].from_points || job.gears[1].from_points) return s;
  // ISO 6336-1 method B, eq. for q': index 1 is the pinion (the gear with fewer teeth).
  const Rack_gear_params* g1 = &job.gears[0].rack;
  const Rack_gear_params* g2 = &job.gears[1].rack;
  if (g2->teeth < g1->teeth) std::swap(g1, g2);
  const double z1 = g1->teeth, z2 = g2->teeth, x1 = g1->profile_shift, x2 = g2->profile_shift;
  s.q_prime = 0.04723 + 0.15551 / z1 + 0.25791 / z2 - 0.00635 * x1 - 0.11654 * x1 / z1 - 0.00193 * x2 -
              0.24188 * x2 / z2 + 0.00529 * x1 * x1 + 0.00182 * x2 * x2;
  s.c_th = 1.0 / s.q_prime;
  // C_B from each basic rack (dedendum h_fP / m, pressure angle of the loaded flank), averaged.
  auto cb = [](const Rack_gear_params& g) {
    return (1.0 + 0.5 * (1.2 - g.dedendum_coef)) * (1.0 - 0.02 * (20.0 - g.flank[right_flank].pressure_angle_deg));
  };
  s.C_B = 0.5 * (cb(*g1) + cb(*g2));
  // Load below 100 N/mm (F_t at gear 1's pitch circle, K_A = 1) lowers c'.
  const double ft_b = job.torque * 1000.0 / (0.5 * job.gears[0].rack.module * job.gears[0].rack.teeth) / job.gears[0].facewidth;
  s.load_factor = ft_b < 100.0 ? ft_b / 100.0 : 1.0;
  s.c_prime = s.c_th * s.C_M * s.C_R * s.C_B * s.load_factor;
  s.c_gamma_alpha = s.c_prime * (0.75 * contact_ratio + 0.25);
  return s;
}

std::string cycle_position_dir(std::size_t i) {
  char b[32];
  std::snprintf(b, sizeof b, "pos_%03zu", i);
  return b;
}

std::size_t Cycle_result::failed() const {
  return static_cast<std::size_t>(std::count_if(positions.begin(), positions.end(), [](const Cycle_position& p) { return !p.ok; }));
}

} // namespace gearquad
