#include "gearquad/fe_results.h"
#include "gearquad/error.h"
#include "gearquad/writers.h"
#include "detail/svg_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace gearquad {
namespace {

constexpr double pi = 3.14159265358979323846;

double curvature_radius(const Curve& c, double t) {
  const double dt = 1e-5;
  const double t0 = std::max(0.0, t - dt), t1 = std::min(1.0, t + dt);
  const Vec2 a = c.tangent(t0), b = c.tangent(t1);
  const double dtheta = std::atan2(cross(a, b), dot(a, b));
  return std::abs((t1 - t0) * c.length() / dtheta);
}

// The last block of a result type in an .frd file: node id -> values.
std::map<std::size_t, std::vector<double>> frd_block(const std::vector<std::string>& lines, const std::string& name) {
  std::size_t start = std::string::npos;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind(" -4  " + name, 0) == 0) start = i;
  if (start == std::string::npos) throw Error("CalculiX results have no " + name + " block");
  std::map<std::size_t, std::vector<double>> out;
  for (std::size_t i = start + 1; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.rfind(" -3", 0) == 0) break;
    if (l.rfind(" -1", 0) != 0 || l.size() < 25) continue;
    const std::size_t id = std::stoul(l.substr(3, 10));
    std::vector<double> v;
    for (std::size_t p = 13; p + 12 <= l.size(); p += 12) v.push_back(std::stod(l.substr(p, 12)));
    out[id] = v;
  }
  return out;
}

bool have_ccx() { return std::system("command -v ccx >/dev/null 2>&1") == 0; }

} // namespace

Hertz_result hertz_line_contact(const Fe_model& m) {
  const Contact_point& cp = m.contact.contacts.front();
  Hertz_result h;
  const Curve& f1 = m.body[0].section.tooth.curve(Boundary_curve::right_profile);
  const Curve& f2 = m.body[1].section.tooth.curve(Boundary_curve::right_profile);
  h.radius1 = curvature_radius(f1, cp.t1);
  h.radius2 = curvature_radius(f2, cp.t2);
  h.effective_radius = h.radius1 * h.radius2 / (h.radius1 + h.radius2);
  const int z1 = m.body[0].section.tooth.teeth;
  const Vec2 n = rotate(f1.left_normal(cp.t1), m.contact.rotation1 - cp.tooth1 * 2 * pi / z1);
  const double lever = std::abs(cross(cp.world - m.body[0].pose.centre, n));
  h.normal_load = m.force_load ? norm(m.force) : m.torque / lever;
  h.load_per_length = h.normal_load / m.facewidth;
  h.e_star = m.youngs_modulus / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
  h.half_width = std::sqrt(4.0 * h.load_per_length * h.effective_radius / (pi * h.e_star));
  h.p_max = 2.0 * h.load_per_length / (pi * h.half_width);
  return h;
}

