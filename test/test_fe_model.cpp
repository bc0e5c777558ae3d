#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/fe_model.h"
#include "gearquad/pipeline.h"
#include "gearquad/fe_results.h"
#include "gearquad/pair_analysis.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

using namespace gearquad;
using Catch::Matchers::WithinAbs;

namespace {

struct Deck {
  std::map<std::string, int> keywords;                 // keyword line (upper, without options) -> count
  std::vector<std::string> keyword_lines;
  std::map<std::string, std::set<long>> nsets;
  std::vector<long> node_ids, element_ids;
  std::map<long, std::vector<long>> elements;
  std::map<std::string, std::vector<std::pair<long, int>>> surfaces;
  std::map<long, std::array<double, 2>> coords;
  std::size_t longest_number = 0; // characters of the longest field under *NODE and *EQUATION
};

Deck parse(const std::string& text) {
  Deck d;
  std::istringstream in(text);
  std::string l, mode, name;
  while (std::getline(in, l)) {
    if (l.rfind("**", 0) == 0) continue;
    if (!l.empty() && l[0] == '*') {
      const std::string kw = l.substr(0, l.find(','));
      ++d.keywords[kw];
      d.keyword_lines.push_back(l);
      mode = kw;
      name.clear();
      const auto p = l.find("NSET=");
      if (kw == "*NSET" && p != std::string::npos) name = l.substr(p + 5);
      const auto q = l.find("NAME=");
      if (kw == "*SURFACE" && q != std::string::npos) name = l.substr(q + 5, l.find(',', q) - q - 5);
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, ',')) f.push_back(c);
    if (mode == "*NODE" || mode == "*EQUATION")
      for (const auto& x : f) d.longest_number = std::max(d.longest_number, x.size() - (x.size() && x[0] == ' '));
    if (mode == "*NODE") {
      d.node_ids.push_back(std::stol(f[0]));
      d.coords[std::stol(f[0])] = {std::stod(f[1]), std::stod(f[2])};
    }
    else if (mode == "*ELEMENT") {
      d.element_ids.push_back(std::stol(f[0]));
      for (std::size_t i = 1; i < f.size(); ++i) d.elements[std::stol(f[0])].push_back(std::stol(f[i]));
    } else if (mode == "*NSET") {
      for (auto& x : f) if (x.find_first_not_of(' ') != std::string::npos) d.nsets[name].insert(std::stol(x));
    } else if (mode == "*SURFACE") {
      d.surfaces[name].push_back({std::stol(f[0]), std::stoi(f[1].substr(f[1].find('S') + 1))});
    }
  }
  return d;
}

const Fe_model& paper_model() {
  static const Fe_model m = make_pair_model(read_job(GEARQUAD_DATA_DIR "/paper_pair.toml"), [] {
    Model_options o;
    return o;
  }());
  return m;
}

bool ccx_installed() { return std::system("command -v ccx >/dev/null 2>&1") == 0; }

} // namespace

