// One position of the cycle: the model at that rotation, the CalculiX solve and the figures
// (transmission error, load share, mesh stiffness, pressure against Hertz, root stress, balances).
#include "gearquad/cycle.h"
#include "gearquad/error.h"
#include "gearquad/fe_results.h"
#include "gearquad/pair_analysis.h"
#include "gearquad/pipeline.h"
#include "gearquad/writers.h"
#include "cycle/json.h"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace gearquad {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// FNV-1a of the deck: a rerun reuses a position only when its model is the same, value for value.
std::string deck_hash(const std::string& deck) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : deck) { h ^= c; h *= 1099511628211ull; }
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

const Fillet_stress* loaded_fillet(const Fe_results& r, int gear, int tooth) {
  for (const Fillet_stress& f : r.fillets)
    if (f.gear == gear && f.tooth == tooth && f.curve == Boundary_curve::right_fillet) return &f;
  return nullptr;
}

double sigma_f0(const Tooth& tooth, double t, double force, double facewidth) {
  try {
    return iso6336_root_stress(tooth, right_flank, t, force, facewidth).sigma_F0;
  } catch (const Error&) {
    return cycle_nan; // a fillet without a 30-degree point: no ISO figure, the FE one stands
  }
}

Cycle_pair pair_figures(const Fe_model& fm, const Fe_results& res, std::size_t k) {
  const Contact_fe_result& c = res.contacts[k];
  Cycle_pair p;
  p.tooth1 = c.tooth1;
  p.tooth2 = c.tooth2;
  p.radius1 = c.radius1;
  p.radius2 = c.radius2;
  p.unloaded_gap = k < fm.contact_gap.size() ? fm.contact_gap[k] : 0.0;
  p.normal_force = c.normal_force;
  p.share = c.share;
  p.torque_share = c.normal_force * c.lever1 / fm.torque;
  p.p_max = c.p_max;
  p.hertz_p_max = c.hertz_applies ? c.hertz.p_max : cycle_nan;
  p.contact_width = c.width_fit;
  p.elements_across = c.avg_element_size > 0 ? c.width_fit / c.avg_element_size : 0.0;
  if (const Fillet_stress* f = loaded_fillet(res, 1, c.tooth1)) p.fillet_max_principal1 = f->max_principal;
  if (const Fillet_stress* f = loaded_fillet(res, 2, c.tooth2)) p.fillet_max_principal2 = f->max_principal;
  const Contact_point& cp = fm.contact.contacts[k];
  p.sigma_F0_1 = sigma_f0(fm.body[0].section.tooth, cp.t1, c.normal_force, fm.facewidth);
  p.sigma_F0_2 = sigma_f0(fm.body[1].section.tooth, cp.t2, c.normal_force, fm.facewidth);
  return p;
}

void evaluate(const Fe_model& fm, const Fe_results& res, const Cycle_setup& s, Cycle_position& P) {
  const Contact_fe_result& pc = res.contacts.at(res.primary);
  P.lever1 = pc.lever1;
  P.lever2 = pc.lever2;
  P.fe_rotation1 = res.rotation1;
  P.overlap_angle = fm.overlap_angle;
  // Approach along the line of action: the initial overlap plus gear 1's loaded turn (gear 2 held).
  const double delta = fm.overlap_angle * P.lever2 - res.rotation1 * P.lever1; // mm
  P.deflection_um = 1000.0 * delta;
  P.normal_load = fm.torque / P.lever1;
  P.mesh_stiffness = P.normal_load / fm.facewidth / P.deflection_um;
  const double te0 = s.te_unloaded_rad.at(P.index);
  P.te_unloaded_urad = 1e6 * te0;
  P.te_unloaded_um = 1000.0 * te0 * P.lever2;
  P.te_loaded_urad = 1e6 * (te0 + delta / P.lever2);
  P.te_loaded_um = 1000.0 * (te0 * P.lever2 + delta);
  double m1 = 0, m2 = 0;
  for (std::size_t k = 0; k < res.contacts.size(); ++k) {
    P.pairs.push_back(pair_figures(fm, res, k));
    m1 += res.contacts[k].normal_force * res.contacts[k].lever1;
    m2 += res.contacts[k].normal_force * res.contacts[k].lever2;
  }
  // Gear 2's reaction torque against what the FE contact forces imply (z2/z1 T for involutes).
  P.torque2 = res.torque2;
  P.torque2_expected = m1 > 0 ? fm.torque * m2 / m1 : cycle_nan;
  P.torque_balance_error = std::abs(res.torque2) / P.torque2_expected - 1.0;
  P.force_balance_error = res.force_balance.relative_error;
}

