// ISO 6336-3 method B nominal root stress from the tooth's own geometry (pair_analysis.h).
#include "detail/pair_geometry.h"

namespace gearquad {
using namespace detail;

Iso6336_root_stress iso6336_root_stress(const Tooth& tooth, Flank loaded, double t, double Fn, double b) {
  if (!(Fn >= 0.0)) throw Error("ISO 6336-3 root stress: the normal force " + fmt(Fn) + " N must be zero or positive");
  if (!(b > 0.0)) throw Error("ISO 6336-3 root stress: facewidth = " + mm(b) + " must be positive");
  const Flank other = loaded == right_flank ? left_flank : right_flank;
  const Boundary_curve fil_l = loaded == right_flank ? Boundary_curve::right_fillet : Boundary_curve::left_fillet;
  const Boundary_curve fil_o = loaded == right_flank ? Boundary_curve::left_fillet : Boundary_curve::right_fillet;
  const Boundary_curve prof = loaded == right_flank ? Boundary_curve::right_profile : Boundary_curve::left_profile;
  Iso6336_root_stress r;
  const double tl = iso6336_fillet_t(tooth, loaded), to = iso6336_fillet_t(tooth, other);
  r.tension_point = tooth.curve(fil_l).point(tl);
  r.compression_point = tooth.curve(fil_o).point(to);
  const Vec2 PL = loaded == right_flank ? r.compression_point : r.tension_point;
  const Vec2 PR = loaded == right_flank ? r.tension_point : r.compression_point;
  const Vec2 chord = PR - PL;
  r.s_Fn = norm(chord);
  const Vec2 e = chord / r.s_Fn, n = perp_left(e); // n towards the tip
  const Vec2 M = (PL + PR) * 0.5;
  r.load_point = tooth.curve(prof).point(t);
  r.load_direction = -tooth.outward_normal(prof, t);
  // The load line Q + s d meets the mid-normal M + u n: u = h_F.
  const Vec2 Q = r.load_point, d = r.load_direction;
  const double den = cross(d, n);
  if (std::abs(den) < 1e-12)
    throw Error("ISO 6336-3 root stress: the load line at the flank point is parallel to the tooth centreline");
  r.h_F = cross(d, Q - M) / den;
  const double cos_Fen = std::abs(dot(d, e));
  r.alpha_Fen_deg = deg(std::acos(std::min(1.0, cos_Fen)));
  const double kappa = flank_signed_curvature(tooth, fil_l, tl);
  if (!(kappa < 0.0))
    throw Error(std::string("ISO 6336-3 root stress: the ") + (loaded == right_flank ? "right" : "left") +
                " fillet is not concave at its 30-degree point (curvature " + fmt(kappa) + " 1/mm): no fillet radius rho_F");
  r.rho_F = -1.0 / kappa;
  r.L = r.s_Fn / r.h_F;
  r.q_s = r.s_Fn / (2.0 * r.rho_F);
  r.q_s_in_range = r.q_s >= 1.0 && r.q_s < 8.0;
  r.Y_S = (1.2 + 0.13 * r.L) * std::pow(r.q_s, 1.0 / (1.21 + 2.3 / r.L));
  r.normal_force = Fn;
  r.bending_moment = Fn * cos_Fen * r.h_F;
  r.sigma_F0 = 6.0 * r.bending_moment / (b * r.s_Fn * r.s_Fn) * r.Y_S;
  if (tooth.module > 0.0 && tooth.base_radius[loaded] > 0.0) {
    const double m = tooth.module, alpha_n = std::acos(tooth.base_radius[loaded] / tooth.pitch_radius);
    r.Y_F = 6.0 * (r.h_F / m) * cos_Fen / ((r.s_Fn / m) * (r.s_Fn / m) * std::cos(alpha_n));
    r.tangential_force = Fn * std::cos(alpha_n);
  }
  return r;
}

} // namespace gearquad

