// Reading a job file (job.h): the TOML pre-scan, every key typed and range-checked, the gears,
// seeding, refinement, smoothing, pair and model sections; then check_job.
#include "detail/job_values.h"

namespace gearquad {
using namespace detail;
namespace {

Gear_spec read_gear(const toml::value& g, const std::string& where, const std::filesystem::path& dir) {
  Gear_spec s;
  if (find_key(g, "profile_csv")) {
    check_keys(g, where, {"profile_csv", "teeth", "rim_inner_radius", "facewidth", "profile_tolerance", "profile_fit"});
    s.from_points = true;
    get(g, where, "profile_csv", s.profile_csv);
    const std::filesystem::path p(s.profile_csv);
    if (p.is_relative()) s.profile_csv = (dir / p).lexically_normal().string();
    get(g, where, "teeth", s.profile.teeth, 1, max_teeth);
    get(g, where, "rim_inner_radius", s.profile.rim_inner_radius, at_least_zero(max_length, "mm"), "0 picks the default");
    get(g, where, "facewidth", s.facewidth, positive(max_length, "mm"));
    get(g, where, "profile_tolerance", s.profile.snap_tolerance, at_least_zero(max_length, "mm"),
        "leave it out for 2e-4 of the tooth height");
    get(g, where, "profile_fit", s.profile.fit_tolerance, at_least_zero(max_length, "mm"), "0 interpolates the points");
    if (!find_key(g, "teeth")) throw Error("job key '" + where + ".teeth' is required with profile_csv (the tooth number z)");
    return s;
  }
  check_keys(g, where, {"module", "teeth", "pressure_angle", "fillet_radius_coef", "addendum_coef", "dedendum_coef",
                        "profile_shift", "thinning", "rim_inner_radius", "min_rim_thickness_coef", "facewidth"});
  auto& r = s.rack;
  get(g, where, "module", r.module, positive(1e4, "mm"));
  get(g, where, "teeth", r.teeth, 1, max_teeth);
  get_per_flank(g, where, "pressure_angle", r.flank[0].pressure_angle_deg, r.flank[1].pressure_angle_deg,
                {0.0, 90.0, true, true, "deg"});
  get_per_flank(g, where, "fillet_radius_coef", r.flank[0].fillet_radius_coef, r.flank[1].fillet_radius_coef,
                at_least_zero(100.0, "x module"));
  get(g, where, "addendum_coef", r.addendum_coef, positive(100.0, "x module"));
  get(g, where, "dedendum_coef", r.dedendum_coef, positive(100.0, "x module"));
  get(g, where, "profile_shift", r.profile_shift, symmetric(100.0, "x module"));
  get(g, where, "thinning", r.thinning, at_least_zero(max_length, "mm"));
  get(g, where, "rim_inner_radius", r.rim_inner_radius, at_least_zero(max_length, "mm"), "0 picks the default");
  get(g, where, "min_rim_thickness_coef", r.min_rim_thickness_coef, at_least_zero(100.0, "x module"));
  get(g, where, "facewidth", s.facewidth, positive(max_length, "mm"));
  return s;
}

void read_mesh(const toml::value& m, Seeding_options& o) {
  check_keys(m, "mesh", {"nseg", "divisions", "counts_per_nseg"});
  get(m, "mesh", "nseg", o.nseg, 1, max_count);
  if (const auto* c = find_key(m, "counts_per_nseg")) {
    if (!c->is_table()) throw Error("job key 'mesh.counts_per_nseg' must be a table like { II = 2, III = 2, IV = 6, V = 1 }");
    check_keys(*c, "mesh.counts_per_nseg", {"II", "III", "IV", "V"});
    auto& k = o.counts_per_nseg;
    for (auto [key, n] : {std::pair<const char*, int*>{"II", &k.II}, {"III", &k.III}, {"IV", &k.IV}, {"V", &k.V}}) {
      get(*c, "mesh.counts_per_nseg", key, *n, 1, max_count, "or leave it out for the progression's count");
    }
  }
  if (const auto* d = find_key(m, "divisions")) {
    std::set<std::string> names;
    for (int i = 1; i <= 23; ++i) names.insert("n" + std::to_string(i));
    check_keys(*d, "mesh.divisions", names);
    o.explicit_divisions = true;
    if (find_key(m, "counts_per_nseg"))
      throw Error("job key 'mesh.counts_per_nseg' sets counts of the automatic scheme; with 'mesh.divisions' give n1 .. n23 only");
    for (int i = 1; i <= 23; ++i) {
      const std::string key = "n" + std::to_string(i), name = "mesh.divisions." + key;
      const auto* v = find_key(*d, key);
      if (!v) throw Error("job key '" + name + "' is missing: explicit divisions need n1 .. n23");
      Curve_division& cd = o.divisions[i];
      const std::string why = "a curve needs at least 1 division";
      if (v->is_integer()) {
        cd.n = as_int(*v, name, 1, max_count, why);
      } else if (v->is_table()) {
        check_keys(*v, name, {"n", "ratio"});
        if (!find_key(*v, "n")) throw Error("job key '" + name + ".n' is missing");
        get(*v, name, "n", cd.n, 1, max_count, why);
        get(*v, name, "ratio", cd.ratio, {1e-6, 1e6, false, false, ""},
            "the size of the last segment over the first; beyond 10^6 either way the smallest segment is "
            "below 10^-6 of the curve");
        cd.distribution = cd.ratio == 1.0 ? Distribution::uniform : Distribution::geometric;
      } else {
        throw Error("job key '" + name + "' must be an integer or { n = .., ratio = .. }");
      }
    }
  }
}

Vec2 read_point(const toml::value& v, const std::string& name) {
  if (!v.is_array() || v.as_array().size() != 2) throw Error("job key '" + name + "' must be [x, y]");
  const Range r = symmetric(max_length, "mm");
  return {checked(as_number(v.as_array()[0], name + "[0]"), name + "[0]", r),
          checked(as_number(v.as_array()[1], name + "[1]"), name + "[1]", r)};
}

void read_refinement(const toml::value& r, Refinement_spec& o) {
  check_keys(r, "refinement", {"contact", "rotation", "max_level", "area"});
  if (const auto* c = find_key(r, "contact")) {
    if (!c->is_string() || c->as_string().str != "pitch_point")
      throw Error("job key 'refinement.contact' must be \"pitch_point\" (or give refinement.rotation in degrees)");
  }
  if (const auto* rot = find_key(r, "rotation")) {
    if (find_key(r, "contact")) throw Error("job keys 'refinement.contact' and 'refinement.rotation' exclude each other");
    o.at_pitch_point = false;
    o.rotation_deg = checked(as_number(*rot, "refinement.rotation"), "refinement.rotation", symmetric(360.0, "deg"));
  }
  get(r, "refinement", "max_level", o.max_level, 0, 19);
  const auto* areas = find_key(r, "area");
  if (!areas) return;
  if (!areas->is_array()) throw Error("job key 'refinement.area' must be an array of tables ([[refinement.area]])");
  int i = 0;
  for (const auto& a : areas->as_array()) {
    const std::string where = "refinement.area[" + std::to_string(i++) + "]";
    check_keys(a, where, {"name", "base", "offset", "radius", "level", "curve", "t", "tooth", "centre", "polygon"});
    Area_spec s;
    s.name = "RA" + std::to_string(i);
    get(a, where, "name", s.name);
    std::string base = "Q";
    get(a, where, "base", base);
    if (base == "Q") s.base = Area_spec::Base::contact;
    else if (base == "T") s.base = Area_spec::Base::tension_fillet;
    else if (base == "C") s.base = Area_spec::Base::compression_fillet;
    else if (base == "curve") s.base = Area_spec::Base::curve_point;
    else if (base == "point") s.base = Area_spec::Base::point;
    else if (base == "polygon") s.base = Area_spec::Base::polygon;
    else throw Error("job key '" + where + ".base' = '" + base + "': use Q, T, C, curve, point or polygon");
    get(a, where, "offset", s.offset, symmetric(max_length, "mm"));
    get(a, where, "radius", s.radius, positive(max_length, "mm"));
    get(a, where, "level", s.level, 0, max_area_level, level_why);
    get(a, where, "curve", s.curve);
    get(a, where, "t", s.t, {0.0, 1.0, false, false, ""}, "t runs from 0 to 1 along the curve");
    get(a, where, "tooth", s.tooth, -max_teeth, max_teeth);
    if (const auto* c = find_key(a, "centre")) s.centre = read_point(*c, where + ".centre");
    if (const auto* p = find_key(a, "polygon")) {
      if (!p->is_array()) throw Error("job key '" + where + ".polygon' must be [[x, y], ...]");
      if (p->as_array().size() > max_polygon_points)
        throw Error("job key '" + where + ".polygon' has " + std::to_string(p->as_array().size()) +
                    " points, more than " + std::to_string(max_polygon_points) +
                    " (the refinement tests every element against every edge); give fewer points");
      int j = 0;
      for (const auto& q : p->as_array()) s.polygon.push_back(read_point(q, where + ".polygon[" + std::to_string(j++) + "]"));
    }
    if (s.base == Area_spec::Base::point && !find_key(a, "centre")) throw Error("job key '" + where + ".centre' is required with base = \"point\"");
    if (s.base == Area_spec::Base::curve_point && s.curve.empty()) throw Error("job key '" + where + ".curve' is required with base = \"curve\"");
    if (s.base == Area_spec::Base::polygon && s.polygon.size() < 3) throw Error("job key '" + where + ".polygon' needs at least 3 points");
    if (s.base != Area_spec::Base::polygon && !find_key(a, "radius")) throw Error("job key '" + where + ".radius' is required");
    if (!find_key(a, "level")) throw Error("job key '" + where + ".level' is required");
    o.areas.push_back(s);
  }
}

} // namespace

Job read_job(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw Error("job file '" + path + "' does not exist");
  if (std::filesystem::is_directory(status)) throw Error("job file '" + path + "' is a directory; give the .toml file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open job file '" + path + "': check its permissions");
  // Read at most max_job_bytes (a device or FIFO could stream without end).
  std::string text;
  {
    std::vector<char> buf(1 << 16);
    while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0) {
      text.append(buf.data(), static_cast<std::size_t>(in.gcount()));
      if (text.size() > max_job_bytes)
        throw Error("job file '" + path + "' is larger than " + std::to_string(max_job_bytes >> 20) +
                    " MiB; a job file holds a few tables of numbers");
    }
  }
  // Deep nesting crashes toml11's recursive parser: refused before parsing.
  if (const Too_deep deep = toml_too_deep(text, max_toml_nesting, max_toml_elements); deep.line > 0) {
    const bool many = std::string(deep.what).find("elements") != std::string::npos;
    throw Error("job file '" + path + "':" + std::to_string(deep.line) + ": " + deep.what +
                (many ? " are more than " + std::to_string(max_toml_elements) + " (toml11 reads them in quadratic time)"
                      : " nest deeper than " + std::to_string(max_toml_nesting) +
                            " levels; a job needs at most 3 (polygon = [[x, y], ...], refinement.area)"));
  }
  toml::value root;
  try {
    std::istringstream is(text);
    root = toml::parse(is, path);
  } catch (const std::exception& e) {
    throw Error("job file '" + path + "' is not valid TOML: " + std::string(e.what()));
  }
  Job job;
  job.path = path;
  const auto dir = std::filesystem::path(path).parent_path();
  try {
    check_keys(root, "", {"gear1", "gear2", "section", "pair", "material", "mesh", "refinement", "smoothing", "model"});
    const auto* g1 = find_key(root, "gear1");
    if (!g1) throw Error("job file '" + path + "' has no [gear1] table");
    job.gears.push_back(read_gear(*g1, "gear1", dir));
    if (const auto* g2 = find_key(root, "gear2")) job.gears.push_back(read_gear(*g2, "gear2", dir));
    if (const auto* s = find_key(root, "section")) {
      check_keys(*s, "section", {"teeth"});
      get(*s, "section", "teeth", job.section_teeth, 1, max_teeth);
    }
    if (const auto* p = find_key(root, "pair")) {
      check_keys(*p, "pair", {"centre_distance", "torque", "driving_flanks"});
      get(*p, "pair", "centre_distance", job.centre_distance, positive(max_length, "mm"));
      get(*p, "pair", "torque", job.torque, symmetric(1e9, "N m"));
      std::string flanks = "right";
      get(*p, "pair", "driving_flanks", flanks);
      job.driving_flanks = parse_driving_flanks(flanks, "job key 'pair.driving_flanks'");
    }
    if (const auto* m = find_key(root, "material")) {
      check_keys(*m, "material", {"youngs_modulus", "poisson_ratio"});
      get(*m, "material", "youngs_modulus", job.youngs_modulus, positive(1e7, "MPa"));
      get(*m, "material", "poisson_ratio", job.poisson_ratio, {-1.0, 0.5, true, true, ""},
          "plane strain needs -1 < nu < 0.5");
    }
    if (const auto* m = find_key(root, "mesh")) read_mesh(*m, job.seeding);
    if (const auto* r = find_key(root, "refinement")) read_refinement(*r, job.refinement);
    if (const auto* md = find_key(root, "model")) {
      check_keys(*md, "model", {"penalty", "overlap", "friction", "contact_radius", "contact_level", "contact_elements"});
      get(*md, "model", "penalty", job.model.penalty, positive(1e15, "MPa/mm"));
      get(*md, "model", "overlap", job.model.overlap, at_least_zero(1.0, "mm"),
          "the initial interference of the flanks, a fraction of the contact width");
      get(*md, "model", "friction", job.model.friction, at_least_zero(10.0, ""));
      get(*md, "model", "contact_radius", job.model.contact_radius, at_least_zero(max_length, "mm"));
      get(*md, "model", "contact_level", job.model.contact_level, 0, max_area_level, level_why);
      get(*md, "model", "contact_elements", job.model.contact_elements, 0, 100,
          "elements across the contact width; 0 turns it off");
    }
    // Smoothing is on unless the job says `sweeps = 0`: without it the template-1 pieces keep
    // the patch map's centres, which on random designs made 13 of the 14 meshes above f_O 10
    // (README, "Mesh quality"). A job without [smoothing] gets the default smoothing.
    job.smoothing_enabled = true;
    if (const auto* sm = find_key(root, "smoothing")) {
      check_keys(*sm, "smoothing", {"sweeps", "tolerance", "boundary", "power", "relaxation", "global_steps", "global_tolerance"});
      get(*sm, "smoothing", "sweeps", job.smoothing.sweeps, 0, max_sweeps,
          "each sweep moves every free node once; the paper uses 10");
      get(*sm, "smoothing", "tolerance", job.smoothing.tolerance, at_least_zero(1.0, ""),
          "a fraction of the element size");
      get(*sm, "smoothing", "power", job.smoothing.power, 1, 16,
          "the node's objective is the mean of f_O^power over its elements; 1 is the paper's average");
      get(*sm, "smoothing", "relaxation", job.smoothing.relaxation, at_least_zero(2.0, ""),
          "0 is automatic (1.7 with power >= 2, 1 with power 1), else within [1, 2)");
      get(*sm, "smoothing", "global_steps", job.smoothing.global_steps, 0, max_sweeps,
          "L-BFGS steps after the sweeps (power >= 2); 0 turns the global phase off");
      get(*sm, "smoothing", "global_tolerance", job.smoothing.global_tolerance, at_least_zero(1.0, ""),
          "a fraction of the objective over ten steps");
      std::string b = job.smoothing.boundary == Boundary_motion::slide ? "slide" : "fixed";
      get(*sm, "smoothing", "boundary", b);
      if (b == "fixed") job.smoothing.boundary = Boundary_motion::fixed;
      else if (b == "slide") job.smoothing.boundary = Boundary_motion::slide;
      else throw Error("job key 'smoothing.boundary' = '" + b + "': use \"fixed\" or \"slide\"");
    }
    check_job(job); // the defaults and what was read, as for a job built in code
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  } catch (const std::exception& e) {
    throw Error(path + ": " + e.what());
  }
  return job;
}