bool reusable(const std::string& dir, const std::string& hash, Cycle_position& P) {
  namespace fs = std::filesystem;
  if (!fs::exists(dir + "/results.json") || !fs::exists(dir + "/results_gear1.vtu") || !fs::exists(dir + "/results_gear2.vtu"))
    return false;
  try {
    std::ifstream in(dir + "/results.json");
    std::stringstream ss;
    ss << in.rdbuf();
    Cycle_position old = cycle_detail::position_from_json(ss.str());
    if (old.deck_hash != hash || old.index != P.index || !old.ok) return false;
    old.reused = true;
    P = old;
    return true;
  } catch (const std::exception&) {
    return false; // unreadable (an older format, a partial file from elsewhere): solve again
  }
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The results of a planned position: its deck must be the one this job makes there.
Fe_results collected_results(const Fe_model& fm, const std::string& dir, const std::string& hash) {
  namespace fs = std::filesystem;
  if (!fs::exists(dir + "/model.inp"))
    throw Error("no planned deck " + dir + "/model.inp: run gearquad cycle --plan with this job first");
  if (deck_hash(read_text(dir + "/model.inp")) != hash)
    throw Error(dir + "/model.inp is not this job's model at this position (planned with another job, option or version): plan again");
  if (!fs::exists(dir + "/model.frd") || !fs::exists(dir + "/model.dat"))
    throw Error("no CalculiX results in " + dir + " (model.frd, model.dat): run this position's line of tasks.txt");
  return read_calculix_results(fm, dir, fs::exists(dir + "/ccx.log") ? read_text(dir + "/ccx.log") : "");
}

} // namespace

Cycle_position run_cycle_position(const Job& job, const Cycle_setup& s, std::size_t i, const std::string& dir,
                                  const Cycle_options& o) {
  Cycle_position P;
  P.index = i;
  P.rotation1 = s.rotations.at(i);
  P.roll_deg = s.roll_deg.at(i);
  const Job pj = position_job(job, s, i, o);
  const Model_options mo = position_model_options(pj, s);
  auto t = Clock::now();
  const Fe_model fm = make_pair_model(pj, mo);
  const std::string hash = deck_hash(write_inp(fm, Dialect::calculix));
  P.seconds_model = since(t);
  if (reusable(dir, hash, P)) return P;
  P.deck_hash = hash;
  P.elements1 = fm.body[0].mesh.number_of_faces();
  P.elements2 = fm.body[1].mesh.number_of_faces();
  std::error_code ec;
  std::filesystem::remove(dir + "/results.json", ec); // a stale one must not survive a failed solve
  t = Clock::now();
  const Fe_results res = o.collect_only ? collected_results(fm, dir, hash) : solve_with_calculix(fm, dir, o.ccx);
  P.seconds_ccx = o.collect_only ? 0.0 : since(t); // a planned run's ccx time is the scheduler's
  evaluate(fm, res, s, P);
  P.ok = true;
  write_files_atomic({{dir + "/results_gear1.vtu", results_vtu(fm, res, 0)}, {dir + "/results_gear2.vtu", results_vtu(fm, res, 1)}});
  write_file_atomic(dir + "/results.json", cycle_detail::position_to_json(P)); // last: marks the position complete
  return P;
}

} // namespace gearquad
