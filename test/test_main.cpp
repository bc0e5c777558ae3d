// The tests' main: Catch2's, plus ctest's skip status for tests that need a program that is
// not installed. Catch2 v2 has no SKIP: a test tagged [ccx] run on its own (as ctest runs each
// discovered test) when `ccx` is not on the PATH exits with code 77, which test/CMakeLists.txt
// declares as SKIP_RETURN_CODE, so ctest reports it "Skipped" instead of "Passed".
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstdlib>
#include <iostream>
#include <string>
#include <unistd.h>

namespace {

constexpr int skip_return_code = 77;

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string dirs = path;
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    if (::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

bool tagged(const Catch::TestCase& t, const std::string& tag) {
  for (const auto& s : t.getTestCaseInfo().lcaseTags)
    if (s == tag) return true;
  return false;
}

} // namespace

int main(int argc, char* argv[]) {
  Catch::Session session;
  if (const int rc = session.applyCommandLine(argc, argv)) return rc;
  Catch::Config& config = session.config();
  if (!config.listTestNamesOnly() && !config.listTests() && !config.listTags() && !config.listReporters() &&
      !on_path("ccx")) {
    const auto selected = Catch::filterTests(Catch::getAllTestCasesSorted(config), config.testSpec(), config);
    bool all_need_ccx = !selected.empty();
    for (const auto& t : selected) all_need_ccx = all_need_ccx && tagged(t, "ccx");
    if (all_need_ccx) {
      std::cout << "skipped: the selected test needs CalculiX's `ccx`, which is not on the PATH "
                   "(apt-get install calculix-ccx)\n";
      return skip_return_code;
    }
  }
  return session.run();
}