TEST_CASE("fe model: the Abaqus dialect's keywords, numbering, sets and surfaces", "[fe_model]") {
  const Fe_model& m = paper_model();
  const Deck d = parse(write_inp(m, Dialect::abaqus));
  for (const char* kw : {"*HEADING", "*NODE", "*ELEMENT", "*NSET", "*ELSET", "*SURFACE", "*MATERIAL", "*ELASTIC",
                         "*SOLID SECTION", "*RIGID BODY", "*SURFACE INTERACTION", "*SURFACE BEHAVIOR", "*CONTACT PAIR",
                         "*BOUNDARY", "*STEP", "*STATIC", "*CLOAD", "*OUTPUT", "*NODE OUTPUT", "*ELEMENT OUTPUT",
                         "*CONTACT OUTPUT", "*END STEP"})
    CHECK(d.keywords.count(kw));
  CHECK(d.keywords.at("*RIGID BODY") == 2);
  CHECK_FALSE(d.keywords.count("*EQUATION"));
  CHECK_FALSE(d.keywords.count("*NODE FILE"));
  bool tie = false;
  for (const auto& l : d.keyword_lines) tie = tie || (l.find("*RIGID BODY") == 0 && l.find("TIE NSET=G1_RIM") != std::string::npos);
  CHECK(tie);
  // Contiguous numbering from 1: all gear nodes and two reference nodes.
  const std::size_t nn = m.body[0].mesh.number_of_vertices() + m.body[1].mesh.number_of_vertices();
  REQUIRE(d.node_ids.size() == nn + 2);
  for (std::size_t i = 0; i < d.node_ids.size(); ++i) CHECK(d.node_ids[i] == static_cast<long>(i + 1));
  for (std::size_t i = 0; i < d.element_ids.size(); ++i) CHECK(d.element_ids[i] == static_cast<long>(i + 1));
  for (const auto& e : d.elements) {
    CHECK(e.second.size() == 4);
    for (long n : e.second) CHECK((n >= 1 && n <= static_cast<long>(nn)));
  }
  // Named sets for flanks, fillets, rims and teeth of both gears.
  for (const char* s : {"G1_RIGHT_PROFILE", "G1_LEFT_PROFILE", "G1_RIGHT_FILLET", "G1_LEFT_FILLET", "G1_RIM", "G1_T0_RIGHT_PROFILE",
                        "G2_RIGHT_PROFILE", "G2_RIM", "G2_TM1_LEFT_FILLET"})
    CHECK(d.nsets.count(s));
  // Contact faces: each face's two nodes lie on the contacting tooth's right profile.
  for (const char* g : {"G1", "G2"}) {
    const auto& faces = d.surfaces.at(std::string(g) + "_CONTACT");
    REQUIRE(faces.size() > 10);
    const auto& flank = d.nsets.at(std::string(g) + "_T0_RIGHT_PROFILE");
    for (const auto& f : faces) {
      const auto& n = d.elements.at(f.first);
      CHECK(flank.count(n[f.second - 1]));
      CHECK(flank.count(n[f.second % 4]));
    }
  }
}

TEST_CASE("fe model: the CalculiX dialect ties the rims by equations", "[fe_model]") {
  const Fe_model& m = paper_model();
  const std::string inp = write_inp(m, Dialect::calculix);
  const Deck d = parse(inp);
  CHECK_FALSE(d.keywords.count("*RIGID BODY"));
  CHECK(d.keywords.count("*EQUATION") == 1);
  CHECK(d.keywords.count("*NODE FILE"));
  CHECK(d.keywords.count("*CONTACT FILE"));
  CHECK(d.node_ids.size() == m.body[0].mesh.number_of_vertices() + m.body[1].mesh.number_of_vertices() + 4);
  // Two equations of three terms per rim node.
  std::size_t eqs = 0;
  for (std::size_t p = inp.find("\n3\n"); p != std::string::npos; p = inp.find("\n3\n", p + 1)) ++eqs;
  CHECK(eqs == 2 * (d.nsets.at("G1_RIM").size() + d.nsets.at("G2_RIM").size()));
  CHECK(inp.find("*CLOAD\n" + std::to_string(d.node_ids.size() - 2) + ", 1, -120000.") != std::string::npos);
}

TEST_CASE("fe model: numbers fit CalculiX's 20-character fields", "[fe_model]") {
  // CalculiX reads 20 characters of a number: "-7.39519908272701e-05" was read as -7.395 and
  // folded the elements around it ("nonpositive jacobian" in a valid mesh).
  Fe_model m = paper_model();
  Mesh& mesh = m.body[0].mesh;
  const Vertex_index v = *mesh.vertices().begin();
  mesh.point(v) = Point_3(-7.39519908272701e-05, -1.23456789012345e-07, 0.0);
  for (Dialect dialect : {Dialect::calculix, Dialect::abaqus}) {
    const Deck d = parse(write_inp(m, dialect));
    CHECK(d.longest_number <= 20);
    std::size_t k = 0;
    for (Vertex_index w : mesh.vertices()) {
      const auto& c = d.coords.at(static_cast<long>(++k));
      CHECK_THAT(c[0], WithinAbs(mesh.point(w).x(), 1e-13 * (1 + std::abs(mesh.point(w).x()))));
      CHECK_THAT(c[1], WithinAbs(mesh.point(w).y(), 1e-13 * (1 + std::abs(mesh.point(w).y()))));
    }
  }
}

