// Running CalculiX without a shell, and its .frd/.dat readers (calculix.h).
#include "gearquad/calculix.h"
#include "gearquad/error.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

extern char** environ;

namespace gearquad {
namespace {

bool executable(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

// The program's path: itself when it names a path, else the first executable on PATH.
std::string resolve(const std::string& program) {
  if (program.find('/') != std::string::npos) return executable(program) ? program : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string d;
  while (std::getline(dirs, d, ':')) {
    const std::string p = (d.empty() ? std::string(".") : d) + "/" + program;
    if (executable(p)) return p;
  }
  return "";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

} // namespace

bool ccx_available(const Ccx_options& o) { return !resolve(o.program).empty(); }

void require_ccx(const Ccx_options& o) {
  if (ccx_available(o)) return;
  if (o.program == "ccx")
    throw Error("CalculiX (ccx) is not installed: install Debian's package calculix-ccx (apt-get install calculix-ccx)");
  throw Error("the CalculiX program '" + o.program + "' was not found or is not executable");
}

std::string run_ccx(const std::string& dir, const std::string& job, const Ccx_options& o) {
  require_ccx(o);
  const std::string exe = resolve(o.program);
  if (o.threads < 1 || o.threads > 1024) throw Error("ccx threads = " + std::to_string(o.threads) + ": use 1..1024");
  const std::string log_path = dir + "/ccx.log";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addchdir_np(&fa, dir.c_str());
  posix_spawn_file_actions_addopen(&fa, 1, "ccx.log", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  // The environment with the thread counts set (CalculiX reads both).
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0 && std::strncmp(*e, "CCX_NPROC_EQUATION_SOLVER=", 26) != 0)
      env.emplace_back(*e);
  env.push_back("OMP_NUM_THREADS=" + std::to_string(o.threads));
  env.push_back("CCX_NPROC_EQUATION_SOLVER=" + std::to_string(o.threads));
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::string a0 = exe, a1 = "-i", a2 = job;
  char* argv[] = {a0.data(), a1.data(), a2.data(), nullptr};
  pid_t pid = 0;
  const int err = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv, envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (err != 0) throw Error("cannot start " + exe + " in '" + dir + "': " + std::strerror(err));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw Error("lost the CalculiX process: " + std::string(std::strerror(errno)));
  const std::string log = slurp(log_path);
  const std::string tail = log.size() > 600 ? log.substr(log.size() - 600) : log;
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok || log.find("*ERROR") != std::string::npos || log.find("Job finished") == std::string::npos)
    throw Error("CalculiX failed on " + dir + "/" + job + ".inp (see ccx.log): ..." + tail);
  return log;
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read " + path);
  std::vector<std::string> lines;
  std::string l;
  while (std::getline(in, l)) lines.push_back(l);
  return lines;
}

std::map<std::size_t, std::vector<double>> frd_block(const std::vector<std::string>& lines, const std::string& name) {
  std::size_t start = std::string::npos;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind(" -4  " + name, 0) == 0) start = i;
  if (start == std::string::npos) throw Error("CalculiX results have no " + name + " block");
  std::map<std::size_t, std::vector<double>> out;
  for (std::size_t i = start + 1; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.rfind(" -3", 0) == 0) break;
    if (l.rfind(" -1", 0) != 0 || l.size() < 25) continue;
    try {
      const std::size_t id = std::stoul(l.substr(3, 10));
      std::vector<double> v;
      for (std::size_t p = 13; p + 12 <= l.size(); p += 12) v.push_back(std::stod(l.substr(p, 12)));
      out[id] = v;
    } catch (const std::exception&) {
      throw Error("CalculiX results: unreadable line " + std::to_string(i + 1) + " of the " + name + " block");
    }
  }
  return out;
}

std::map<std::size_t, std::vector<double>> dat_block(const std::vector<std::string>& lines, const std::string& title) {
  std::map<std::size_t, std::vector<double>> out;
  bool in_block = false;
  for (const std::string& l : lines) {
    if (l.find(title) != std::string::npos) { in_block = true; continue; }
    if (!in_block) continue;
    std::istringstream ss(l);
    std::size_t node;
    double v;
    if (ss >> node >> v) {
      std::vector<double> vals{v};
      while (ss >> v) vals.push_back(v);
      out[node] = vals; // later time steps replace earlier ones
    } else if (!l.empty() && l.find_first_not_of(' ') != std::string::npos) {
      in_block = false;
    }
  }
  return out;
}

} // namespace gearquad
