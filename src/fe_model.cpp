#include "gearquad/fe_model.h"
#include "gearquad/error.h"
#include "gearquad/hertz.h"
#include "gearquad/mesh_checks.h"
#include "detail/side_work.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

namespace gearquad {
namespace {


std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}
std::string tooth_name(int k) { return k < 0 ? "TM" + std::to_string(-k) : "T" + std::to_string(k); }
std::string real(double v) { // every real with a decimal point (CalculiX reads "100" as no data)
  char b[40];
  std::snprintf(b, sizeof b, "%.12g", v);
  std::string s = b;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".";
  return s;
}
// Coordinates and coefficients as precisely as fits in 20 characters: CalculiX reads at most 20
// characters of a number, so "-7.39519908272701e-05" (21) became -7.395 and folded elements.
// std::to_chars with a precision is printf's "%.*g", digit for digit (both exact), at a fraction
// of glibc's cost. Appended to o: no temporary string per number (write_inp's node lines).
void put_real20(std::string& o, double v) {
  char b[40];
  for (int digits = 15;; --digits) {
    const auto r = std::to_chars(b, b + sizeof b, v, std::chars_format::general, digits);
    std::size_t n = static_cast<std::size_t>(r.ptr - b);
    if (std::find_first_of(b, r.ptr, ".eEn", ".eEn" + 4) == r.ptr) b[n++] = '.';
    if (n <= 20 || digits <= 6) { o.append(b, n); return; }
  }
}
std::string real20(double v) {
  std::string s;
  put_real20(s, v);
  return s;
}
// std::to_string(n) appended to o (the same digits).
void put_id(std::string& o, std::size_t n) {
  char b[24];
  const auto r = std::to_chars(b, b + sizeof b, n);
  o.append(b, static_cast<std::size_t>(r.ptr - b));
}

// Lists of ids, eight per line, as both readers accept.
void id_lines(std::string& o, const std::vector<std::size_t>& ids) {
  for (std::size_t i = 0; i < ids.size(); ++i) {
    put_id(o, ids[i]);
    if ((i + 1) % 8 == 0 || i + 1 == ids.size()) o += '\n'; else o.append(", ", 2);
  }
}

bool is_rim(int c) {
  return c == static_cast<int>(Boundary_curve::bottom_rim) || c == static_cast<int>(Boundary_curve::left_rim_side) ||
         c == static_cast<int>(Boundary_curve::right_rim_side);
}

// The fewest section teeth that hold tooth k (indices -floor((N-1)/2) .. ceil((N-1)/2)), at most z.
int section_teeth_holding(const Section& s, int k) { return std::min(s.tooth.teeth, k > 0 ? 2 * k : 2 * -k + 1); }

std::string held_teeth(const Section& s) {
  if (s.full_gear) return "the whole gear";
  const std::string n = std::to_string(s.size()) + (s.size() == 1 ? " tooth" : " teeth");
  return s.size() == 1 ? n + " (tooth 0)" : n + " (teeth " + std::to_string(s.indices.front()) + " to " + std::to_string(s.indices.back()) + ")";
}

// The pair in the sections' own indices, or nullopt when a section does not hold its tooth.
std::optional<Contact_point> in_sections(const Section& s1, const Section& s2, Contact_point p) {
  const auto k1 = s1.index_of(p.tooth1), k2 = s2.index_of(p.tooth2);
  if (!k1 || !k2) return std::nullopt;
  p.tooth1 = *k1;
  p.tooth2 = *k2;
  return p;
}

bool same_pair(const Contact_point& a, const Contact_point& b) { return a.tooth1 == b.tooth1 && a.tooth2 == b.tooth2; }

} // namespace

