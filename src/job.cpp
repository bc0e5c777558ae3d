#include "gearquad/job.h"
#include "gearquad/error.h"

#include <toml.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <vector>

namespace gearquad {
namespace {

using Table = toml::value;

void check_keys(const toml::value& t, const std::string& where, const std::set<std::string>& allowed) {
  if (!t.is_table()) throw Error("job key '" + where + "' must be a table");
  for (const auto& kv : t.as_table())
    if (!allowed.count(kv.first)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw Error("unknown job key '" + (where.empty() ? "" : where + ".") + kv.first + "'; allowed here: " + list);
    }
}

constexpr std::size_t max_job_bytes = std::size_t(16) << 20;
constexpr int max_toml_nesting = 64;
constexpr std::size_t max_toml_elements = 4096; // per array or inline table: toml11 reads them in quadratic time

// Where a TOML text nests deeper than `limit` or holds an array or inline table of more than
// `max_elements`: the 1-based line and what (0 and nullptr when it does not). toml11 takes
// quadratic time in the elements (10^5 integers in one array: half a minute). toml11's parser recurses once per nested array or inline table and once
// per part of a dotted key, so deep nesting overflows its stack (a crash) and long dotted
// keys take minutes; both are found here, outside strings and comments: brackets and braces
// (table headers count too, at most 2), and the dots of one key (a.b.c, in a key/value line, a
// table header or an inline table). Malformed text is left to the parser's own message.
struct Too_deep { int line = 0; const char* what = nullptr; };
Too_deep toml_too_deep(const std::string& s, int limit, std::size_t max_elements) {
  int depth = 0, line = 1, dots = 0;
  bool in_key = true;            // reading a key: at the start of a line, in a header, after '{' or ','
  std::vector<char> open;        // '[' or '{' of the values being read
  std::vector<std::size_t> commas; // beside open: the separators read so far
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      if (open.empty()) { in_key = true; dots = 0; }
      continue;
    }
    if (c == '#') { // comment to the end of the line
      while (i + 1 < n && s[i + 1] != '\n') ++i;
      continue;
    }
    if (c == '"' || c == '\'') {
      const bool multi = i + 2 < n && s[i + 1] == c && s[i + 2] == c;
      const bool basic = c == '"';
      i += multi ? 3 : 1;
      for (; i < n; ++i) {
        if (s[i] == '\n') {
          ++line;
          if (!multi) break; // an unterminated one-line string: the parser reports it
        }
        if (basic && s[i] == '\\') { if (i + 1 < n && s[i + 1] == '\n') ++line; ++i; continue; }
        if (s[i] == c && (!multi || (i + 2 < n && s[i + 1] == c && s[i + 2] == c))) {
          if (multi) { i += 2; while (i + 1 < n && s[i + 1] == c) ++i; } // up to two quotes may end the content
          break;
        }
      }
      continue;
    }
    if (c == '[' || c == '{') {
      if (++depth > limit) return {line, "arrays and inline tables"};
      if (in_key && c == '[' && open.empty()) continue; // a table header: its key follows
      open.push_back(c);
      commas.push_back(0);
      if (c == '{') { in_key = true; dots = 0; }
    } else if (c == ']' || c == '}') {
      if (depth > 0) --depth;
      if (!open.empty()) { open.pop_back(); commas.pop_back(); }
    } else if (c == '=' && in_key) {
      in_key = false;
    } else if (c == ',' && !open.empty()) {
      if (++commas.back() >= max_elements) return {line, "the elements of one array or inline table"};
      if (open.back() == '{') { in_key = true; dots = 0; }
    } else if (c == '.' && in_key) {
      if (++dots >= limit) return {line, "the parts of a dotted key"};
    }
  }
  return {};
}

const toml::value* find_key(const toml::value& t, const std::string& key) {
  const auto& tab = t.as_table();
  const auto it = tab.find(key);
  return it == tab.end() ? nullptr : &it->second;
}

