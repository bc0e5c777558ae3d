// Internal: the few CGAL calls whose signature changed between CGAL 5.5 and CGAL 6.
//   Surface_mesh::property_map<I, T>(name) returns std::pair<map, bool> in CGAL 5 and
//   std::optional<map> in CGAL 6; find_property hides the difference.
//   CGAL::intersection returns boost::optional<boost::variant<...>> in CGAL 5 and
//   std::optional<std::variant<...>> in CGAL 6; get_if reads either.
#pragma once
#include <CGAL/version_macros.h>

#include <optional>
#include <string>
#if CGAL_VERSION_MAJOR >= 6
#include <variant>
#else
#include <boost/variant/get.hpp>
#endif

namespace gearquad::detail {

template <class I, class T, class Surface_mesh>
std::optional<typename Surface_mesh::template Property_map<I, T>> find_property(const Surface_mesh& m,
                                                                               const std::string& name) {
#if CGAL_VERSION_MAJOR >= 6
  return m.template property_map<I, T>(name);
#else
  const auto found = m.template property_map<I, T>(name);
  if (!found.second) return std::nullopt;
  return found.first;
#endif
}

template <class I, class T, class Surface_mesh>
typename Surface_mesh::template Property_map<I, T> add_property(Surface_mesh& m, const std::string& name,
                                                                const T& value = T()) {
  // add_property_map returns (map, created) in both CGAL 5.5 and CGAL 6.
  return m.template add_property_map<I, T>(name, value).first;
}

/// The alternative T of an intersection result's variant, or nullptr.
template <class T, class Variant>
const T* get_if(const Variant& v) {
#if CGAL_VERSION_MAJOR >= 6
  return std::get_if<T>(&v);
#else
  return boost::get<T>(&v);
#endif
}

} // namespace gearquad::detail