Tooth make_tooth(const Job& job, int gear) {
  if (gear < 1 || gear > static_cast<int>(job.gears.size()))
    throw Error("gear " + std::to_string(gear) + " is not in the job '" + job.path + "' (it has " +
                std::to_string(job.gears.size()) + " gear" + (job.gears.size() == 1 ? "" : "s") + ")");
  try {
    check_job(job); // a Job built in code gets the reader's checks
  } catch (const Error& e) {
    throw Error(job.path.empty() ? std::string(e.what()) : job.path + ": " + e.what());
  }
  const Gear_spec& g = job.gears[gear - 1];
  // The message names the gear: a pair's stages build both teeth, so an error about gear 1 can
  // come up while gear 2 is meshed.
  try {
    if (g.from_points) {
      Profile_points pts = read_profile_csv(g.profile_csv);
      if (g.mirror_points) {
        // The tooth is built once from the points as the file gives them, so that an error names
        // the file's own curves (its left_fillet, not the mirror image's right_fillet); the
        // checks are symmetric, so what the mirror would refuse is refused here.
        (void)make_profile_tooth(pts, g.profile);
        pts = mirrored_profile_points(pts);
      }
      return make_profile_tooth(pts, g.profile);
    }
    return make_rack_tooth(g.rack);
  } catch (const Error& e) {
    throw Error("gear " + std::to_string(gear) + ": " + e.what());
  }
}

} // namespace gearquad