Fe_results solve_with_calculix(const Fe_model& m, const std::string& dir) {
  if (!have_ccx())
    throw Error("CalculiX (ccx) is not installed: install Debian's package calculix-ccx (apt-get install calculix-ccx)");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create '" + dir + "': " + ec.message());
  const std::string inp = write_inp(m, Dialect::calculix);
  write_file_atomic(dir + "/model.inp", inp);
  for (const char* ext : {".frd", ".dat", ".sta", ".cvg"}) std::filesystem::remove(dir + "/model" + ext, ec);
  const std::string cmd = "cd '" + dir + "' && OMP_NUM_THREADS=1 ccx -i model > ccx.log 2>&1";
  const int rc = std::system(cmd.c_str());
  std::string log;
  {
    std::ifstream in(dir + "/ccx.log");
    std::stringstream ss;
    ss << in.rdbuf();
    log = ss.str();
  }
  auto tail = [&] { return log.size() > 600 ? log.substr(log.size() - 600) : log; };
  if (rc != 0 || log.find("*ERROR") != std::string::npos || log.find("Job finished") == std::string::npos)
    throw Error("CalculiX failed on " + dir + "/model.inp (see ccx.log): ..." + tail());
  std::vector<std::string> frd;
  {
    std::ifstream in(dir + "/model.frd");
    if (!in) throw Error("CalculiX wrote no results file " + dir + "/model.frd");
    std::string l;
    while (std::getline(in, l)) frd.push_back(l);
  }
  Fe_results r;
  r.ccx_log = log;
  r.hertz = hertz_line_contact(m);
  const Model_numbering num = model_numbering(m, Dialect::calculix);
  const auto contact = frd_block(frd, "CONTACT");
  const auto stress = frd_block(frd, "STRESS");
  const auto forces = frd_block(frd, "FORC");
  // Node ids as write_inp numbers them (vertex order of each body).
  std::array<std::vector<std::size_t>, 2> id;
  for (int b = 0; b < 2; ++b) {
    const Mesh& mesh = m.body[b].mesh;
    id[b].assign(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), 0);
    std::size_t k = num.node_offset[b];
    for (Vertex_index v : mesh.vertices()) id[b][v.idx()] = ++k;
  }
  // Pressure along the contact flank of gear 1's tooth in contact.
  const Contact_point& cp = m.contact.contacts.front();
  const Mesh& m1 = m.body[0].mesh;
  const Gear_maps M1 = gear_maps(m1, "the results of gear 1");
  const double Lp = m.body[0].section.tooth.curve(Boundary_curve::right_profile).length();
  for (Vertex_index v : m1.vertices()) {
    const Boundary_param b = M1.boundary[v];
    if (b.curve != static_cast<int>(Boundary_curve::right_profile) || b.tooth != cp.tooth1) continue;
    Pressure_point pp;
    pp.node = id[0][v.idx()];
    pp.world = {m1.point(v).x(), m1.point(v).y()};
    pp.s = (b.t - cp.t1) * Lp;
    const auto it = contact.find(pp.node);
    pp.pressure = it != contact.end() && it->second.size() >= 4 ? it->second[3] : 0.0;
    r.pressure.push_back(pp);
  }
  if (r.pressure.empty()) throw Error("no flank nodes of gear 1's tooth " + std::to_string(cp.tooth1) + " in the model");
  std::sort(r.pressure.begin(), r.pressure.end(), [](const Pressure_point& a, const Pressure_point& b) { return a.s < b.s; });
  double s_lo = 1e300, s_hi = -1e300;
  for (const auto& p : r.pressure) {
    if (p.pressure > r.p_max) { r.p_max = p.pressure; r.s_at_p_max = p.s; }
  }
  if (!(r.p_max > 0)) throw Error("CalculiX reports no contact pressure on gear 1's flank: the contact did not close");
  for (const auto& p : r.pressure)
    if (p.pressure > 1e-3 * r.p_max) { s_lo = std::min(s_lo, p.s); s_hi = std::max(s_hi, p.s); }
  r.width_nodes = s_hi - s_lo;
  // Semi-ellipse p0 sqrt(1 - ((s - c)/b)^2) by least squares: p0 in closed form, (c, b) searched.
  {
    auto err = [&](double c, double b, double& p0) {
      double num_ = 0, den = 0;
      for (const auto& p : r.pressure) {
        const double u = (p.s - c) / b, e = u * u < 1 ? std::sqrt(1 - u * u) : 0.0;
        num_ += e * p.pressure; den += e * e;
      }
      p0 = den > 0 ? num_ / den : 0;
      double s2 = 0;
      for (const auto& p : r.pressure) {
        const double u = (p.s - c) / b, e = u * u < 1 ? std::sqrt(1 - u * u) : 0.0;
        s2 += (p.pressure - p0 * e) * (p.pressure - p0 * e);
      }
      return s2;
    };
    double best = 1e300, bc = r.s_at_p_max, bb = std::max(1e-3, 0.5 * r.width_nodes), p0 = r.p_max;
    double dc = std::max(1e-3, 0.25 * r.width_nodes), db = 0.5 * bb;
    for (int it = 0; it < 60; ++it) {
      bool improved = false;
      for (double c : {bc - dc, bc, bc + dc})
        for (double b : {bb - db, bb, bb + db}) {
          if (b <= 1e-6) continue;
          double q;
          const double e = err(c, b, q);
          if (e < best) { best = e; bc = c; bb = b; p0 = q; improved = true; }
        }
      if (!improved) { dc *= 0.5; db *= 0.5; }
    }
    r.width_fit = 2 * bb;
    r.p0_fit = p0;
    r.centre_fit = bc;
  }
  // Element size where the flank is loaded.
  {
    std::set<std::size_t> loaded;
    for (const auto& p : r.pressure) if (p.pressure > 1e-3 * r.p_max) loaded.insert(p.node);
    double sum = 0;
    int n = 0;
    for (Face_index f : m1.faces()) {
      bool touches = false;
      std::array<Vec2, 4> q;
      int k = 0;
      for (Vertex_index v : CGAL::vertices_around_face(m1.halfedge(f), m1)) {
        touches = touches || loaded.count(id[0][v.idx()]);
        if (k < 4) q[k++] = {m1.point(v).x(), m1.point(v).y()};
      }
      if (!touches) continue;
      double a = 0;
      for (int i = 0; i < 4; ++i) a += cross(q[i], q[(i + 1) % 4]);
      sum += std::sqrt(0.5 * std::abs(a));
      ++n;
    }
    r.avg_element_size_contact = n ? sum / n : 0;
  }
  // Von Mises at gear 1's nodes.
  r.von_mises_nodes1.assign(m1.number_of_vertices() + m1.number_of_removed_vertices(), 0.0);
  for (Vertex_index v : m1.vertices()) {
    const auto it = stress.find(id[0][v.idx()]);
    if (it == stress.end() || it->second.size() < 4) continue;
    const auto& s = it->second;
    const double vm = std::sqrt(0.5 * ((s[0] - s[1]) * (s[0] - s[1]) + (s[1] - s[2]) * (s[1] - s[2]) + (s[2] - s[0]) * (s[2] - s[0])) +
                                3 * s[3] * s[3]);
    r.von_mises_nodes1[v.idx()] = vm;
  }
  // Regions: within 1 mm of the contact point; within 1.5 mm of the ISO fillet points.
  const Section& s1 = m.body[0].section;
  const double rot = -cp.tooth1 * 2 * pi / s1.tooth.teeth;
  const std::array<Vec2, 2> fillet_pts{
      to_world(m.body[0].pose, rotate(s1.tooth.curve(Boundary_curve::right_fillet).point(iso6336_fillet_t(s1.tooth, right_flank)), rot)),
      to_world(m.body[0].pose, rotate(s1.tooth.curve(Boundary_curve::left_fillet).point(iso6336_fillet_t(s1.tooth, left_flank)), rot))};
  for (Vertex_index v : m1.vertices()) {
    const Vec2 p{m1.point(v).x(), m1.point(v).y()};
    const double vm = r.von_mises_nodes1[v.idx()];
    if (norm(p - cp.world) < 1.0 && vm > r.von_mises_contact) {
      r.von_mises_contact = vm;
      r.von_mises_contact_at = p;
      r.von_mises_contact_depth = norm(p - cp.world);
    }
    for (int k = 0; k < 2; ++k)
      if (norm(p - fillet_pts[k]) < 1.5 && vm > r.von_mises_fillet[k]) { r.von_mises_fillet[k] = vm; r.von_mises_fillet_at[k] = p; }
  }
  // Gear 2's reaction torque about O2 from the nodal forces of its rim.
  {
    const Mesh& m2 = m.body[1].mesh;
    const Vec2 c = m.body[1].pose.centre;
    for (Vertex_index v : m2.vertices()) {
      const auto it = forces.find(id[1][v.idx()]);
      if (it == forces.end() || it->second.size() < 2) continue;
      r.torque2 += cross(Vec2{m2.point(v).x(), m2.point(v).y()} - c, {it->second[0], it->second[1]});
    }
  }
  // Rotation of O1 from the .dat file: the ROT node's first displacement, last time.
  {
    std::ifstream in(dir + "/model.dat");
    std::string l;
    bool in_block = false;
    while (std::getline(in, l)) {
      if (l.find("displacements (vx,vy,vz) for set REFS") != std::string::npos) { in_block = true; continue; }
      if (in_block) {
        std::istringstream ss(l);
        std::size_t node;
        double ux;
        if (ss >> node >> ux) { if (node == num.rot1) r.rotation1 = ux; }
        else if (!l.empty() && l.find_first_not_of(' ') != std::string::npos) in_block = false;
      }
    }
  }
  return r;
}

