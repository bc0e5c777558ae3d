// Internal: number formatting shared by the writers.
#pragma once
#include "gearquad/writers.h"

#include <charconv>
#include <string>

namespace gearquad::detail {

/// The shortest decimal form that reads back to the same double (std::to_chars).
inline char* shortest(char* p, double v) { return std::to_chars(p, p + 32, v).ptr; }
inline std::string g17(double v) {
  char b[32];
  return std::string(b, shortest(b, v));
}
template <class I> char* integer(char* p, I v) { return std::to_chars(p, p + 24, v).ptr; }
/// Fixed-point with `decimals` digits after the point, as printf's %.Nf.
inline char* fixed(char* p, double v, int decimals) {
  return std::to_chars(p, p + 64, v, std::chars_format::fixed, decimals).ptr;
}

/// Writes numbers into a Sink without temporary strings.
struct Text {
  Sink& s;
  Text& operator<<(std::string_view t) { s.write(t); return *this; }
  Text& operator<<(char c) { s.put(c); return *this; }
  Text& num(double v) { char* p = s.reserve(32); s.advance(shortest(p, v)); return *this; }
  template <class I> Text& i(I v) { char* p = s.reserve(24); s.advance(integer(p, v)); return *this; }
};

} // namespace gearquad::detail
