// The work done on second threads (detail/side_work.h: make_pair_model, analyse_pair; the
// Output_files written at once by `gearquad mesh`) gives what one thread gives: the same model,
// the same warnings and errors in the same order, the same files.
#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/mesh_writers.h"
#include "gearquad/pipeline.h"
#include "gearquad/quality.h"
#include "gearquad/refinement.h"
#include "gearquad/section.h"
#include "gearquad/geometry.h"
#include "gearquad/base_mesh.h"
#include "gearquad/writers.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

using namespace gearquad;

namespace {
// f() with GEARQUAD_THREADS=1 (one thread) or unset (a second thread when there is a core).
template <class F> auto with_threads(bool one, F f) {
  if (one) ::setenv("GEARQUAD_THREADS", "1", 1);
  else ::unsetenv("GEARQUAD_THREADS");
  struct Reset { ~Reset() { ::unsetenv("GEARQUAD_THREADS"); } } reset;
  return f();
}
std::string error_of(const Job& job, const Model_options& o, bool one) {
  return with_threads(one, [&] {
    try {
      make_pair_model(job, o);
      return std::string("no error");
    } catch (const Error& e) {
      return std::string(e.what());
    }
  });
}
} // namespace

TEST_CASE("threads: a pair model on two threads equals the one-thread model, deck, meshes and warnings", "[threads]") {
  for (const char* name : {"/paper_pair.toml", "/pairs/undercut_pinion.toml"}) {
    INFO(name);
    const Job job = read_job(std::string(GEARQUAD_DATA_DIR) + name);
    std::vector<std::string> progress[2];
    Fe_model m[2];
    for (int one = 0; one < 2; ++one) {
      auto record = [&progress, one](const std::string& s, double secs, const std::string&) {
        progress[one].push_back(s + (secs < 0 ? " begins" : " ends"));
      };
      m[one] = with_threads(one == 1, [&] { return make_pair_model(job, Model_options{}, record); });
    }
    CHECK(write_inp(m[0], Dialect::calculix) == write_inp(m[1], Dialect::calculix));
    for (int g = 0; g < 2; ++g) CHECK(mesh_vtu(m[0].body[g].mesh) == mesh_vtu(m[1].body[g].mesh));
    REQUIRE(m[0].pair.has_value());
    REQUIRE(m[1].pair.has_value());
    CHECK(m[0].pair->warnings == m[1].pair->warnings);
    CHECK(m[0].pair->backlash_normal == m[1].pair->backlash_normal);
    CHECK(m[0].pair->side[coast_side].contact_ratio == m[1].pair->side[coast_side].contact_ratio);
    // The stage reports in the one-thread order: analysis, base meshes, gear 1, gear 2.
    CHECK(progress[0] == progress[1]);
    CHECK_FALSE(progress[0].empty());
  }
}

TEST_CASE("threads: the deck formatted on two threads (gear 2's nodes and elements beside gear 1's) is the one-thread deck", "[threads]") {
  const Job job = read_job(std::string(GEARQUAD_DATA_DIR) + "/paper_pair.toml");
  const Fe_model m = make_pair_model(job, Model_options{});
  REQUIRE(m.body[1].mesh.number_of_vertices() >= 1000); // above write_inp's two-thread size
  for (Dialect d : {Dialect::calculix, Dialect::abaqus}) {
    const std::string two = with_threads(false, [&] { return write_inp(m, d); });
    const std::string one = with_threads(true, [&] { return write_inp(m, d); });
    CHECK(two.size() == one.size());
    CHECK(two == one);
    CHECK(two.find("*ELEMENT, TYPE=CPE4, ELSET=" + m.body[1].name) != std::string::npos);
  }
}

TEST_CASE("threads: the pair model's errors are those of one thread", "[threads]") {
  Job job = read_job(GEARQUAD_DATA_DIR "/paper_pair.toml");
  Model_options o;
  o.refine = false;
  o.smooth = false;
  for (double a : {59.8, 64.5, 60.0}) {
    job.centre_distance = a;
    INFO("centre distance " << a);
    const std::string two = error_of(job, o, false), one = error_of(job, o, true);
    CHECK(two == one);
    if (a != 60.0) CHECK(two != "no error");
  }
}