double flank_gap(const Tooth& g1, const Tooth& g2, double a, const Contact_result& c, const Contact_point& p) {
  const Vec2 O2{0.0, a};
  // Gear 2's flank point at the same radius about O2 (t2), where gear 2 stands at this position.
  const Vec2 w2 = to_world(gear2_pose(g2, a, c), rotate(g2.curve(Boundary_curve::right_profile).point(p.t2), -p.tooth2 * 2 * pi / g2.teeth));
  double ang = std::atan2(w2.y - O2.y, w2.x - O2.x) - std::atan2(p.world.y - O2.y, p.world.x - O2.x);
  while (ang > pi) ang -= 2 * pi;
  while (ang <= -pi) ang += 2 * pi;
  const Vec2 n = rotate(g1.curve(Boundary_curve::right_profile).left_normal(p.t1), c.rotation1 - p.tooth1 * 2 * pi / g1.teeth);
  // The binding pair sets gear 2's rotation (the largest lag); an open pair's flank stands ahead of
  // gear 1's point about O2 by ang > 0, the turn gear 2 would need to close it.
  return std::max(0.0, ang) * std::abs(cross(p.world - O2, n));
}

Contact_result contacts_in_sections(const Section& s1, const Section& s2, const Contact_result& touching) {
  Contact_result r = touching;
  for (Contact_point& p : r.contacts) {
    if (const std::optional<Contact_point> q = in_sections(s1, s2, p)) {
      p = *q;
      continue;
    }
    const bool gear1_misses = !s1.index_of(p.tooth1);
    const Section& s = gear1_misses ? s1 : s2;
    const int k = gear1_misses ? p.tooth1 : p.tooth2;
    const int need = std::max(section_teeth_holding(s1, p.tooth1), section_teeth_holding(s2, p.tooth2));
    throw Error("at this position gear 1's tooth " + std::to_string(p.tooth1) + " touches gear 2's tooth " + std::to_string(p.tooth2) +
                " (tooth 0 is the tooth on the +y axis; the contact analysis' pairs carry the load), but gear " +
                (gear1_misses ? "1" : "2") + "'s section of " + held_teeth(s) + " does not hold tooth " + std::to_string(k) +
                ": give [section] teeth = " + std::to_string(need) + " or more");
  }
  return r;
}

std::vector<Pair_contact> open_flank_contacts(const Section& s1, const Section& s2, double a, const Contact_result& touching,
                                              double max_gap) {
  std::vector<Pair_contact> out;
  if (!(max_gap > 0.0) || touching.contacts.empty()) return out;
  const Tooth& g1 = s1.tooth;
  const Tooth& g2 = s2.tooth;
  // Every flank pair that meshes at this rotation (tolerance of a whole turn): the binding one
  // sets gear 2's rotation, the same as the touching analysis.
  const Contact_result all = tooth_contact_analysis(g1, g2, a, touching.rotation1, 2 * pi);
  for (const Contact_point& raw : all.contacts) {
    const std::optional<Contact_point> cp = in_sections(s1, s2, raw);
    if (!cp) continue;
    bool known = false;
    for (const Contact_point& t : touching.contacts) known = known || same_pair(t, *cp);
    if (known) continue;
    const double gap = flank_gap(g1, g2, a, touching, *cp);
    if (!(gap <= max_gap)) continue;
    out.push_back(describe_contact(g1, g2, a, touching.rotation1, *cp));
  }
  std::sort(out.begin(), out.end(), [](const Pair_contact& x, const Pair_contact& y) { return x.point.tooth1 < y.point.tooth1; });
  return out;
}