TEST_CASE("fe model: bad jobs and missing or failing ccx give clear errors", "[fe_model]") {
  CHECK_THROWS_WITH(make_pair_model(read_job(GEARQUAD_DATA_DIR "/undercut.toml"), {}), Catch::Contains("no pair"));
  const Fe_model& m = paper_model();
  const std::string dir = gq_test::temp_dir("fake_ccx");
  const std::string bin = dir + "/bin";
  std::filesystem::create_directories(bin);
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  // No ccx on the PATH.
  setenv("PATH", bin.c_str(), 1);
  CHECK_THROWS_WITH(solve_with_calculix(m, dir + "/a"), Catch::Contains("calculix-ccx"));
  // A ccx that fails, and one that claims success without results.
  std::ofstream(bin + "/ccx") << "#!/bin/sh\necho '*ERROR reading something'\nexit 1\n";
  std::filesystem::permissions(bin + "/ccx", std::filesystem::perms::owner_all);
  setenv("PATH", (bin + ":" + saved).c_str(), 1);
  CHECK_THROWS_WITH(solve_with_calculix(m, dir + "/b"), Catch::Contains("CalculiX failed"));
  std::ofstream(bin + "/ccx") << "#!/bin/sh\necho ' Job finished'\n";
  CHECK_THROWS_WITH(solve_with_calculix(m, dir + "/c"), Catch::Contains("no results"));
  setenv("PATH", saved.c_str(), 1);
}

