// Solving the pair with CalculiX (calculix.h) and post-processing its results: pressure along
// the contact flank with a semi-ellipse fit, von Mises under the contact and at the fillets,
// torque balance, Hertz beside them (fe_results.h).
#include "gearquad/fe_results.h"
#include "gearquad/error.h"
#include "gearquad/writers.h"
#include "gearquad/calculix.h"
#include "gearquad/hertz.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <charconv>

namespace gearquad {
namespace {

// One contact: gear 1's right-profile nodes of its tooth, pressure, fit, force, element size, Hertz.
// The model's poses put O1 at the origin and O2 at (0, a) (gear1_pose, gear2_pose).
double model_centre_distance(const Fe_model& m) { return norm(m.body[1].pose.centre - m.body[0].pose.centre); }

Contact_fe_result contact_result(const Fe_model& m, std::size_t index, const std::map<std::size_t, std::vector<double>>& contact,
                                 const std::vector<std::size_t>& id1, const Gear_maps& M1) {
  const Contact_point& cp = m.contact.contacts[index];
  const Mesh& m1 = m.body[0].mesh;
  const Tooth& t1 = m.body[0].section.tooth;
  const Tooth& t2 = m.body[1].section.tooth;
  Contact_fe_result c;
  c.tooth1 = cp.tooth1;
  c.tooth2 = cp.tooth2;
  c.world = cp.world;
  c.radius1 = cp.radius1;
  c.radius2 = cp.radius2;
  const Pair_contact* pc = nullptr;
  if (m.pair)
    for (const Pair_contact& q : m.pair->contacts)
      if (q.point.tooth1 == cp.tooth1 && q.point.tooth2 == cp.tooth2) pc = &q;
  // A model built without the pair analysis describes its contacts itself, the same way.
  const Pair_contact described = pc ? *pc : describe_contact(t1, t2, model_centre_distance(m), m.contact.rotation1, cp);
  c.curvature1 = described.curvature1;
  c.curvature2 = described.curvature2;
  c.lever1 = described.lever1;
  c.lever2 = described.lever2;
  const double Lp = t1.curve(Boundary_curve::right_profile).length();
  for (Vertex_index v : m1.vertices()) {
    const Boundary_param b = M1.boundary[v];
    if (b.curve != static_cast<int>(Boundary_curve::right_profile) || b.tooth != cp.tooth1) continue;
    Pressure_point pp;
    pp.node = id1[v.idx()];
    pp.world = {m1.point(v).x(), m1.point(v).y()};
    pp.s = (b.t - cp.t1) * Lp;
    const auto it = contact.find(pp.node);
    pp.pressure = it != contact.end() && it->second.size() >= 4 ? it->second[3] : 0.0;
    c.pressure.push_back(pp);
  }
  if (c.pressure.empty()) throw Error("no flank nodes of gear 1's tooth " + std::to_string(cp.tooth1) + " in the model");
  std::sort(c.pressure.begin(), c.pressure.end(), [](const Pressure_point& a, const Pressure_point& b) { return a.s < b.s; });
  for (const auto& p : c.pressure)
    if (p.pressure > c.p_max) { c.p_max = p.pressure; c.s_at_p_max = p.s; }
  // Trapezoid over the chords between neighbouring flank nodes (a comparison only: the force
  // comes from CalculiX's contact totals, set by the caller).
  for (std::size_t i = 1; i < c.pressure.size(); ++i)
    c.pressure_integral += 0.5 * (c.pressure[i - 1].pressure + c.pressure[i].pressure) * norm(c.pressure[i].world - c.pressure[i - 1].world);
  c.pressure_integral *= m.facewidth;
  c.normal_force = c.pressure_integral;
  if (!(c.p_max > 0)) {
    c.hertz_note = "no contact pressure on this pair";
    return c;
  }
  double s_lo = 1e300, s_hi = -1e300;
  for (const auto& p : c.pressure)
    if (p.pressure > 1e-3 * c.p_max) { s_lo = std::min(s_lo, p.s); s_hi = std::max(s_hi, p.s); }
  c.width_nodes = s_hi - s_lo;
  // Semi-ellipse p0 sqrt(1 - ((s - c)/b)^2) by least squares: p0 in closed form, (c, b) searched.
  {
    auto err = [&](double cc, double b, double& p0) {
      double num_ = 0, den = 0;
      for (const auto& p : c.pressure) {
        const double u = (p.s - cc) / b, e = u * u < 1 ? std::sqrt(1 - u * u) : 0.0;
        num_ += e * p.pressure; den += e * e;
      }
      p0 = den > 0 ? num_ / den : 0;
      double s2 = 0;
      for (const auto& p : c.pressure) {
        const double u = (p.s - cc) / b, e = u * u < 1 ? std::sqrt(1 - u * u) : 0.0;
        s2 += (p.pressure - p0 * e) * (p.pressure - p0 * e);
      }
      return s2;
    };
    double best = 1e300, bc = c.s_at_p_max, bb = std::max(1e-3, 0.5 * c.width_nodes), p0 = c.p_max;
    double dc = std::max(1e-3, 0.25 * c.width_nodes), db = 0.5 * bb;
    for (int it = 0; it < 60; ++it) {
      bool improved = false;
      for (double cc : {bc - dc, bc, bc + dc})
        for (double b : {bb - db, bb, bb + db}) {
          if (b <= 1e-6) continue;
          double q;
          const double e = err(cc, b, q);
          if (e < best) { best = e; bc = cc; bb = b; p0 = q; improved = true; }
        }
      if (!improved) { dc *= 0.5; db *= 0.5; }
    }
    c.width_fit = 2 * bb;
    c.p0_fit = p0;
    c.centre_fit = bc;
  }
  // Element size where the flank is loaded.
  {
    std::set<std::size_t> loaded;
    for (const auto& p : c.pressure) if (p.pressure > 1e-3 * c.p_max) loaded.insert(p.node);
    double sum = 0;
    int n = 0;
    for (Face_index f : m1.faces()) {
      bool touches = false;
      for (Vertex_index v : quad_vertices(m1, f)) touches = touches || loaded.count(id1[v.idx()]);
      if (!touches) continue;
      const std::array<Vec2, 4> q = quad_points(m1, f);
      double a = 0;
      for (int i = 0; i < 4; ++i) a += cross(q[i], q[(i + 1) % 4]);
      sum += std::sqrt(0.5 * std::abs(a));
      ++n;
    }
    c.avg_element_size = n ? sum / n : 0;
  }
  return c;
}

// Hertz at the contact's FE force, with its signed curvatures.
void hertz_at_fe_force(const Fe_model& m, Contact_fe_result& c) {
  if (!(c.p_max > 0)) return;
  try {
    const Elastic_material mat{m.youngs_modulus, m.poisson_ratio};
    c.hertz = hertz_line_contact(c.normal_force / m.facewidth, c.curvature1, c.curvature2, contact_modulus(mat, mat));
    c.hertz_applies = true;
  } catch (const Error& e) {
    c.hertz_note = e.what();
  }
}

// Each contact's force from CalculiX's totals per contact pair (*CONTACT PRINT CF in model.dat).
// Two contacts on one tooth pair share its total in proportion to their pressure integrals.
void contact_forces_from_dat(const Fe_model& m, const std::vector<std::string>& dat, std::vector<Contact_fe_result>& cs) {
  const std::vector<Ccx_contact_force> totals = dat_contact_forces(dat);
  const Vec2 o1 = m.body[0].pose.centre;
  for (const Model_contact_pair& p : model_contact_pairs(m)) {
    const Ccx_contact_force* t = nullptr;
    for (const auto& f : totals)
      if (f.slave == p.slave && f.master == p.master) t = &f;
    if (!t) throw Error("CalculiX's model.dat has no contact force for " + p.slave + " / " + p.master + " (*CONTACT PRINT CF)");
    double integral = 0;
    int n = 0;
    for (const auto& c : cs)
      if (c.tooth1 == p.tooth1 && c.tooth2 == p.tooth2) { integral += c.pressure_integral; ++n; }
    for (auto& c : cs) {
      if (c.tooth1 != p.tooth1 || c.tooth2 != p.tooth2) continue;
      const double w = integral > 0 ? c.pressure_integral / integral : 1.0 / n;
      c.force = w * Vec2{t->force[0], t->force[1]};
      c.normal_force = norm(c.force);
      c.moment_O1 = w * (t->moment[2] - cross(o1, Vec2{t->force[0], t->force[1]}));
      c.width_area = w * t->area / m.facewidth;
    }
  }
}
} // namespace

std::size_t primary_contact(const Fe_model& m) {
  for (std::size_t i = 0; i < m.contact.contacts.size(); ++i)
    if (m.contact.contacts[i].tooth1 == 0) return i;
  return 0;
}

Hertz_result hertz_line_contact(const Fe_model& m) {
  if (m.contact.contacts.empty()) throw Error("the model has no contact point: Hertz needs one");
  const Contact_point& cp = m.contact.contacts[primary_contact(m)];
  Hertz_result h;
  const Tooth& t1 = m.body[0].section.tooth;
  const Tooth& t2 = m.body[1].section.tooth;
  // Signed curvatures (convex > 0, concave < 0): a convex-concave contact is not convex-convex.
  const Pair_contact pc = describe_contact(t1, t2, model_centre_distance(m), m.contact.rotation1, cp);
  const double k1 = pc.curvature1, k2 = pc.curvature2, lever = pc.lever1;
  h.radius1 = signed_curvature_radius(k1);
  h.radius2 = signed_curvature_radius(k2);
  h.normal_load = m.force_load ? norm(m.force) : m.torque / lever;
  h.load_per_length = h.normal_load / m.facewidth;
  const Elastic_material mat{m.youngs_modulus, m.poisson_ratio};
  const Hertz_line hl = hertz_line_contact(h.load_per_length, k1, k2, contact_modulus(mat, mat));
  h.effective_radius = hl.effective_radius;
  h.e_star = hl.e_star;
  h.half_width = hl.half_width;
  h.p_max = hl.p_max;
  return h;
}

Fe_results solve_with_calculix(const Fe_model& m, const std::string& dir, const Ccx_options& ccx) {
  require_ccx(ccx);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create '" + dir + "': " + ec.message());
  write_file_atomic(dir + "/model.inp", write_inp(m, Dialect::calculix));
  for (const char* ext : {".frd", ".dat", ".sta", ".cvg"}) std::filesystem::remove(dir + "/model" + ext, ec);
  return read_calculix_results(m, dir, run_ccx(dir, "model", ccx));
}

Fe_results read_calculix_results(const Fe_model& m, const std::string& dir, const std::string& log) {
  std::vector<std::string> frd;
  try {
    frd = read_lines(dir + "/model.frd");
  } catch (const Error&) {
    throw Error("CalculiX wrote no results file " + dir + "/model.frd");
  }
  Fe_results r;
  r.ccx_log = log;
  r.hertz = hertz_line_contact(m);
  const Model_numbering num = model_numbering(m, Dialect::calculix);
  const auto contact = frd_block(frd, "CONTACT");
  const auto stress = frd_block(frd, "STRESS");
  const auto forces = frd_block(frd, "FORC");
  const auto id = model_node_ids(m, Dialect::calculix);
  const Mesh& m1 = m.body[0].mesh;
  const Gear_maps M1 = gear_maps(m1, "the results of gear 1");
  r.primary = primary_contact(m);
  for (std::size_t i = 0; i < m.contact.contacts.size(); ++i) r.contacts.push_back(contact_result(m, i, contact, id[0], M1));
  const std::vector<std::string> dat = read_lines(dir + "/model.dat");
  contact_forces_from_dat(m, dat, r.contacts);
  for (auto& c : r.contacts) hertz_at_fe_force(m, c);
  {
    double pm = 0;
    for (const auto& c : r.contacts) pm = std::max(pm, c.p_max);
    if (!(pm > 0)) throw Error("CalculiX reports no contact pressure on gear 1's flanks: the contact did not close");
  }
  // Shares and the force balance.
  {
    Force_balance& fb = r.force_balance;
    double lever_share = 0;
    for (const auto& c : r.contacts) fb.normal_load_total += c.normal_force;
    for (auto& c : r.contacts) {
      c.share = fb.normal_load_total > 0 ? c.normal_force / fb.normal_load_total : 0.0;
      lever_share += c.share * c.lever1;
    }
    if (m.force_load) {
      fb.applied = norm(m.force);
      fb.from_contacts = fb.normal_load_total;
      fb.normal_load_expected = fb.applied;
    } else {
      fb.applied = m.torque;
      for (const auto& c : r.contacts) fb.from_contacts += c.normal_force * c.lever1;
      fb.normal_load_expected = lever_share > 0 ? m.torque / lever_share : 0.0;
      for (const auto& c : r.contacts) fb.moment_O1 += c.moment_O1;
      fb.moment_relative_error = std::abs(fb.moment_O1) / m.torque - 1.0;
    }
    fb.relative_error = fb.applied > 0 ? fb.from_contacts / fb.applied - 1.0 : 0.0;
    fb.ok = std::abs(fb.relative_error) <= fb.tolerance;
  }
  {
    const Contact_fe_result& c = r.contacts[r.primary];
    r.pressure = c.pressure;
    r.p_max = c.p_max;
    r.s_at_p_max = c.s_at_p_max;
    r.width_nodes = c.width_nodes;
    r.width_fit = c.width_fit;
    r.p0_fit = c.p0_fit;
    r.centre_fit = c.centre_fit;
    r.avg_element_size_contact = c.avg_element_size;
  }
  const Contact_point& cp = m.contact.contacts[r.primary];
  // Both gears' nodal fields; von Mises at gear 1's nodes.
  const auto disp = frd_block(frd, "DISP");
  for (int b = 0; b < 2; ++b) {
    const Mesh& mb = m.body[b].mesh;
    Body_fields& F = r.fields[b];
    const std::size_t n = mb.number_of_vertices() + mb.number_of_removed_vertices();
    F.displacement.assign(n, {0.0, 0.0});
    F.stress.assign(n, {0, 0, 0, 0, 0, 0});
    F.von_mises.assign(n, 0.0);
    F.max_principal.assign(n, 0.0);
    F.contact_pressure.assign(n, 0.0);
    for (Vertex_index v : mb.vertices()) {
      const std::size_t node = id[b][v.idx()];
      if (const auto it = disp.find(node); it != disp.end() && it->second.size() >= 2) F.displacement[v.idx()] = {it->second[0], it->second[1]};
      const auto it = stress.find(node);
      if (it == stress.end() || it->second.size() < 4) continue;
      const auto& s = it->second;
      for (std::size_t k = 0; k < 6 && k < s.size(); ++k) F.stress[v.idx()][k] = s[k];
      const double yz = s.size() > 4 ? s[4] : 0.0, zx = s.size() > 5 ? s[5] : 0.0;
      F.von_mises[v.idx()] = std::sqrt(0.5 * ((s[0] - s[1]) * (s[0] - s[1]) + (s[1] - s[2]) * (s[1] - s[2]) + (s[2] - s[0]) * (s[2] - s[0])) +
                                       3 * (s[3] * s[3] + yz * yz + zx * zx));
      // Plane strain: the in-plane principal stresses and szz (yz, zx vanish).
      const double c = 0.5 * (s[0] + s[1]), rr = std::hypot(0.5 * (s[0] - s[1]), s[3]);
      F.max_principal[v.idx()] = std::max(c + rr, s[2]);
    }
  }
  r.von_mises_nodes1 = r.fields[0].von_mises;
  // Both fillets of every tooth in contact, from the tagged fillet curves' nodes.
  for (int b = 0; b < 2; ++b) {
    const Mesh& mb = m.body[b].mesh;
    const Gear_maps Mb = gear_maps(mb, "the fillet stresses");
    std::set<int> teeth;
    for (const auto& c : m.contact.contacts) teeth.insert(b == 0 ? c.tooth1 : c.tooth2);
    for (int tooth : teeth)
      for (Boundary_curve curve : {Boundary_curve::right_fillet, Boundary_curve::left_fillet}) {
        Fillet_stress fs;
        fs.gear = b + 1;
        fs.tooth = tooth;
        fs.curve = curve;
        bool first = true;
        for (Vertex_index v : mb.vertices()) {
          const Boundary_param bp = Mb.boundary[v];
          if (bp.curve != static_cast<int>(curve) || bp.tooth != tooth) continue;
          const Vec2 p{mb.point(v).x(), mb.point(v).y()};
          const double sp = r.fields[b].max_principal[v.idx()], vm = r.fields[b].von_mises[v.idx()];
          if (first || sp > fs.max_principal) { fs.max_principal = sp; fs.max_principal_at = p; }
          if (first || vm > fs.von_mises) { fs.von_mises = vm; fs.von_mises_at = p; }
          first = false;
          ++fs.nodes;
        }
        if (fs.nodes) r.fillets.push_back(fs);
      }
  }
  // Contact pressure: gear 1's flank nodes (CalculiX's slave side); gear 2's flank nodes take
  // gear 1's pressure at the nearest point of that contact's flank polyline.
  {
    const Mesh& m2 = m.body[1].mesh;
    const Gear_maps M2 = gear_maps(m2, "the results of gear 2");
    for (const Contact_fe_result& c : r.contacts) {
      for (const auto& p : c.pressure)
        for (Vertex_index v : m1.vertices())
          if (id[0][v.idx()] == p.node) { r.fields[0].contact_pressure[v.idx()] = p.pressure; break; }
      for (Vertex_index v : m2.vertices()) {
        const Boundary_param b = M2.boundary[v];
        if (b.curve != static_cast<int>(Boundary_curve::right_profile) || b.tooth != c.tooth2) continue;
        const Vec2 q{m2.point(v).x(), m2.point(v).y()};
        double best = 1e300, value = 0;
        for (std::size_t i = 1; i < c.pressure.size(); ++i) {
          const Vec2 a = c.pressure[i - 1].world, d = c.pressure[i].world - a;
          const double L2 = dot(d, d), u = L2 > 0 ? std::clamp(dot(q - a, d) / L2, 0.0, 1.0) : 0.0;
          const double dist = norm(q - (a + u * d));
          if (dist < best && dist < std::sqrt(L2) + 2 * m.options.overlap) {
            best = dist;
            value = (1 - u) * c.pressure[i - 1].pressure + u * c.pressure[i].pressure;
          }
        }
        r.fields[1].contact_pressure[v.idx()] = value;
      }
    }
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
    const auto refs = dat_block(dat, "displacements (vx,vy,vz) for set REFS");
    const auto it = refs.find(num.rot1);
    if (it != refs.end()) r.rotation1 = it->second.at(0);
  }
  return r;
}

} // namespace gearquad