namespace {

// The phases of make_pair_model.

void check_pair_data(const Pair_data& data, const Model_options& o, const Contact_result& contact) {
  if (!(data.centre_distance > 0.0) || !std::isfinite(data.centre_distance))
    throw Error("the pair's centre distance must be positive (mm)");
  if (!(data.torque > 0.0) || !std::isfinite(data.torque)) throw Error("the pair's torque must be positive (N m on gear 1)");
  if (!(data.youngs_modulus > 0.0) || !std::isfinite(data.youngs_modulus) ||
      !(data.poisson_ratio > -1.0 && data.poisson_ratio < 0.5))
    throw Error("the Young's modulus and Poisson's ratio must describe an elastic solid");
  if (!(data.facewidth > 0.0) || !std::isfinite(data.facewidth)) throw Error("the facewidth must be positive (mm)");
  if (!(o.penalty > 0.0) || !std::isfinite(o.penalty)) throw Error("the contact penalty stiffness must be positive");
  if (!(o.overlap >= 0.0) || !std::isfinite(o.overlap)) throw Error("the initial overlap must be zero or positive");
  if (!(o.friction >= 0.0 && o.friction <= 10.0)) throw Error("the friction coefficient must be within 0..10");
  if (contact.contacts.empty()) throw Error("the tooth contact analysis found no contact at this position");
}

void check_model_mesh(const Pair_gear& g, const std::string& which) {
  (void)gear_maps(g.mesh, "make_pair_model (" + which + ")");
  const Validity v = check_mesh(g.mesh);
  if (v.inverted > 0 || !v.conformal)
    throw Error("the mesh of " + which + " is invalid (" + std::to_string(v.inverted) + " inverted elements" +
                (v.conformal ? "" : ", not conformal") + "): " + v.problem + "; fix the mesh before modelling");
  // The floor `gearquad mesh` holds at exit 0 holds for the model's meshes too: an element
  // with almost no area is no element to solve on.
  const Shape_floor shape = check_shape_floor(g.mesh);
  if (shape.below)
    throw Error("the mesh of " + which + ": " + shape.problem +
                "; try another mesh.nseg, leave out mesh.counts_per_nseg, or a coarser contact refinement");
}

// Every tooth pair of the deck (the touching ones and, unless the caller found them already as
// the Job overload does for the refinement, the open ones) in tooth order, with its unloaded gap; returns
// the binding pair (the smallest gap), which sets the overlap turn.
std::size_t contacts_with_gaps(Fe_model& m, const Section& s1, const Section& s2, double a, const Model_options& o,
                               bool open_included) {
  if (!open_included)
    for (const Pair_contact& pc : open_flank_contacts(s1, s2, a, m.contact, o.open_contact_gap))
      m.contact.contacts.push_back(pc.point);
  std::stable_sort(m.contact.contacts.begin(), m.contact.contacts.end(),
                   [](const Contact_point& x, const Contact_point& y) { return x.tooth1 < y.tooth1; });
  std::size_t binding = 0;
  for (const Contact_point& p : m.contact.contacts) {
    m.contact_gap.push_back(flank_gap(s1.tooth, s2.tooth, a, m.contact, p));
    if (m.contact_gap.back() < m.contact_gap[binding]) binding = m.contact_gap.size() - 1;
  }
  return binding;
}

} // namespace

Fe_model make_pair_model(Pair_gear gear1, Pair_gear gear2, const Contact_result& contact, const Pair_data& data,
                         const Model_options& o) {
  check_pair_data(data, o, contact);
  check_model_mesh(gear1, "gear 1");
  check_model_mesh(gear2, "gear 2");
  Fe_model m;
  m.options = o;
  m.youngs_modulus = data.youngs_modulus;
  m.poisson_ratio = data.poisson_ratio;
  m.facewidth = data.facewidth;
  m.torque = data.torque;
  m.contact = contacts_in_sections(gear1.section, gear2.section, contact);
  const std::size_t binding = contacts_with_gaps(m, gear1.section, gear2.section, data.centre_distance, o, data.open_contacts_included);
  // Turn gear 2 into gear 1 by the overlap: the lever is the binding contact normal's distance from O2.
  const Tooth& t2 = gear2.section.tooth;
  const double lever2 =
      describe_contact(gear1.section.tooth, t2, data.centre_distance, m.contact.rotation1, m.contact.contacts[binding]).lever2;
  m.overlap_angle = o.overlap / lever2;
  std::array<Gear_pose, 2> pose{gear1_pose(m.contact), gear2_pose(t2, data.centre_distance, m.contact)};
  pose[1].angle -= m.overlap_angle;
  std::array<Pair_gear*, 2> gears{&gear1, &gear2};
  for (int g = 0; g < 2; ++g) { // the sections move into the model: t2 is not used below
    Model_body& b = m.body[g];
    b.name = "G" + std::to_string(g + 1);
    b.section = std::move(gears[g]->section);
    b.mesh = std::move(gears[g]->mesh);
    b.pose = pose[g];
    b.rotation_free = g == 0;
    for (Vertex_index v : b.mesh.vertices()) {
      const Vec2 w = to_world(b.pose, {b.mesh.point(v).x(), b.mesh.point(v).y()});
      b.mesh.point(v) = Point_3(w.x, w.y, 0.0);
    }
  }
  return m;
}

