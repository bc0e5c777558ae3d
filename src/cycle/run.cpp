// The cycle's positions on worker threads, and the tables made of their results.
#include "gearquad/cycle.h"
#include "gearquad/error.h"
#include "detail/format.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <thread>

namespace gearquad {

Cycle_result run_cycle(const Job& job, const Cycle_options& o, const std::string& dir,
                       const std::function<void(const Cycle_position&, std::size_t, std::size_t)>& report) {
  const auto start = std::chrono::steady_clock::now();
  Cycle_result r;
  r.setup = plan_cycle(job, o);
  r.iso = iso6336_mesh_stiffness(job, r.setup.contact_ratio);
  r.jobs = o.jobs;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create the output directory '" + dir + "': " + ec.message());
  const std::size_t n = r.setup.rotations.size();
  r.positions.resize(n);
  std::atomic<std::size_t> next{0};
  std::mutex lock;
  std::size_t done = 0;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < n;) {
      Cycle_position p;
      try {
        p = run_cycle_position(job, r.setup, i, dir + "/" + cycle_position_dir(i), o);
      } catch (const std::exception& e) { // reported with the position; the others go on
        p = Cycle_position{};
        p.index = i;
        p.rotation1 = r.setup.rotations[i];
        p.roll_deg = r.setup.roll_deg[i];
        p.error = e.what();
      }
      std::lock_guard<std::mutex> g(lock);
      r.positions[i] = p;
      ++done;
      if (report) report(r.positions[i], done, n);
    }
  };
  std::vector<std::thread> pool;
  const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(o.jobs), n);
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

Cycle_summary summarise_cycle(const Cycle_result& r) {
  Cycle_summary s;
  std::vector<const Cycle_position*> ok;
  for (const Cycle_position& p : r.positions)
    if (p.ok) ok.push_back(&p);
  if (ok.empty()) return s;
  auto range = [&](double Cycle_position::*f) {
    double lo = ok.front()->*f, hi = lo;
    for (const Cycle_position* p : ok) { lo = std::min(lo, p->*f); hi = std::max(hi, p->*f); }
    return hi - lo;
  };
  s.te_loaded_ptp_urad = range(&Cycle_position::te_loaded_urad);
  s.te_loaded_ptp_um = range(&Cycle_position::te_loaded_um);
  s.te_unloaded_ptp_um = range(&Cycle_position::te_unloaded_um);
  double sum = 0;
  for (const Cycle_position* p : ok) {
    sum += p->te_loaded_um;
    // Single contact as loaded: one pair carries (an open pair that never closed has force 0;
    // the unloaded count would take loaded teeth's early contact and tip relief's gaps for single).
    const auto loaded = std::count_if(p->pairs.begin(), p->pairs.end(), [](const Cycle_pair& q) { return q.normal_force > 0; });
    if (loaded == 1)
      s.stiffness_single = std::isnan(s.stiffness_single) ? p->mesh_stiffness : std::max(s.stiffness_single, p->mesh_stiffness);
    s.max_torque_balance_error = std::max(s.max_torque_balance_error, std::abs(p->torque_balance_error));
    double shares = 0;
    for (const Cycle_pair& q : p->pairs) shares += q.torque_share;
    s.max_share_sum_error = std::max(s.max_share_sum_error, std::abs(shares - 1.0));
  }
  s.te_loaded_mean_um = sum / ok.size();
  // Mean mesh stiffness over one pitch: the positions from the first within one pitch of it
  // (equally spaced positions assumed); NaN when the range is shorter than a pitch.
  const double pitch = r.setup.pitch1 * 180.0 / pi, first = r.setup.roll_deg.front(), step = r.setup.step_deg;
  if (step > 0 && std::abs(r.setup.roll_deg.back() - first) >= pitch - 0.5 * step) {
    double k = 0;
    std::size_t m = 0, expected = 0;
    for (std::size_t i = 0; i < r.positions.size(); ++i) {
      if (std::abs(r.setup.roll_deg[i] - first) >= pitch - 0.5 * step) continue;
      ++expected;
      if (r.positions[i].ok) { k += r.positions[i].mesh_stiffness; ++m; }
    }
    if (m == expected && m > 0) s.stiffness_mean = k / m;
  }
  return s;
}

std::string cycle_csv(const Cycle_result& r) {
  
  auto n = [](double v) { return std::isfinite(v) ? detail::g17(v) : std::string(); };
  std::string out =
      "position,rotation1_deg,roll_deg,ok,pairs_in_contact,te_unloaded_urad,te_unloaded_um,te_loaded_urad,te_loaded_um,"
      "deflection_um,mesh_stiffness_N_per_mm_um,torque_balance_error,force_balance_error,tooth1,tooth2,radius1_mm,radius2_mm,"
      "normal_force_N,share,torque_share,p_max_MPa,hertz_p_max_MPa,p_max_vs_hertz,fillet_max_principal1_MPa,"
      "fillet_max_principal2_MPa,sigma_F0_1_MPa,sigma_F0_2_MPa,error\n";
  char b[64];
  for (const Cycle_position& p : r.positions) {
    std::snprintf(b, sizeof b, "%zu,", p.index);
    std::string head = b + n(p.rotation1 * 180.0 / pi) + "," + n(p.roll_deg) + "," + (p.ok ? "1" : "0") + ",";
    if (!p.ok) {
      std::string e = p.error;
      std::replace(e.begin(), e.end(), '"', '\'');
      std::replace(e.begin(), e.end(), '\n', ' ');
      out += head + std::string(23, ',') + "\"" + e + "\"\n";
      continue;
    }
    head += std::to_string(p.pairs.size()) + "," + n(p.te_unloaded_urad) + "," + n(p.te_unloaded_um) + "," + n(p.te_loaded_urad) +
            "," + n(p.te_loaded_um) + "," + n(p.deflection_um) + "," + n(p.mesh_stiffness) + "," + n(p.torque_balance_error) +
            "," + n(p.force_balance_error) + ",";
    for (const Cycle_pair& q : p.pairs)
      out += head + std::to_string(q.tooth1) + "," + std::to_string(q.tooth2) + "," + n(q.radius1) + "," + n(q.radius2) + "," +
             n(q.normal_force) + "," + n(q.share) + "," + n(q.torque_share) + "," + n(q.p_max) + "," + n(q.hertz_p_max) + "," +
             n(q.p_max / q.hertz_p_max - 1.0) + "," + n(q.fillet_max_principal1) + "," + n(q.fillet_max_principal2) + "," +
             n(q.sigma_F0_1) + "," + n(q.sigma_F0_2) + ",\n";
  }
  return out;
}

std::string cycle_pvd(const Cycle_result& r) {
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const Cycle_position& p : r.positions) {
    if (!p.ok) continue;
    for (int g = 1; g <= 2; ++g)
      out += "    <DataSet timestep=\"" + detail::g17(p.roll_deg) + "\" part=\"" + std::to_string(g - 1) +
             "\" file=\"" + cycle_position_dir(p.index) + "/results_gear" + std::to_string(g) + ".vtu\"/>\n";
  }
  return out + "  </Collection>\n</VTKFile>\n";
}

} // namespace gearquad