TEST_CASE("output files: open_also writes several files at once, all finished and moved at commit", "[outputs]") {
  namespace fs = std::filesystem;
  const fs::path dir = gq_test::temp_dir("outputs_open_also");
  fs::create_directories(dir);
  const std::string a((3 << 20) + 17, 'a'), b((2 << 20) + 5, 'b'); // beyond the 1 MB buffers
  {
    Output_files out;
    Sink& sa = out.open((dir / "a.bin").string());
    Sink& sb = out.open_also((dir / "b.bin").string());
    std::thread t([&] { for (char c : b) sb.write(&c, 1); });
    for (char c : a) sa.write(&c, 1);
    t.join();
    CHECK_FALSE(fs::exists(dir / "a.bin")); // nothing in place before commit
    out.open((dir / "c.txt").string()).write(std::string("c"));
    out.commit();
    REQUIRE(out.sizes().size() == 3);
    CHECK(out.sizes()[0].second == a.size());
    CHECK(out.sizes()[1].second == b.size());
    CHECK(out.sizes()[2].second == 1);
  }
  CHECK(gq_test::file_contents((dir / "a.bin").string()) == a);
  CHECK(gq_test::file_contents((dir / "b.bin").string()) == b);
  CHECK(gq_test::file_contents((dir / "c.txt").string()) == "c");
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().string().find(".tmp") == std::string::npos);
}

TEST_CASE("threads: the quality of a large mesh, measured on two threads, is the one from its quads", "[threads]") {
  // 3 teeth at nseg 32: 81,192 elements, above compute_quality's two-thread size.
  Seeding_options so;
  so.nseg = 32;
  Base_mesh bm = make_base_mesh(make_section(make_rack_tooth(gq_test::paper_gear()), 3), so);
  REQUIRE(bm.mesh.number_of_faces() >= 50000);
  const Quality_summary from_quads = summarize_quality(mesh_quads(bm.mesh));
  for (int one = 0; one < 2; ++one) {
    const Quality_summary q = with_threads(one == 1, [&] { return compute_quality(bm.mesh); });
    CHECK(q.elements == from_quads.elements);
    CHECK(q.inverted == from_quads.inverted);
    CHECK(q.oddy_avg == from_quads.oddy_avg);
    CHECK(q.oddy_max == from_quads.oddy_max);
    CHECK(q.oddy_median == from_quads.oddy_median);
    CHECK(q.scaled_jacobian_avg == from_quads.scaled_jacobian_avg);
    CHECK(q.scaled_jacobian_min == from_quads.scaled_jacobian_min);
    CHECK(q.min_angle_min == from_quads.min_angle_min);
    CHECK(q.max_angle_max == from_quads.max_angle_max);
    CHECK(q.aspect_ratio_max == from_quads.aspect_ratio_max);
    CHECK(q.oddy_counts == from_quads.oddy_counts);
  }
}

TEST_CASE("threads: compute_quality counts a corner that rounds to a left turn but turns right as inverted, on one and two threads", "[threads]") {
  // 60,000 separate unit squares (above the two-thread size) and, in each thread's part, a quad
  // whose corner q0 lies a hair right of the line q3-q1: its determinant in doubles from q0's
  // edges is 4.4e-16 > 0, exactly -9.6e-17 (found by search with rational arithmetic). The sign
  // test compute_quality takes from quad_quality's determinants must leave it to the exact
  // predicate (with `> 0` as its filter this counted 0 inverted).
  const std::array<Vec2, 4> bad{Vec2{4.199068543725111, 0.4379920405578519}, Vec2{4.984443826207871, 2.7754628479936274},
                                Vec2{3.030333140007223, 0.8306796817992319}, Vec2{3.3088746354632654, -2.2114448846039743}};
  REQUIRE_FALSE(quad_is_positive(bad));
  Mesh m;
  const int n = 60000;
  for (int i = 0; i < n; ++i) {
    std::array<Vec2, 4> q{Vec2{0, 0}, Vec2{1, 0}, Vec2{1, 1}, Vec2{0, 1}};
    if (i == 100 || i == 50000) q = bad;
    const double dx = 10.0 * (i % 300), dy = 10.0 * (i / 300);
    std::array<Vertex_index, 4> v;
    for (int k = 0; k < 4; ++k) v[k] = m.add_vertex(Point_3(q[k].x + (i == 100 || i == 50000 ? 0.0 : dx), q[k].y + dy, 0.0));
    REQUIRE(m.add_face(v[0], v[1], v[2], v[3]) != Mesh::null_face());
  }
  std::size_t expected = 0;
  for (const auto& q : mesh_quads(m)) expected += !quad_is_positive(q);
  REQUIRE(expected == 2);
  for (int one = 0; one < 2; ++one) {
    Mesh c = m;
    CHECK(with_threads(one == 1, [&] { return compute_quality(c); }).inverted == expected);
  }
}