Model_numbering model_numbering(const Fe_model& m, Dialect d) {
  Model_numbering n;
  n.node_offset = {0, m.body[0].mesh.number_of_vertices()};
  n.element_offset = {0, m.body[0].mesh.number_of_faces()};
  const std::size_t nn = m.body[0].mesh.number_of_vertices() + m.body[1].mesh.number_of_vertices();
  if (d == Dialect::calculix) { n.ref1 = nn + 1; n.rot1 = nn + 2; n.ref2 = nn + 3; n.rot2 = nn + 4; }
  else { n.ref1 = nn + 1; n.ref2 = nn + 2; } // Abaqus: the reference nodes carry the rotations
  return n;
}

std::array<std::vector<std::size_t>, 2> model_node_ids(const Fe_model& m, Dialect d) {
  const Model_numbering num = model_numbering(m, d);
  std::array<std::vector<std::size_t>, 2> id;
  for (int b = 0; b < 2; ++b) {
    const Mesh& mesh = m.body[b].mesh;
    id[b].assign(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), 0);
    std::size_t k = num.node_offset[b];
    for (Vertex_index v : mesh.vertices()) id[b][v.idx()] = ++k;
  }
  return id;
}

std::vector<Model_contact_pair> model_contact_pairs(const Fe_model& m) {
  std::vector<Model_contact_pair> out;
  for (const Contact_point& cp : m.contact.contacts) {
    bool seen = false;
    for (const auto& p : out) seen = seen || (p.tooth1 == cp.tooth1 && p.tooth2 == cp.tooth2);
    if (!seen)
      out.push_back({cp.tooth1, cp.tooth2, m.body[0].name + "_" + tooth_name(cp.tooth1) + "_CONTACT",
                     m.body[1].name + "_" + tooth_name(cp.tooth2) + "_CONTACT"});
  }
  return out;
}