// The shortest text that reads back as v ("inf", "nan" for those).
std::string show(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

// The range a number read from the job must lie in: [lo, hi], an end open when *_open.
struct Range {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  const char* unit = "";
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); // false for nan
  }
  std::string text() const {
    std::string t = std::string(lo_open ? "(" : "[") + show(lo) + ", " + show(hi) + (hi_open ? ")" : "]");
    if (*unit) t += std::string(" ") + unit;
    return t;
  }
};
constexpr double inf = std::numeric_limits<double>::infinity();
Range positive(double hi, const char* unit) { return {0.0, hi, true, false, unit}; }
Range at_least_zero(double hi, const char* unit) { return {0.0, hi, false, false, unit}; }
Range symmetric(double m, const char* unit) { return {-m, m, false, false, unit}; }

double as_number(const toml::value& v, const std::string& name) {
  double x;
  if (v.is_floating()) x = v.as_floating();
  else if (v.is_integer()) x = static_cast<double>(v.as_integer());
  else throw Error("job key '" + name + "' must be a number");
  if (!std::isfinite(x)) throw Error("job key '" + name + "' = " + show(x) + ": must be a finite number");
  return x;
}

double checked(double x, const std::string& name, const Range& r, const std::string& why = "") {
  if (!r.contains(x))
    throw Error("job key '" + name + "' = " + show(x) + ": must lie in " + r.text() + (why.empty() ? "" : "; " + why));
  return x;
}

void get(const toml::value& t, const std::string& where, const std::string& key, double& out, const Range& r,
         const std::string& why = "") {
  if (const auto* v = find_key(t, key)) out = checked(as_number(*v, where + "." + key), where + "." + key, r, why);
}

// An integer in [lo, hi]; TOML integers are 64-bit, so values that do not fit are refused
// here instead of being truncated (teeth = 4294967326 was read as 30).
int as_int(const toml::value& v, const std::string& name, long long lo, long long hi, const std::string& why = "") {
  if (!v.is_integer()) throw Error("job key '" + name + "' must be an integer");
  const long long x = v.as_integer();
  if (x < lo || x > hi)
    throw Error("job key '" + name + "' = " + std::to_string(x) + ": give an integer from " + std::to_string(lo) +
                " to " + std::to_string(hi) + (why.empty() ? "" : "; " + why));
  return static_cast<int>(x);
}

void get(const toml::value& t, const std::string& where, const std::string& key, int& out, long long lo, long long hi,
         const std::string& why = "") {
  if (const auto* v = find_key(t, key)) out = as_int(*v, where + "." + key, lo, hi, why);
}

void get(const toml::value& t, const std::string& where, const std::string& key, std::string& out) {
  if (const auto* v = find_key(t, key)) {
    if (!v->is_string()) throw Error("job key '" + where + "." + key + "' must be a string");
    out = v->as_string().str;
  }
}

// A number, or [left, right] for asymmetric teeth.
void get_per_flank(const toml::value& t, const std::string& where, const std::string& key, double& left, double& right,
                   const Range& r) {
  const auto* v = find_key(t, key);
  if (!v) return;
  const std::string name = where + "." + key;
  if (v->is_array()) {
    const auto& a = v->as_array();
    if (a.size() != 2) throw Error("job key '" + name + "' must be a number or [left, right]");
    left = checked(as_number(a[0], name + "[0]"), name + "[0]", r);
    right = checked(as_number(a[1], name + "[1]"), name + "[1]", r);
  } else {
    left = right = checked(as_number(*v, name), name, r);
  }
}

// Bounds of the job's numbers. Lengths in mm; the bounds are far beyond any gear (a 10 m
// module) and keep every derived number finite; the geometry checks the real limits (pointed
// teeth, fillets, ...) with its own messages.
constexpr double max_length = 1e6;                  // mm
constexpr long long max_teeth = 100000;
constexpr long long max_count = 100000;             // nseg, divisions (the seeding refuses meshes too large for memory)
constexpr int max_area_level = 10;                  // each level halves the element size: 1/1024 of the base element
constexpr int max_sweeps = 10000;
constexpr std::size_t max_polygon_points = 4096;
const std::string level_why = "each level halves the element size (level 10: 1/1024 of the base element); "
                              "for finer elements raise mesh.nseg";