TEST_CASE("threads: a refinement on two threads gives the one-thread mesh, maps and report", "[threads]") {
  // 81,192 elements all split once (above the sizes at which the node positions and the face
  // maps are made on two threads), twice near the pitch radius: templates on the way.
  Seeding_options so;
  so.nseg = 32;
  Base_mesh bm = make_base_mesh(make_section(make_rack_tooth(gq_test::paper_gear()), 3), so);
  Refinement_options ro;
  ro.areas = {circle_area(Point_2(0.0, 27.0), 12.0, 1, "all"), circle_area(Point_2(0.0, 30.0), 1.5, 2, "near")};
  Refined_mesh r[2];
  for (int one = 0; one < 2; ++one) r[one] = with_threads(one == 1, [&] { return refine_locally(bm, ro); });
  REQUIRE(r[0].mesh.number_of_faces() > 4 * 81192 / 2);
  CHECK(r[0].report.template1 + r[0].report.template2 > 0);
  CHECK(mesh_vtu(r[0].mesh, Vtu_encoding::raw) == mesh_vtu(r[1].mesh, Vtu_encoding::raw));
  CHECK(mesh_msh(r[0].mesh, true) == mesh_msh(r[1].mesh, true));
  CHECK(r[0].report.elements_by_level == r[1].report.elements_by_level);
  CHECK(r[0].report.subdivided_elements == r[1].report.subdivided_elements);
  CHECK(r[0].report.new_nodes_templates == r[1].report.new_nodes_templates);
  CHECK(r[0].report.template_centres_moved == r[1].report.template_centres_moved);
  // The maps themselves, not only what the writers show of them.
  const Gear_maps a = gear_maps(r[0].mesh, "test"), b = gear_maps(r[1].mesh, "test");
  std::size_t differ = 0;
  for (Face_index f : r[0].mesh.faces())
    differ += a.corners[f].uv != b.corners[f].uv || a.quality[f] != b.quality[f] || a.level[f] != b.level[f];
  for (Vertex_index v : r[0].mesh.vertices())
    differ += a.logical[v].xi != b.logical[v].xi || a.logical[v].eta != b.logical[v].eta || a.boundary[v].curve != b.boundary[v].curve ||
              a.boundary[v].t != b.boundary[v].t;
  CHECK(differ == 0);
}

TEST_CASE("threads: a refinement by areas, tested on two threads and not at their top level, equals the same by level fields", "[threads]") {
  // Areas only: a generation's split tests run before its splits, in two halves on two threads,
  // and leaves at the areas' highest level are not tested. The same areas as level fields (user
  // callbacks): every leaf tested, in order, on one thread. Both must split the same leaves.
  Seeding_options so;
  so.nseg = 32;
  Base_mesh bm = make_base_mesh(make_section(make_rack_tooth(gq_test::paper_gear()), 3), so);
  const std::vector<Refinement_area> areas = {circle_area(Point_2(0.0, 27.0), 12.0, 1, "all"),
                                              circle_area(Point_2(0.0, 29.0), 2.0, 2, "near"),
                                              circle_area(Point_2(0.5, 29.5), 0.6, 3, "nearer")};
  Refinement_options by_areas, by_fields;
  by_areas.areas = areas;
  for (const Refinement_area& a : areas) by_fields.fields.push_back(level_field(a));
  const Refined_mesh a = refine_locally(bm, by_areas), f = refine_locally(bm, by_fields);
  REQUIRE(a.mesh.number_of_faces() > 4 * 81192 / 2);
  REQUIRE(a.report.elements_by_level.size() >= 4); // levels 0-3 all present
  CHECK(a.report.balance_splits == f.report.balance_splits);
  CHECK(a.report.subdivided_elements == f.report.subdivided_elements);
  CHECK(a.report.elements_by_level == f.report.elements_by_level);
  CHECK(mesh_vtu(a.mesh, Vtu_encoding::raw) == mesh_vtu(f.mesh, Vtu_encoding::raw));
  CHECK(mesh_msh(a.mesh, true) == mesh_msh(f.mesh, true));
}