std::string pressure_svg(const Fe_results& r) {
  const double W = 760, H = 460, x0 = 70, y0 = 40, pw = 650, ph = 360;
  const double b = std::max(r.hertz.half_width, 0.5 * r.width_fit);
  const double smin = r.centre_fit - 3 * b, smax = r.centre_fit + 3 * b;
  const double pmax = 1.15 * std::max(r.p_max, r.hertz.p_max);
  auto X = [&](double s) { return x0 + (s - smin) / (smax - smin) * pw; };
  auto Y = [&](double p) { return y0 + ph - p / pmax * ph; };
  std::string o = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"760\" height=\"460\">\n"
                  "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"#000\"/>\n", x0, y0, pw, ph);
  o += buf;
  for (int i = 0; i <= 5; ++i) {
    const double p = pmax * i / 5, s = smin + (smax - smin) * i / 5;
    std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"%g\" font-size=\"11\" text-anchor=\"end\" font-family=\"sans-serif\">%.0f</text>\n", x0 - 5, Y(p) + 4, p);
    o += buf;
    std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"%g\" font-size=\"11\" text-anchor=\"middle\" font-family=\"sans-serif\">%.3f</text>\n", X(s), y0 + ph + 16, s);
    o += buf;
  }
  o += "<text x=\"380\" y=\"450\" font-size=\"13\" text-anchor=\"middle\" font-family=\"sans-serif\">distance along the flank from the contact point (mm)</text>\n";
  o += "<text x=\"16\" y=\"230\" font-size=\"13\" font-family=\"sans-serif\" transform=\"rotate(-90 16 230)\" text-anchor=\"middle\">contact pressure (MPa)</text>\n";
  // Hertz semi-ellipse centred at the fitted centre.
  std::string path = "<polyline fill=\"none\" stroke=\"#d62728\" stroke-width=\"2\" points=\"";
  for (int i = 0; i <= 200; ++i) {
    const double s = r.centre_fit - r.hertz.half_width + 2 * r.hertz.half_width * i / 200;
    const double u = (s - r.centre_fit) / r.hertz.half_width;
    std::snprintf(buf, sizeof buf, "%.2f,%.2f ", X(s), Y(r.hertz.p_max * std::sqrt(std::max(0.0, 1 - u * u))));
    path += buf;
  }
  o += path + "\"/>\n";
  for (const auto& p : r.pressure) {
    if (p.s < smin || p.s > smax) continue;
    std::snprintf(buf, sizeof buf, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"3.5\" fill=\"#1f77b4\"/>\n", X(p.s), Y(p.pressure));
    o += buf;
  }
  std::snprintf(buf, sizeof buf,
                "<text x=\"%g\" y=\"28\" font-size=\"13\" font-family=\"sans-serif\">FE (points): max %.0f MPa, width %.3f mm; Hertz (line): %.0f MPa, %.3f mm</text>\n",
                x0, r.p_max, r.width_fit, r.hertz.p_max, 2 * r.hertz.half_width);
  o += buf;
  return o + "</svg>\n";
}