Gear_spec read_gear(const toml::value& g, const std::string& where, const std::filesystem::path& dir) {
  Gear_spec s;
  if (find_key(g, "profile_csv")) {
    check_keys(g, where, {"profile_csv", "teeth", "rim_inner_radius", "facewidth"});
    s.from_points = true;
    get(g, where, "profile_csv", s.profile_csv);
    const std::filesystem::path p(s.profile_csv);
    if (p.is_relative()) s.profile_csv = (dir / p).lexically_normal().string();
    get(g, where, "teeth", s.profile.teeth, 1, max_teeth);
    get(g, where, "rim_inner_radius", s.profile.rim_inner_radius, at_least_zero(max_length, "mm"), "0 picks the default");
    get(g, where, "facewidth", s.facewidth, positive(max_length, "mm"));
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

void check_int(long long x, const std::string& name, long long lo, long long hi, const std::string& why = "") {
  if (x < lo || x > hi)
    throw Error("job key '" + name + "' = " + std::to_string(x) + ": give an integer from " + std::to_string(lo) +
                " to " + std::to_string(hi) + (why.empty() ? "" : "; " + why));
}

void check_number(double x, const std::string& name, const Range& r, const std::string& why = "") {
  if (!std::isfinite(x)) throw Error("job key '" + name + "' = " + show(x) + ": must be a finite number");
  checked(x, name, r, why);
}

} // namespace

void check_job(const Job& job) {
  for (std::size_t k = 0; k < job.gears.size(); ++k) {
    const Gear_spec& g = job.gears[k];
    const std::string w = "gear" + std::to_string(k + 1) + ".";
    check_number(g.facewidth, w + "facewidth", positive(max_length, "mm"));
    if (g.from_points) {
      check_int(g.profile.teeth, w + "teeth", 1, max_teeth);
      check_number(g.profile.rim_inner_radius, w + "rim_inner_radius", at_least_zero(max_length, "mm"), "0 picks the default");
      continue;
    }
    const Rack_gear_params& r = g.rack;
    check_number(r.module, w + "module", positive(1e4, "mm"));
    check_int(r.teeth, w + "teeth", 1, max_teeth);
    for (int f = 0; f < 2; ++f) {
      const std::string i = "[" + std::to_string(f) + "]";
      check_number(r.flank[f].pressure_angle_deg, w + "pressure_angle" + i, {0.0, 90.0, true, true, "deg"});
      check_number(r.flank[f].fillet_radius_coef, w + "fillet_radius_coef" + i, at_least_zero(100.0, "x module"));
    }
    check_number(r.addendum_coef, w + "addendum_coef", positive(100.0, "x module"));
    check_number(r.dedendum_coef, w + "dedendum_coef", positive(100.0, "x module"));
    check_number(r.profile_shift, w + "profile_shift", symmetric(100.0, "x module"));
    check_number(r.thinning, w + "thinning", at_least_zero(max_length, "mm"));
    check_number(r.rim_inner_radius, w + "rim_inner_radius", at_least_zero(max_length, "mm"), "0 picks the default");
    check_number(r.min_rim_thickness_coef, w + "min_rim_thickness_coef", at_least_zero(100.0, "x module"));
  }
  check_int(job.section_teeth, "section.teeth", 1, max_teeth);
  check_number(job.centre_distance, "pair.centre_distance", at_least_zero(max_length, "mm"), "0 when there is no pair");
  check_number(job.torque, "pair.torque", symmetric(1e9, "N m"));
  check_number(job.youngs_modulus, "material.youngs_modulus", positive(1e7, "MPa"));
  check_number(job.poisson_ratio, "material.poisson_ratio", {-1.0, 0.5, true, true, ""}, "plane strain needs -1 < nu < 0.5");
  const Seeding_options& so = job.seeding;
  if (so.explicit_divisions) {
    for (int c = 1; c <= 23; ++c) {
      const std::string name = "mesh.divisions.n" + std::to_string(c);
      check_int(so.divisions[c].n, name, 1, max_count, "a curve needs at least 1 division");
      if (so.divisions[c].distribution == Distribution::geometric)
        check_number(so.divisions[c].ratio, name + ".ratio", {1e-6, 1e6, false, false, ""});
    }
  } else {
    check_int(so.nseg, "mesh.nseg", 1, max_count);
    const auto& k = so.counts_per_nseg;
    for (auto [key, n] : {std::pair<const char*, int>{"II", k.II}, {"III", k.III}, {"IV", k.IV}, {"V", k.V}})
      check_int(n, std::string("mesh.counts_per_nseg.") + key, 0, max_count, "0 for the progression's count");
  }
  const Refinement_spec& rs = job.refinement;
  check_number(rs.rotation_deg, "refinement.rotation", symmetric(360.0, "deg"));
  check_int(rs.max_level, "refinement.max_level", 0, 19);
  for (std::size_t i = 0; i < rs.areas.size(); ++i) {
    const Area_spec& a = rs.areas[i];
    const std::string w = "refinement.area[" + std::to_string(i) + "].";
    check_number(a.offset, w + "offset", symmetric(max_length, "mm"));
    if (a.base != Area_spec::Base::polygon) check_number(a.radius, w + "radius", positive(max_length, "mm"));
    check_int(a.level, w + "level", 0, max_area_level, level_why);
    check_number(a.t, w + "t", {0.0, 1.0, false, false, ""}, "t runs from 0 to 1 along the curve");
    check_int(a.tooth, w + "tooth", -max_teeth, max_teeth);
    check_number(a.centre.x, w + "centre[0]", symmetric(max_length, "mm"));
    check_number(a.centre.y, w + "centre[1]", symmetric(max_length, "mm"));
    if (a.polygon.size() > max_polygon_points)
      throw Error("job key '" + w + "polygon' has " + std::to_string(a.polygon.size()) + " points, more than " +
                  std::to_string(max_polygon_points) + "; give fewer points");
    for (std::size_t j = 0; j < a.polygon.size(); ++j) {
      check_number(a.polygon[j].x, w + "polygon[" + std::to_string(j) + "][0]", symmetric(max_length, "mm"));
      check_number(a.polygon[j].y, w + "polygon[" + std::to_string(j) + "][1]", symmetric(max_length, "mm"));
    }
  }
  check_int(job.smoothing.sweeps, "smoothing.sweeps", 0, max_sweeps, "each sweep moves every free node once; the paper uses 10");
  check_number(job.smoothing.tolerance, "smoothing.tolerance", at_least_zero(1.0, ""), "a fraction of the element size");
  const Model_spec& m = job.model;
  check_number(m.penalty, "model.penalty", positive(1e15, "MPa/mm"));
  check_number(m.overlap, "model.overlap", at_least_zero(1.0, "mm"));
  check_number(m.friction, "model.friction", at_least_zero(10.0, ""));
  check_number(m.contact_radius, "model.contact_radius", at_least_zero(max_length, "mm"));
  check_int(m.contact_level, "model.contact_level", 0, max_area_level, level_why);
  check_int(m.contact_elements, "model.contact_elements", 0, 100, "elements across the contact width; 0 turns it off");
}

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
      check_keys(*p, "pair", {"centre_distance", "torque"});
      get(*p, "pair", "centre_distance", job.centre_distance, positive(max_length, "mm"));
      get(*p, "pair", "torque", job.torque, symmetric(1e9, "N m"));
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
    if (const auto* sm = find_key(root, "smoothing")) {
      check_keys(*sm, "smoothing", {"sweeps", "tolerance", "boundary"});
      job.smoothing_enabled = true;
      get(*sm, "smoothing", "sweeps", job.smoothing.sweeps, 0, max_sweeps,
          "each sweep moves every free node once; the paper uses 10");
      get(*sm, "smoothing", "tolerance", job.smoothing.tolerance, at_least_zero(1.0, ""),
          "a fraction of the element size");
      std::string b = "fixed";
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
    if (g.from_points) return make_profile_tooth(read_profile_csv(g.profile_csv), g.profile);
    return make_rack_tooth(g.rack);
  } catch (const Error& e) {
    throw Error("gear " + std::to_string(gear) + ": " + e.what());
  }
}

} // namespace gearquad