TEST_CASE("fe model: CalculiX solves the paper's pair: Hertz, torque balance, contact point", "[fe_model][ccx]") {
  if (!ccx_installed()) { WARN("ccx not installed: skipped"); return; }
  const Fe_model& m = paper_model();
  const Fe_results r = solve_with_calculix(m, gq_test::temp_dir("solve_paper"));
  INFO("p_max " << r.p_max << " Hertz " << r.hertz.p_max << " width " << r.width_fit);
  CHECK(std::abs(r.p_max / r.hertz.p_max - 1.0) < 0.03);
  CHECK_THAT(r.hertz.p_max, WithinAbs(1234.4, 1.0)); // the notes' two-cylinder value for this load
  CHECK(r.width_fit < 0.37);
  CHECK(std::abs(std::abs(r.torque2) / m.torque - 1.0) < 0.01);
  // The peak sits at the contact point of the tooth contact analysis (within two elements).
  CHECK(std::abs(r.s_at_p_max) < 2 * r.avg_element_size_contact);
  CHECK(r.rotation1 < 0); // gear 1 turns clockwise under its load
  CHECK(r.von_mises_contact > 0.4 * r.hertz.p_max);
  CHECK(r.von_mises_contact_depth > 0.0);
  // Results per contact: one pair at the pitch point, carrying the whole load; CalculiX's contact
  // force transmits the torque (measured +0.02 %; the trapezoid of the nodal pressure read +2.3 %).
  REQUIRE(r.contacts.size() == m.contact.contacts.size());
  const Contact_fe_result& c = r.contacts.at(r.primary);
  CHECK(c.tooth1 == 0);
  CHECK_THAT(c.share, WithinAbs(1.0, 1e-12));
  CHECK(c.p_max == r.p_max);
  REQUIRE(c.hertz_applies);
  CHECK(std::abs(c.normal_force / r.hertz.normal_load - 1.0) < 0.03);
  CHECK(std::abs(c.hertz.p_max / r.hertz.p_max - 1.0) < 0.015); // Hertz at the FE force: sqrt of the force ratio
  CHECK(std::abs(r.force_balance.relative_error) < 0.005);
  CHECK(r.force_balance.ok);
  CHECK(std::abs(r.force_balance.moment_relative_error) < 0.005); // CalculiX's own moment about O1
  CHECK(c.pressure_integral > c.normal_force);
  CHECK_THAT(r.force_balance.applied, WithinAbs(m.torque, 1e-9));
  CHECK_THAT(r.force_balance.from_contacts, WithinAbs(c.normal_force * c.lever1, 1e-6));
  CHECK(r.force_balance.ok == (std::abs(r.force_balance.relative_error) <= 0.02));
  // Fillet stresses from the tagged fillet curves: the loaded (right) fillet in tension, beside
  // ISO 6336-3 method B for the same load (measured: 276.7 MPa against 271.0, +2.1 %); the other
  // in compression; the von Mises figure the same as the 1.5 mm region's (its maximum lies on the curve).
  const Fillet_stress* loaded = nullptr;
  const Fillet_stress* other = nullptr;
  for (const Fillet_stress& f : r.fillets)
    if (f.gear == 1 && f.tooth == 0) (f.curve == Boundary_curve::right_fillet ? loaded : other) = &f;
  REQUIRE(loaded);
  REQUIRE(other);
  const Iso6336_root_stress iso = iso6336_root_stress(m.body[0].section.tooth, right_flank, m.contact.contacts[r.primary].t1,
                                                      r.hertz.normal_load, m.facewidth);
  INFO("fillet max principal " << loaded->max_principal << " ISO sigma_F0 " << iso.sigma_F0);
  CHECK(std::abs(loaded->max_principal / iso.sigma_F0 - 1.0) < 0.10);
  CHECK(other->max_principal < 0.1 * loaded->max_principal);
  CHECK_THAT(loaded->von_mises, WithinAbs(r.von_mises_fillet[0], 1e-9 * r.von_mises_fillet[0]));
  // Fields for ParaView, read back with VTK (python3-vtk9) where installed.
  const std::string dir = gq_test::temp_dir("solve_paper_vtu");
  std::filesystem::create_directories(dir);
  double pressure_max[2] = {0, 0}, vm_max[2] = {0, 0};
  for (int b = 0; b < 2; ++b) {
    for (double p : r.fields[b].contact_pressure) pressure_max[b] = std::max(pressure_max[b], p);
    for (double v : r.fields[b].von_mises) vm_max[b] = std::max(vm_max[b], v);
  }
  CHECK(pressure_max[0] == r.p_max);
  CHECK(std::abs(pressure_max[1] / r.p_max - 1.0) < 0.05); // gear 2 takes gear 1's pressure at its nodes
  // Debian's python3-vtk9 lives with Debian's interpreter, which may not be the first python3.
  const std::string py = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  if (std::system((py + " -c 'import vtk' >/dev/null 2>&1").c_str()) != 0) { WARN("python3-vtk9 not installed: .vtu not read back"); return; }
  for (int b = 0; b < 2; ++b) {
    const std::string path = dir + "/results_gear" + std::to_string(b + 1) + ".vtu";
    std::ofstream(path) << results_vtu(m, r, b);
    char cmd[1024];
    std::snprintf(cmd, sizeof cmd, "%s %s/../test/read_results_vtu.py '%s' %zu %zu %.17g %.17g", py.c_str(), GEARQUAD_DATA_DIR,
                  path.c_str(), m.body[b].mesh.number_of_vertices(), m.body[b].mesh.number_of_faces(), vm_max[b], pressure_max[b]);
    INFO(cmd);
    CHECK(std::system(cmd) == 0);
  }
}

TEST_CASE("fe model: flanks apart at the start fail in ccx with the hint 'no contact closed' and the log's path",
          "[fe_model][ccx]") {
  if (!ccx_installed()) { WARN("ccx not installed: skipped"); return; }
  // The paper's pair on coarse meshes, gear 2 turned 0.5 mrad away from gear 1 (about 14 um
  // apart at the contact): ccx forms no contact element, cuts back and stops.
  Model_options o;
  o.refine = false;
  o.smooth = false;
  o.overlap = 0.0;
  Fe_model m = make_pair_model(read_job(GEARQUAD_DATA_DIR "/paper_pair.toml"), o);
  const Vec2 c2 = m.body[1].pose.centre;
  for (Vertex_index v : m.body[1].mesh.vertices()) {
    const Vec2 p = rotate(Vec2{m.body[1].mesh.point(v).x(), m.body[1].mesh.point(v).y()} - c2, 5e-4) + c2;
    m.body[1].mesh.point(v) = Point_3(p.x, p.y, 0.0);
  }
  const std::string dir = gq_test::temp_dir("solve_apart");
  std::vector<std::string> lines;
  Ccx_options cx;
  cx.on_line = [&lines](const std::string& l) { lines.push_back(l); };
  CHECK_THROWS_WITH(solve_with_calculix(m, dir, cx), Catch::Contains("no contact closed at the start") &&
                                                          Catch::Contains(dir + "/ccx.log") && Catch::Contains("overlap"));
  // ccx's lines came through the callback while it ran, and the progress reader sees its cutbacks.
  Ccx_progress progress;
  int cutbacks = 0;
  for (const auto& l : lines)
    if (const auto msg = progress.feed(l)) cutbacks += msg->find("decreased") != std::string::npos;
  CHECK(lines.size() > 20);
  CHECK(cutbacks > 0);
}

