// Internal: reading and checking the numbers of a job file (src/job/): key checks, the TOML
// pre-scan that refuses inputs toml11 cannot parse safely, typed getters with ranges, limits.
#pragma once
#include "gearquad/error.h"
#include "gearquad/job.h"

#include <toml.hpp>


#include <toml.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <vector>

namespace gearquad::detail {

using Table = toml::value;

inline void check_keys(const toml::value& t, const std::string& where, const std::set<std::string>& allowed) {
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
inline Too_deep toml_too_deep(const std::string& s, int limit, std::size_t max_elements) {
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

inline const toml::value* find_key(const toml::value& t, const std::string& key) {
  const auto& tab = t.as_table();
  const auto it = tab.find(key);
  return it == tab.end() ? nullptr : &it->second;
}

// The shortest text that reads back as v ("inf", "nan" for those).
inline std::string show(double v) {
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
inline Range positive(double hi, const char* unit) { return {0.0, hi, true, false, unit}; }
inline Range at_least_zero(double hi, const char* unit) { return {0.0, hi, false, false, unit}; }
inline Range symmetric(double m, const char* unit) { return {-m, m, false, false, unit}; }

inline double as_number(const toml::value& v, const std::string& name) {
  double x;
  if (v.is_floating()) x = v.as_floating();
  else if (v.is_integer()) x = static_cast<double>(v.as_integer());
  else throw Error("job key '" + name + "' must be a number");
  if (!std::isfinite(x)) throw Error("job key '" + name + "' = " + show(x) + ": must be a finite number");
  return x;
}

inline double checked(double x, const std::string& name, const Range& r, const std::string& why = "") {
  if (!r.contains(x))
    throw Error("job key '" + name + "' = " + show(x) + ": must lie in " + r.text() + (why.empty() ? "" : "; " + why));
  return x;
}

inline void get(const toml::value& t, const std::string& where, const std::string& key, double& out, const Range& r,
         const std::string& why = "") {
  if (const auto* v = find_key(t, key)) out = checked(as_number(*v, where + "." + key), where + "." + key, r, why);
}

// An integer in [lo, hi]; TOML integers are 64-bit, so values that do not fit are refused
// here instead of being truncated (teeth = 4294967326 was read as 30).
inline int as_int(const toml::value& v, const std::string& name, long long lo, long long hi, const std::string& why = "") {
  if (!v.is_integer()) throw Error("job key '" + name + "' must be an integer");
  const long long x = v.as_integer();
  if (x < lo || x > hi)
    throw Error("job key '" + name + "' = " + std::to_string(x) + ": give an integer from " + std::to_string(lo) +
                " to " + std::to_string(hi) + (why.empty() ? "" : "; " + why));
  return static_cast<int>(x);
}

inline void get(const toml::value& t, const std::string& where, const std::string& key, int& out, long long lo, long long hi,
         const std::string& why = "") {
  if (const auto* v = find_key(t, key)) out = as_int(*v, where + "." + key, lo, hi, why);
}

inline void get(const toml::value& t, const std::string& where, const std::string& key, std::string& out) {
  if (const auto* v = find_key(t, key)) {
    if (!v->is_string()) throw Error("job key '" + where + "." + key + "' must be a string");
    out = v->as_string().str;
  }
}

// A number, or [left, right] for asymmetric teeth.
inline void get_per_flank(const toml::value& t, const std::string& where, const std::string& key, double& left, double& right,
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

inline void check_int(long long x, const std::string& name, long long lo, long long hi, const std::string& why = "") {
  if (x < lo || x > hi)
    throw Error("job key '" + name + "' = " + std::to_string(x) + ": give an integer from " + std::to_string(lo) +
                " to " + std::to_string(hi) + (why.empty() ? "" : "; " + why));
}

inline void check_number(double x, const std::string& name, const Range& r, const std::string& why = "") {
  if (!std::isfinite(x)) throw Error("job key '" + name + "' = " + show(x) + ": must be a finite number");
  checked(x, name, r, why);
}

} // namespace gearquad::detail