TEST_CASE("threads: a base mesh whose arrays were first touched on a second thread equals the one-thread mesh", "[threads]") {
  // 3 teeth at nseg 32: 81,192 elements, above the size at which make_base_mesh touches the
  // mesh's arrays on a second thread while the template is built.
  Seeding_options so;
  so.nseg = 32;
  const Section s = make_section(make_rack_tooth(gq_test::paper_gear()), 3);
  Base_mesh bm[2];
  for (int one = 0; one < 2; ++one) bm[one] = with_threads(one == 1, [&] { return make_base_mesh(s, so); });
  REQUIRE(bm[0].mesh.number_of_faces() >= 50000);
  CHECK(bm[0].mesh.is_valid(false));
  CHECK(bm[0].mesh.number_of_vertices() == bm[1].mesh.number_of_vertices());
  CHECK(bm[0].mesh.number_of_halfedges() == bm[1].mesh.number_of_halfedges());
  CHECK(bm[0].mesh.number_of_faces() == bm[1].mesh.number_of_faces());
  CHECK(bm[0].mesh.number_of_removed_vertices() + bm[0].mesh.number_of_removed_faces() == 0);
  CHECK(mesh_vtu(bm[0].mesh, Vtu_encoding::raw) == mesh_vtu(bm[1].mesh, Vtu_encoding::raw));
  CHECK(mesh_msh(bm[0].mesh, true) == mesh_msh(bm[1].mesh, true));
  const Gear_maps a = gear_maps(bm[0].mesh, "test"), b = gear_maps(bm[1].mesh, "test");
  std::size_t differ = 0;
  for (Face_index f : bm[0].mesh.faces())
    differ += a.corners[f].uv != b.corners[f].uv || a.quality[f] != b.quality[f] || a.patch[f] != b.patch[f] || a.tooth[f] != b.tooth[f];
  for (Vertex_index v : bm[0].mesh.vertices())
    differ += a.logical[v].xi != b.logical[v].xi || a.logical[v].eta != b.logical[v].eta || a.boundary[v].curve != b.boundary[v].curve ||
              a.boundary[v].t != b.boundary[v].t;
  for (Edge_index e : bm[0].mesh.edges()) differ += a.curve[e].curve != b.curve[e].curve || a.curve[e].tooth != b.curve[e].tooth;
  CHECK(differ == 0);
}

TEST_CASE("threads: check_mesh names a large mesh's broken halfedge structure on two threads as on one", "[threads]") {
  // 81,192 elements: above the size at which the halfedge check runs on a second thread beside
  // the vertex, boundary-loop and hanging-node checks.
  Seeding_options so;
  so.nseg = 32;
  Base_mesh bm = make_base_mesh(make_section(make_rack_tooth(gq_test::paper_gear()), 3), so);
  REQUIRE(bm.mesh.number_of_faces() >= 50000);
  for (int one = 0; one < 2; ++one) {
    const Validity ok = with_threads(one == 1, [&] { return check_mesh(bm.mesh); });
    CHECK(ok.conformal);
    CHECK(ok.problem.empty());
  }
  // A vertex whose halfedge does not end at it: only the halfedge check sees it.
  Mesh broken = bm.mesh;
  const Vertex_index v = *broken.vertices().begin();
  broken.set_halfedge(v, broken.next(broken.halfedge(v)));
  REQUIRE(broken.target(broken.halfedge(v)) != v);
  for (int one = 0; one < 2; ++one) {
    const Validity bad = with_threads(one == 1, [&] { return check_mesh(broken); });
    CHECK_FALSE(bad.conformal);
    CHECK(bad.problem == "the halfedge structure is invalid");
  }
}