namespace {

// The tip-relieved pair (data/pairs/tip_relief.toml) at a roll angle psi (deg of gear 1 from the
// pitch point), coarse meshes: the relief shows in which flank pairs touch.
Job tip_relief_at(double psi_deg) {
  Job job = read_job(GEARQUAD_DATA_DIR "/pairs/tip_relief.toml");
  const double pp = rotation_at_pitch_point(make_tooth(job, 1), make_tooth(job, 2), job.centre_distance);
  job.refinement.at_pitch_point = false;
  job.refinement.rotation_deg = pp * 180.0 / pi - psi_deg;
  return job;
}

// The relief of scripts/make_tip_relief.py at roll length L (mm): C_a 11 um, linear from the
// highest point of single contact (r = 30.3651 mm) to the tip (32 mm), base radius 30 cos 20 deg.
double relief(double L) {
  const double rb = 30.0 * std::cos(20.0 * pi / 180.0);
  const double ls = std::sqrt(30.3651 * 30.3651 - rb * rb), la = std::sqrt(32.0 * 32.0 - rb * rb);
  return L > ls ? 0.011 * (L - ls) / (la - ls) : 0.0;
}

// Both pairs' relief along the line of action at psi: the pair at s = rb tan 20 + rb psi from
// gear 1's base tangent point and the one a base pitch further; the unloaded gap of the open
// pair is the difference (exact for involutes, to first order in the relief).
double relief_gap(double psi_deg) {
  const double rb = 30.0 * std::cos(20.0 * pi / 180.0), a_sin = 60.0 * std::sin(20.0 * pi / 180.0);
  const double pb = 2 * pi * rb / 30.0, s = rb * std::tan(20.0 * pi / 180.0) + rb * psi_deg * pi / 180.0;
  const double e0 = relief(s) + relief(a_sin - s), e1 = relief(s + pb) + relief(a_sin - s - pb);
  return std::abs(e1 - e0);
}

} // namespace

TEST_CASE("fe model: the tip-relieved pair's open flank pair gets its contact pair with the relief's gap", "[fe_model]") {
  // psi = -3 deg, between the start of contact and the lowest point of single contact (-2.08):
  // gear 2's relieved tip meets gear 1 on one pair (1.29 um), gear 1's relieved tip the other
  // (9.71 um): unloaded only the first touches, the second stands 8.42 um open.
  Model_options o;
  o.refine = false;
  o.smooth = false;
  const Job job = tip_relief_at(-3.0);
  o.open_contact_gap = 0.0; // the earlier model: contact pairs on touching flanks only
  const Fe_model touching = make_pair_model(job, o);
  REQUIRE(touching.contact.contacts.size() == 1);
  CHECK(parse(write_inp(touching, Dialect::calculix)).keywords["*CONTACT PAIR"] == 1);
  o.open_contact_gap = 0.02;
  const Fe_model m = make_pair_model(job, o);
  for (std::size_t k = 0; k < m.contact.contacts.size(); ++k)
    UNSCOPED_INFO("pair " << m.contact.contacts[k].tooth1 << "/" << m.contact.contacts[k].tooth2 << " t " << m.contact.contacts[k].t1
                          << " " << m.contact.contacts[k].t2 << " gap " << m.contact_gap[k]);
  REQUIRE(m.contact.contacts.size() == 2);
  REQUIRE(m.contact_gap.size() == 2);
  const std::size_t open = m.contact_gap[0] > m.contact_gap[1] ? 0 : 1;
  CHECK(m.contact_gap[1 - open] < 1e-5);
  INFO("gap " << m.contact_gap[open] << " mm, relief difference " << relief_gap(-3.0));
  CHECK_THAT(relief_gap(-3.0), WithinAbs(0.00842, 2e-5));
  CHECK_THAT(m.contact_gap[open], WithinAbs(relief_gap(-3.0), 5e-5));
  // The deck has both pairs, each with its own surfaces (the open one on its own teeth).
  const std::string deck = write_inp(m, Dialect::calculix);
  const Deck d = parse(deck);
  CHECK(d.keywords.at("*CONTACT PAIR") == 2);
  const Contact_point& cp = m.contact.contacts[open];
  auto name = [](int k) { return k < 0 ? "TM" + std::to_string(-k) : "T" + std::to_string(k); };
  const std::string slave = "G1_" + name(cp.tooth1) + "_CONTACT", master = "G2_" + name(cp.tooth2) + "_CONTACT";
  CHECK(d.surfaces.count(slave) == 1);
  CHECK(d.surfaces.count(master) == 1);
  CHECK(deck.find(slave + ", " + master + "\n") != std::string::npos);
  CHECK(deck.find("*CONTACT PRINT, SLAVE=" + slave + ", MASTER=" + master) != std::string::npos);
  // A bound below the gap leaves it out.
  o.open_contact_gap = 0.5 * m.contact_gap[open];
  CHECK(make_pair_model(job, o).contact.contacts.size() == 1);
}