std::string von_mises_svg(const Fe_model& m, const Fe_results& r) {
  const Mesh& mesh = m.body[0].mesh;
  const Contact_point& cp = m.contact.contacts.front();
  // The loaded tooth and its neighbourhood.
  std::vector<Vec2> pts;
  for (Vertex_index v : mesh.vertices()) {
    const Vec2 p{mesh.point(v).x(), mesh.point(v).y()};
    if (norm(p - cp.world) < 6.0) pts.push_back(p);
  }
  detail::Svg_canvas cv;
  cv.fit(pts, 900);
  double vmax = 0;
  for (double v : r.von_mises_nodes1) vmax = std::max(vmax, v);
  std::string o = cv.header();
  auto colour = [&](double v) {
    const double t = std::clamp(v / vmax, 0.0, 1.0);
    // blue -> green -> yellow -> red
    const double rr = std::clamp(2 * t - 0.5, 0.0, 1.0), gg = t < 0.75 ? std::clamp(2 * t, 0.0, 1.0) : 1 - (t - 0.75) * 4,
                 bb = std::clamp(1 - 2 * t, 0.0, 1.0);
    char b[16];
    std::snprintf(b, sizeof b, "#%02x%02x%02x", int(255 * rr), int(255 * std::clamp(gg, 0.0, 1.0)), int(255 * bb));
    return std::string(b);
  };
  for (Face_index f : mesh.faces()) {
    double s = 0;
    std::string poly;
    bool near = false;
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      s += 0.25 * r.von_mises_nodes1[v.idx()];
      const Vec2 p{mesh.point(v).x(), mesh.point(v).y()};
      near = near || norm(p - cp.world) < 6.5;
      poly += detail::Svg_canvas::num(cv.X(p.x)) + "," + detail::Svg_canvas::num(cv.Y(p.y)) + " ";
    }
    if (!near) continue;
    o += "<polygon fill=\"" + colour(s) + "\" stroke=\"#222\" stroke-width=\"0.2\" points=\"" + poly + "\"/>\n";
  }
  char buf[200];
  for (int i = 0; i <= 10; ++i)
    o += "<rect x=\"" + detail::Svg_canvas::num(10 + 20 * i) + "\" y=\"10\" width=\"20\" height=\"12\" fill=\"" + colour(vmax * i / 10) + "\"/>\n";
  std::snprintf(buf, sizeof buf, "<text x=\"10\" y=\"38\" font-family=\"sans-serif\" font-size=\"13\">von Mises 0 .. %.0f MPa (gear 1)</text>\n", vmax);
  o += buf;
  return o + "</svg>\n";
}

} // namespace gearquad
