// Reading ccx's output as it runs (progress) and after a failure (the likely cause), calculix.h.
#include "gearquad/calculix.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace gearquad {
namespace {

bool starts_with(const std::string& l, const char* p) {
  const std::size_t b = l.find_first_not_of(' ');
  return b != std::string::npos && l.compare(b, std::string(p).size(), p) == 0;
}

// The number after `key` on the line, as written.
std::string after(const std::string& l, const char* key) {
  const std::size_t p = l.find(key);
  if (p == std::string::npos) return "";
  std::istringstream ss(l.substr(p + std::string(key).size()));
  std::string v;
  ss >> v;
  return v;
}

std::string short_number(const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (end == v.c_str()) return v;
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

// Whether any iteration formed contact elements ("Number of contact spring elements=N", N > 0).
bool has_nonzero_springs(const std::string& log) {
  const std::string key = "Number of contact spring elements=";
  for (std::size_t p = log.find(key); p != std::string::npos; p = log.find(key, p + 1))
    if (std::atoi(log.c_str() + p + key.size()) > 0) return true;
  return false;
}

} // namespace

std::optional<std::string> Ccx_progress::feed(const std::string& line) {
  if (starts_with(line, "increment ") && line.find("attempt") != std::string::npos) {
    std::istringstream ss(line);
    std::string w, a;
    ss >> w >> increment_ >> a >> attempt_;
    iteration_ = 0;
    return std::nullopt;
  }
  if (starts_with(line, "actual step time=")) { step_time_ = short_number(after(line, "=")); return std::nullopt; }
  if (starts_with(line, "iteration ")) { iteration_ = std::atoi(after(line, "iteration").c_str()); return std::nullopt; }
  const std::string head = "increment " + std::to_string(increment_) + " (attempt " + std::to_string(attempt_) + "): step time " +
                           step_time_ + " of 1, ";
  if (starts_with(line, "convergence"))
    return head + "converged in " + std::to_string(iteration_) + " iteration" + (iteration_ == 1 ? "" : "s");
  if (line.find("increment size is decreased") != std::string::npos || line.find("too many cutbacks") != std::string::npos ||
      starts_with(line, "divergence")) {
    std::string what = line.substr(line.find_first_not_of(' '));
    return head + "iteration " + std::to_string(iteration_) + ": " + what;
  }
  return std::nullopt;
}

std::string ccx_failure_hint(const std::string& log) {
  const auto has = [&](const char* s) { return log.find(s) != std::string::npos; };
  // The first *ERROR line, as ccx wrote it.
  if (const std::size_t e = log.find("*ERROR"); e != std::string::npos) {
    const std::size_t end = log.find("\n\n", e);
    std::string msg = log.substr(e, end == std::string::npos ? std::string::npos : end - e);
    for (char& c : msg) if (c == '\n') c = ' ';
    if (msg.find("nonpositive jacobian") != std::string::npos)
      return "an element is inverted or degenerate (" + msg + "): check both meshes (gearquad quality)";
    if (msg.find("singular") == std::string::npos && msg.find("cutback") == std::string::npos)
      return "ccx rejected the input or stopped with an error: " + msg;
  }
  const bool converged_once = has("\n convergence");
  // No contact element was ever formed: the flanks were apart at the start and stayed so.
  const bool no_springs = has("Number of contact spring elements=0") && !has_nonzero_springs(log);
  if (no_springs && !converged_once)
    return "no contact closed at the start: the flanks are apart (CalculiX formed no contact element), so gear 1 "
           "turns freely; give the flanks an initial overlap ([model] overlap, e.g. 5e-4 mm) or check the position "
           "and the centre distance";
  if (has("singular")) {
    if (!converged_once)
      return "no contact closed at the start: with the flanks apart gear 1 is free to turn (rigid-body motion, singular "
             "matrix); give the flanks an initial overlap ([model] overlap, e.g. 5e-4 mm) or check the contact position";
    return "a singular matrix after the contact had closed: rigid-body motion, a contact opened under load or a body is "
           "not held; check the contacts and the supports";
  }
  if (has("too many cutbacks")) {
    if (!converged_once)
      return "too many cutbacks before the first increment converged: the contact did not close or is too coarse to "
             "carry the load; check the initial overlap ([model] overlap) and refine the contact ([model] contact_elements "
             "or contact_level)";
    return "too many cutbacks: the contact is too coarse for the load or opens; refine the contact ([model] "
           "contact_elements or contact_level)";
  }
  if (no_springs) return "no contact elements were formed: the contact surfaces do not face each other";
  if (!has("Job finished")) return "ccx stopped before the end of the job (killed, out of memory or a crash)";
  return "unknown: see the log";
}

} // namespace gearquad