TEST_CASE("fe model: on whole gears the open flank pair on tooth -1 is kept as tooth z - 1", "[fe_model]") {
  // Sections of 30 teeth are the whole gears: the contact analysis' tooth -1 is tooth 29 there,
  // which the section-index check used to miss (the open pair was dropped from the deck).
  Model_options o;
  o.refine = false;
  o.smooth = false;
  o.open_contact_gap = 0.02;
  Job job = tip_relief_at(-3.0);
  job.section_teeth = 30;
  const Fe_model m = make_pair_model(job, o);
  REQUIRE(m.contact.contacts.size() == 2);
  bool wrapped = false;
  for (const Contact_point& cp : m.contact.contacts) {
    CHECK((cp.tooth1 >= 0 && cp.tooth1 < 30 && cp.tooth2 >= 0 && cp.tooth2 < 30));
    wrapped = wrapped || cp.tooth1 == 29 || cp.tooth2 == 29;
  }
  CHECK(wrapped);
  const std::string deck = write_inp(m, Dialect::calculix);
  const Deck d = parse(deck);
  CHECK(d.keywords.at("*CONTACT PAIR") == 2);
  for (const Model_contact_pair& p : model_contact_pairs(m)) {
    CHECK(d.surfaces.count(p.slave) == 1);
    CHECK(d.surfaces.count(p.master) == 1);
    CHECK(!d.surfaces.at(p.slave).empty());
  }
}

TEST_CASE("fe model: a touching pair outside the sections is refused with the teeth that hold it", "[fe_model]") {
  // Design 3308 of the seed-15 robustness run: the pitch point (gear-1 rotation 1.12 deg) lies
  // outside tooth 0's active contact (1.91 to 5.78 deg, contact ratio 0.88); the load passes
  // between gear 1's tooth -1 and gear 2's tooth 1.
  Job job = read_job(GEARQUAD_DATA_DIR "/../test/robustness/section_misses_contact_s15_d3308_model.toml");
  Model_options o;
  o.refine = false;
  o.smooth = false;
  for (int n : {1, 2})
    DYNAMIC_SECTION("section teeth " << n) {
      job.section_teeth = n;
      CHECK_THROWS_WITH(make_pair_model(job, o), Catch::Contains("gear 1's tooth -1 touches gear 2's tooth 1") &&
                                                     Catch::Contains("does not hold tooth -1: give [section] teeth = 3 or more") &&
                                                     Catch::Contains("or a position where tooth 0 meshes ([refinement] rotation, gear-1 rotations from"));
    }
  job.section_teeth = 3;
  const Fe_model m = make_pair_model(job, o);
  REQUIRE(m.contact.contacts.size() == 1);
  CHECK(m.contact.contacts[0].tooth1 == -1);
  CHECK(m.contact.contacts[0].tooth2 == 1);
  const Deck d = parse(write_inp(m, Dialect::calculix));
  CHECK(d.surfaces.count("G1_TM1_CONTACT") == 1);
  CHECK(d.surfaces.count("G2_T1_CONTACT") == 1);
  // The library's own check, on sections alone: tooth -1 is held by 3 teeth and, as z - 1, by a whole gear.
  const Tooth t = make_tooth(job, 1);
  Contact_result c;
  c.contacts.push_back({});
  c.contacts[0].tooth1 = -1;
  CHECK_THROWS_WITH(contacts_in_sections(make_section(t, 1), make_section(make_tooth(job, 2), 1), c),
                    Catch::Contains("gear 1's section of 1 tooth (tooth 0) does not hold tooth -1"));
  CHECK(contacts_in_sections(make_section(t, 3), make_section(make_tooth(job, 2), 1), c).contacts[0].tooth1 == -1);
  CHECK(contacts_in_sections(make_section(t, t.teeth), make_section(make_tooth(job, 2), 1), c).contacts[0].tooth1 == t.teeth - 1);
}