namespace gearquad {

std::string results_vtu(const Fe_model& m, const Fe_results& r, int body) {
  if (body < 0 || body > 1) throw Error("results_vtu: body must be 0 or 1");
  const Mesh& mesh = m.body[body].mesh;
  const Body_fields& F = r.fields[body];
  const std::size_t nv = mesh.number_of_vertices() + mesh.number_of_removed_vertices();
  if (F.von_mises.size() != nv) throw Error("results_vtu: no results for " + m.body[body].name);
  const Gear_maps M = gear_maps(mesh, "results_vtu");
  std::vector<std::size_t> index(nv, 0);
  std::size_t k = 0;
  for (Vertex_index v : mesh.vertices()) index[v.idx()] = k++;
  std::string o;
  o.reserve(200 * nv);
  char b[160];
  auto num = [&](double x) {
    const auto res = std::to_chars(b, b + sizeof b, x);
    o.append(b, res.ptr);
  };
  o += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  o += "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" + std::to_string(mesh.number_of_vertices()) + "\" NumberOfCells=\"" +
       std::to_string(mesh.number_of_faces()) + "\">\n";
  o += "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (Vertex_index v : mesh.vertices()) { num(mesh.point(v).x()); o += ' '; num(mesh.point(v).y()); o += " 0\n"; }
  o += "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (Face_index f : mesh.faces()) {
    for (Vertex_index v : quad_vertices(mesh, f)) o += std::to_string(index[v.idx()]) + ' ';
    o += '\n';
  }
  o += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 1; i <= mesh.number_of_faces(); ++i) o += std::to_string(4 * i) + '\n';
  o += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < mesh.number_of_faces(); ++i) o += "9\n";
  o += "</DataArray>\n</Cells>\n<PointData Scalars=\"von_mises\" Vectors=\"displacement\">\n";
  o += "<DataArray type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (Vertex_index v : mesh.vertices()) { num(F.displacement[v.idx()][0]); o += ' '; num(F.displacement[v.idx()][1]); o += " 0\n"; }
  o += "</DataArray>\n<DataArray type=\"Float64\" Name=\"stress\" NumberOfComponents=\"6\" "
       "ComponentName0=\"xx\" ComponentName1=\"yy\" ComponentName2=\"zz\" ComponentName3=\"xy\" ComponentName4=\"yz\" ComponentName5=\"zx\" format=\"ascii\">\n";
  for (Vertex_index v : mesh.vertices()) {
    for (int c = 0; c < 6; ++c) { num(F.stress[v.idx()][c]); o += c < 5 ? ' ' : '\n'; }
  }
  auto scalar_points = [&](const char* name, const std::vector<double>& x) {
    o += std::string("</DataArray>\n<DataArray type=\"Float64\" Name=\"") + name + "\" format=\"ascii\">\n";
    for (Vertex_index v : mesh.vertices()) { num(x[v.idx()]); o += '\n'; }
  };
  scalar_points("von_mises", F.von_mises);
  scalar_points("max_principal", F.max_principal);
  scalar_points("contact_pressure", F.contact_pressure);
  o += "</DataArray>\n</PointData>\n<CellData Scalars=\"von_mises\">\n";
  auto scalar_cells = [&](const char* name, const std::vector<double>& x) {
    o += std::string("<DataArray type=\"Float64\" Name=\"") + name + "\" format=\"ascii\">\n";
    for (Face_index f : mesh.faces()) {
      double s = 0;
      for (Vertex_index v : quad_vertices(mesh, f)) s += 0.25 * x[v.idx()];
      num(s);
      o += '\n';
    }
    o += "</DataArray>\n";
  };
  scalar_cells("von_mises", F.von_mises);
  scalar_cells("max_principal", F.max_principal);
  o += "<DataArray type=\"Int32\" Name=\"tooth\" format=\"ascii\">\n";
  for (Face_index f : mesh.faces()) o += std::to_string(M.tooth[f]) + '\n';
  o += "</DataArray>\n<DataArray type=\"Int32\" Name=\"level\" format=\"ascii\">\n";
  for (Face_index f : mesh.faces()) o += std::to_string(M.level[f]) + '\n';
  o += "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return o;
}

} // namespace gearquad