std::string write_inp(const Fe_model& m, Dialect d) {
  const bool ccx = d == Dialect::calculix;
  const Model_numbering num = model_numbering(m, d);
  std::string o;
  // About 50 bytes a node and 40 an element: grown once or twice instead of a dozen times.
  o.reserve(4096 + 50 * (m.body[0].mesh.number_of_vertices() + m.body[1].mesh.number_of_vertices()) +
            40 * (m.body[0].mesh.number_of_faces() + m.body[1].mesh.number_of_faces()));
  o += "*HEADING\n";
  o += "gearquad: spur gear pair, plane strain CPE4, units mm N MPa; " + std::string(ccx ? "CalculiX" : "Abaqus") +
       " dialect; method " + m.options.method + "; contact LINEAR penalty " + real(m.options.penalty) + " MPa/mm\n";
  // Nodes and their numbers.
  const auto node_id = model_node_ids(m, d);
  o += "*NODE, NSET=NALL\n";
  // Each body's node lines, and its element block with the element numbers, depend on that body
  // alone: gear 2's are formatted on a second thread while gear 1's are (about half of the deck's
  // work), then put in their places; the same bytes as one after the other.
  std::array<std::vector<std::size_t>, 2> elem_id;
  auto node_lines = [&](int b, std::string& out) {
    const Mesh& mesh = m.body[b].mesh;
    for (Vertex_index v : mesh.vertices()) {
      put_id(out, node_id[b][v.idx()]);
      out.append(", ", 2);
      put_real20(out, mesh.point(v).x());
      out.append(", ", 2);
      put_real20(out, mesh.point(v).y());
      out += '\n';
    }
  };
  auto element_block = [&](int b, std::string& out) {
    const Mesh& mesh = m.body[b].mesh;
    out += "*ELEMENT, TYPE=CPE4, ELSET=" + m.body[b].name + "\n";
    elem_id[b].assign(mesh.number_of_faces() + mesh.number_of_removed_faces(), 0);
    std::size_t k = num.element_offset[b];
    for (Face_index f : mesh.faces()) {
      elem_id[b][f.idx()] = ++k;
      put_id(out, k);
      for (Vertex_index v : quad_vertices(mesh, f)) { out.append(", ", 2); put_id(out, node_id[b][v.idx()]); }
      out += '\n';
    }
  };
  std::string nodes2, elements1, elements2;
  {
    const Mesh& m2 = m.body[1].mesh;
    nodes2.reserve(50 * m2.number_of_vertices());
    elements2.reserve(40 * m2.number_of_faces());
    elements1.reserve(40 * m.body[0].mesh.number_of_faces());
    std::optional<detail::Side_work> second;
    if (m2.number_of_vertices() >= 1000 && detail::Side_work::parallel())
      second.emplace(Stage_progress{}, [&](const Stage_progress&) {
        node_lines(1, nodes2);
        element_block(1, elements2);
      });
    node_lines(0, o);
    element_block(0, elements1);
    if (second) second->join(); // its error after this thread's, as one after the other
    else { node_lines(1, nodes2); element_block(1, elements2); }
  }
  o += nodes2;
  const Vec2 c1 = m.body[0].pose.centre, c2 = m.body[1].pose.centre;
  auto ref_line = [&](std::size_t id, Vec2 c) {
    o += std::to_string(id) + ", " + real20(c.x) + ", " + real20(c.y) + "\n";
  };
  ref_line(num.ref1, c1);
  if (ccx) ref_line(num.rot1, c1);
  ref_line(num.ref2, c2);
  if (ccx) ref_line(num.rot2, c2);
  // Elements.
  o += elements1;
  o += elements2;
  // Sets: per tooth, per boundary curve (and per tooth and curve), rims, contact surfaces.
  for (int b = 0; b < 2; ++b) {
    const Model_body& B = m.body[b];
    const Mesh& mesh = B.mesh;
    const Gear_maps M = gear_maps(mesh, "write_inp");
    const std::string& G = B.name;
    std::map<int, std::vector<std::size_t>> by_tooth;
    for (Face_index f : mesh.faces()) by_tooth[M.tooth[f]].push_back(elem_id[b][f.idx()]);
    for (auto& kv : by_tooth) {
      o += "*ELSET, ELSET=" + G + "_" + tooth_name(kv.first) + "\n";
      id_lines(o, kv.second);
    }
    std::map<std::string, std::set<std::size_t>> nsets;
    std::vector<std::pair<std::size_t, int>> contact_faces;
    std::map<int, std::vector<std::pair<std::size_t, int>>> contact_faces_by_tooth;
    for (Edge_index e : mesh.edges()) {
      if (!mesh.is_border(e)) continue;
      const Boundary_tag tag = M.curve[e];
      if (tag.curve < 0) continue;
      const std::string cname = upper(to_string(static_cast<Boundary_curve>(tag.curve)));
      // The edge's sets looked up once for both its nodes (std::map's references stay valid).
      std::set<std::size_t>& by_curve = nsets[G + "_" + cname];
      std::set<std::size_t>& by_tooth_curve = nsets[G + "_" + tooth_name(tag.tooth) + "_" + cname];
      std::set<std::size_t>* rim = is_rim(tag.curve) ? &nsets[G + "_RIM"] : nullptr;
      for (int s = 0; s < 2; ++s) {
        const std::size_t id = node_id[b][mesh.vertex(e, s).idx()];
        by_curve.insert(id);
        by_tooth_curve.insert(id);
        if (rim) rim->insert(id);
      }
      // Contact only on the flanks of the model's contacts (touching, or open within open_contact_gap).
      bool in_contact = false;
      for (const auto& cp : m.contact.contacts) in_contact = in_contact || tag.tooth == (b == 0 ? cp.tooth1 : cp.tooth2);
      if (tag.curve == static_cast<int>(Boundary_curve::right_profile) && in_contact) {
        // The element face on this edge: Sk joins element nodes k and k+1. The nodes are written
        // from target(halfedge(f)) on, so halfedge(f) itself is the edge from node 4 to node 1.
        auto h = mesh.halfedge(e, 0);
        if (mesh.is_border(h)) h = mesh.opposite(h);
        const Face_index f = mesh.face(h);
        int k = 0;
        for (auto g : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
          if (g == h) break;
          ++k;
        }
        contact_faces.push_back({elem_id[b][f.idx()], (k + 3) % 4 + 1});
        contact_faces_by_tooth[tag.tooth].push_back(contact_faces.back());
      }
    }
    for (auto& kv : nsets) {
      o += "*NSET, NSET=" + kv.first + "\n";
      id_lines(o, std::vector<std::size_t>(kv.second.begin(), kv.second.end()));
    }
    if (contact_faces.empty()) throw Error("gear " + std::to_string(b + 1) + " has no right-profile edges for contact");
    o += "*SURFACE, NAME=" + G + "_CONTACT, TYPE=ELEMENT\n";
    for (auto& cf : contact_faces) { put_id(o, cf.first); o.append(", S", 3); put_id(o, static_cast<std::size_t>(cf.second)); o += '\n'; }
    // Per tooth: each tooth pair is its own contact pair (below).
    for (auto& kv : contact_faces_by_tooth) {
      o += "*SURFACE, NAME=" + G + "_" + tooth_name(kv.first) + "_CONTACT, TYPE=ELEMENT\n";
      for (auto& cf : kv.second) { put_id(o, cf.first); o.append(", S", 3); put_id(o, static_cast<std::size_t>(cf.second)); o += '\n'; }
    }
  }
  o += "*NSET, NSET=REF1\n" + std::to_string(num.ref1) + "\n*NSET, NSET=REF2\n" + std::to_string(num.ref2) + "\n";
  if (ccx) {
    o += "*NSET, NSET=ROT1\n" + std::to_string(num.rot1) + "\n*NSET, NSET=ROT2\n" + std::to_string(num.rot2) + "\n";
    o += "*NSET, NSET=REFS\n" + std::to_string(num.ref1) + ", " + std::to_string(num.rot1) + ", " +
         std::to_string(num.ref2) + ", " + std::to_string(num.rot2) + "\n";
  }
  o += "*MATERIAL, NAME=STEEL\n*ELASTIC\n" + real(m.youngs_modulus) + ", " + real(m.poisson_ratio) + "\n";
  for (int b = 0; b < 2; ++b)
    o += "*SOLID SECTION, ELSET=" + m.body[b].name + ", MATERIAL=STEEL\n" + real(m.facewidth) + "\n";
  // Rigid rims.
  if (ccx) {
    o += "** rims tied to (REF, ROT): u - u_REF + (y - yc) ROT = 0, v - v_REF - (x - xc) ROT = 0\n*EQUATION\n";
    for (int b = 0; b < 2; ++b) {
      const Mesh& mesh = m.body[b].mesh;
      const Gear_maps M = gear_maps(mesh, "write_inp");
      const Vec2 c = m.body[b].pose.centre;
      const std::size_t ref = b == 0 ? num.ref1 : num.ref2, rot = b == 0 ? num.rot1 : num.rot2;
      std::set<std::size_t> done;
      for (Edge_index e : mesh.edges()) {
        if (!mesh.is_border(e) || !is_rim(M.curve[e].curve)) continue;
        for (int s = 0; s < 2; ++s) {
          const Vertex_index v = mesh.vertex(e, s);
          const std::size_t id = node_id[b][v.idx()];
          if (!done.insert(id).second) continue;
          const double dx = mesh.point(v).x() - c.x, dy = mesh.point(v).y() - c.y;
          for (int dof = 1; dof <= 2; ++dof) {
            o += dof == 1 ? "3\n" : "\n3\n";
            put_id(o, id);
            o += dof == 1 ? ", 1, 1., " : ", 2, 1., ";
            put_id(o, ref);
            o += dof == 1 ? ", 1, -1., " : ", 2, -1., ";
            put_id(o, rot);
            o += ", 1, ";
            put_real20(o, dof == 1 ? dy : -dx);
          }
          o += '\n';
        }
      }
    }
  } else {
    o += "*RIGID BODY, REF NODE=" + std::to_string(num.ref1) + ", TIE NSET=G1_RIM\n";
    o += "*RIGID BODY, REF NODE=" + std::to_string(num.ref2) + ", TIE NSET=G2_RIM\n";
  }
  // Contact.
  o += "*SURFACE INTERACTION, NAME=SI1\n";
  if (!ccx) o += real(m.facewidth) + "\n"; // out-of-plane thickness of 2D contact
  o += "*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR\n";
  o += ccx ? real(m.options.penalty) + ", 0.1\n" : real(m.options.penalty) + "\n";
  if (m.options.friction > 0.0) {
    o += "*FRICTION\n" + real(m.options.friction) + (ccx ? ", " + real(m.options.penalty * 0.1) : std::string()) + "\n";
  }
  const std::vector<Model_contact_pair> pairs = model_contact_pairs(m);
  for (const auto& p : pairs) o += "*CONTACT PAIR, INTERACTION=SI1, TYPE=SURFACE TO SURFACE\n" + p.slave + ", " + p.master + "\n";
  // Supports: centres fixed in x and y; O2 also in rotation.
  o += "*BOUNDARY\n";
  const std::string r1 = std::to_string(num.ref1), q1 = std::to_string(num.rot1);
  const std::string r2 = std::to_string(num.ref2), q2 = std::to_string(num.rot2);
  if (m.force_load) {
    // O1 free along the force only (the force runs along x or y), both rotations fixed.
    const int free_dof = std::abs(m.force.x) > std::abs(m.force.y) ? 1 : 2, fixed_dof = 3 - free_dof;
    o += r1 + ", " + std::to_string(fixed_dof) + ", " + std::to_string(fixed_dof) + "\n";
    o += ccx ? r1 + ", 3, 3\n" + q1 + ", 1, 3\n" + r2 + ", 1, 3\n" + q2 + ", 1, 3\n" : r1 + ", 6, 6\n" + r2 + ", 1, 2\n" + r2 + ", 6, 6\n";
  } else if (ccx) {
    o += r1 + ", 1, 3\n" + q1 + ", 2, 3\n" + r2 + ", 1, 3\n" + q2 + ", 1, 3\n";
  } else {
    o += r1 + ", 1, 2\n" + r2 + ", 1, 2\n" + r2 + ", 6, 6\n";
  }
  o += "*STEP, INC=200\n*STATIC\n0.1, 1., 1e-05, 0.25\n";
  if (m.force_load) {
    const bool along_x = std::abs(m.force.x) > std::abs(m.force.y);
    o += "*CLOAD\n" + r1 + (along_x ? ", 1, " + real(m.force.x) : ", 2, " + real(m.force.y)) + "\n";
  } else {
    // Clockwise torque on gear 1: it drives through its right flanks.
    o += "*CLOAD\n" + (ccx ? q1 + ", 1, " : r1 + ", 6, ") + real(-m.torque) + "\n";
  }
  if (ccx) {
    o += "*NODE PRINT, NSET=REFS\nU, RF\n*NODE FILE\nU, RF\n*EL FILE\nS\n*CONTACT FILE\nCDIS, CSTR\n";
    // Each tooth pair's total contact force: the contact elements' own forces (pressure at the
    // slave integration points times their areas), the forces the solver balances.
    for (const auto& p : pairs) o += "*CONTACT PRINT, SLAVE=" + p.slave + ", MASTER=" + p.master + "\nCF\n";
  } else {
    o += "*OUTPUT, FIELD\n*NODE OUTPUT\nU, RF\n*ELEMENT OUTPUT\nS\n*CONTACT OUTPUT\nCSTRESS, CDISP\n";
  }
  o += "*END STEP\n";
  return o;
}

std::string inp_real20(double v) { return real20(v); }

} // namespace gearquad