TEST_CASE("fe model: the tip-relieved pair's open flank pair closes under load in ccx and takes its share", "[fe_model][ccx]") {
  // psi = -5 deg: unloaded 2.80 um open, less than the pairs' elastic approach (about 7 um in
  // double contact): under load both pairs carry, and the torque balances over both. Refined at
  // both contacts (6 elements across, no smoothing): on the base mesh the flank chords stand off
  // the curve by more than the initial overlap and no contact closes.
  Model_options o;
  o.contact_elements = 6;
  o.smooth = false;
  o.open_contact_gap = 0.02;
  const Fe_model m = make_pair_model(tip_relief_at(-5.0), o);
  REQUIRE(m.contact.contacts.size() == 2);
  const std::size_t open = m.contact_gap[0] > m.contact_gap[1] ? 0 : 1;
  CHECK_THAT(m.contact_gap[open], WithinAbs(relief_gap(-5.0), 5e-5));
  const Fe_results r = solve_with_calculix(m, gq_test::temp_dir("solve_tip_relief_open"));
  REQUIRE(r.contacts.size() == 2);
  INFO("shares " << r.contacts[0].share << " " << r.contacts[1].share << ", balance " << r.force_balance.relative_error);
  CHECK(r.contacts[open].normal_force > 0.2 * r.force_balance.normal_load_total);
  CHECK(r.contacts[open].share < r.contacts[1 - open].share); // the relieved pair carries less
  CHECK(std::abs(r.force_balance.relative_error) < 0.01);
  CHECK(std::abs(std::abs(r.torque2) / m.torque - 1.0) < 0.01); // z1 = z2: gear 2 takes T
}

TEST_CASE("fe model: CalculiX's totals of a contact pair that never closed read as zero force", "[fe_model]") {
  // model.dat of an open flank pair: force and area 0, centroid and normal NaN (CalculiX 2.20).
  const std::vector<std::string> dat = {
      " statistics for slave set G1_T1_CONTACT, master set G2_TM1_CONTACT and time  0.1000000E+01", "",
      "   total surface force (fx,fy,fz) and moment about the origin (mx,my,mz)", "",
      "    0.000000E+00  0.000000E+00  0.000000E+00  0.000000E+00  0.000000E+00  0.000000E+00", "",
      "   center of gravity and mean normal", "",
      "             NaN           NaN           NaN           NaN           NaN           NaN", "",
      "   moment about the center of gravity(mx,my,mz)", "", "             NaN           NaN           NaN", "",
      "   area,  normal force (+ = tension) and shear force (size)", "", "    0.000000E+00           NaN           NaN"};
  const std::vector<Ccx_contact_force> f = dat_contact_forces(dat);
  REQUIRE(f.size() == 1);
  CHECK(f[0].slave == "G1_T1_CONTACT");
  CHECK(f[0].master == "G2_TM1_CONTACT");
  CHECK(f[0].force[0] == 0.0);
  CHECK(f[0].force[1] == 0.0);
  CHECK(f[0].area == 0.0);
  CHECK(std::isnan(f[0].centroid[0]));
  // A block cut short still is an error.
  CHECK_THROWS_WITH(dat_contact_forces({dat.begin(), dat.begin() + 9}), Catch::Contains("cut short"));
}
