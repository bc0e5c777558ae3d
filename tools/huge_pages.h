// Large meshes live in arrays of hundreds of megabytes; touching them page by page dominates
// the run time on machines where page faults are slow (15 us each on our VMs). glibc can back
// malloc's large blocks with transparent huge pages (tunable glibc.malloc.hugetlb=1, glibc
// >= 2.35), but only from the environment at start-up: so the program re-executes itself once
// with the tunable set. GEARQUAD_NO_HUGEPAGES=1 turns this off.
#pragma once
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace gearquad::cli {

// The commands whose meshes a finite element solver takes (model, solve, cycle) and geometry are
// small: CalculiX needs about 6 s for the paper's 2 x 2319 elements, so a model of 10^5 elements
// is already far beyond what is solved. For them the re-execution (a second start-up) and the
// tunable (2 MB pages for every small heap: each thread's first touch zeroes a huge page) cost
// more than they save: `gearquad model data/paper_pair.toml` 124 -> 110 ms wall and 87.7 -> 83.4 ms
// CPU without them (medians of 20 alternating runs at load average 3.5-4.8).
inline bool command_wants_huge_pages(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.empty() || a[0] == '-') continue;
    return !(a == "model" || a == "solve" || a == "cycle" || a == "geometry");
  }
  return true;
}

inline void reexec_with_huge_pages(char** argv) {
  if (std::getenv("GEARQUAD_NO_HUGEPAGES")) return;
  const char* t = std::getenv("GLIBC_TUNABLES");
  std::string s = t ? t : "";
  if (s.find("glibc.malloc.hugetlb") != std::string::npos) return; // already set (or re-executed)
  s = s.empty() ? "glibc.malloc.hugetlb=1" : s + ":glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", s.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv); // returns only on failure: then run as we are
}

inline void reexec_with_huge_pages(int argc, char** argv) {
  if (command_wants_huge_pages(argc, argv)) reexec_with_huge_pages(argv);
}

} // namespace gearquad::cli
