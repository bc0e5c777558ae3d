// Running CalculiX without a shell, and its .frd/.dat readers (calculix.h).
#include "gearquad/calculix.h"
#include "gearquad/error.h"

#include <fcntl.h>
#include <signal.h>
#include <termios.h>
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

namespace {

// ccx's stdout and stderr: a pseudo-terminal when one can be had (C stdio and gfortran then
// flush every line, so progress comes while ccx runs), else a pipe (lines come in blocks).
struct Output_channel {
  int read_fd = -1, write_fd = -1;
};
Output_channel open_channel() {
  Output_channel c;
  const int m = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (m >= 0 && ::grantpt(m) == 0 && ::unlockpt(m) == 0) {
    if (const char* name = ::ptsname(m)) {
      const int s = ::open(name, O_RDWR | O_NOCTTY);
      if (s >= 0) {
        termios t {};
        if (::tcgetattr(s, &t) == 0) { ::cfmakeraw(&t); ::tcsetattr(s, TCSANOW, &t); } // no \r\n, no echo
        c.read_fd = m;
        c.write_fd = s;
        return c;
      }
    }
  }
  if (m >= 0) ::close(m);
  int fds[2];
  if (::pipe(fds) != 0) throw Error(std::string("cannot make a pipe for ccx's output: ") + std::strerror(errno));
  c.read_fd = fds[0];
  c.write_fd = fds[1];
  return c;
}

// Copies the child's output to the log and hands each complete line to on_line, until the
// child has closed its end (EOF on a pipe, EIO on a pseudo-terminal).
void pump_output(int fd, std::ofstream& log, const std::function<void(const std::string&)>& on_line) {
  std::string pending;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    log.write(buf, n);
    if (!on_line) continue;
    pending.append(buf, static_cast<std::size_t>(n));
    for (std::size_t p; (p = pending.find('\n')) != std::string::npos; pending.erase(0, p + 1)) on_line(pending.substr(0, p));
  }
  if (on_line && !pending.empty()) on_line(pending);
}

} // namespace

std::string run_ccx(const std::string& dir, const std::string& job, const Ccx_options& o) {
  require_ccx(o);
  const std::string exe = resolve(o.program);
  if (o.threads < 1 || o.threads > 1024) throw Error("ccx threads = " + std::to_string(o.threads) + ": use 1..1024");
  const std::string log_path = dir + "/ccx.log";
  std::ofstream log_out(log_path, std::ios::binary | std::ios::trunc);
  if (!log_out) throw Error("cannot write " + log_path);
  const Output_channel ch = open_channel();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addchdir_np(&fa, dir.c_str());
  posix_spawn_file_actions_adddup2(&fa, ch.write_fd, 1);
  posix_spawn_file_actions_adddup2(&fa, ch.write_fd, 2);
  posix_spawn_file_actions_addclose(&fa, ch.write_fd);
  posix_spawn_file_actions_addclose(&fa, ch.read_fd);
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
  ::close(ch.write_fd);
  if (err != 0) {
    ::close(ch.read_fd);
    throw Error("cannot start " + exe + " in '" + dir + "': " + std::strerror(err));
  }
  pump_output(ch.read_fd, log_out, o.on_line);
  ::close(ch.read_fd);
  log_out.close();
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw Error("lost the CalculiX process: " + std::string(std::strerror(errno)));
  const std::string log = slurp(log_path);
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok || log.find("*ERROR") != std::string::npos || log.find("Job finished") == std::string::npos) {
    std::string how = WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status)) +
                                                (WTERMSIG(status) == SIGKILL ? " (out of memory?)" : "")
                      : !ok ? "exited with status " + std::to_string(WEXITSTATUS(status))
                            : "did not finish the job";
    const std::string tail = log.size() > 600 ? log.substr(log.size() - 600) : log;
    throw Error("CalculiX failed on " + dir + "/" + job + ".inp: ccx " + how + "; likely cause: " + ccx_failure_hint(log) +
                ". Its log is " + log_path + "; it ends: ..." + tail);
  }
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

std::vector<Ccx_contact_force> dat_contact_forces(const std::vector<std::string>& lines) {
  std::vector<Ccx_contact_force> out;
  const std::string key = " statistics for slave set ";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.rfind(key, 0) != 0) continue;
    Ccx_contact_force f;
    const std::size_t ms = l.find(", master set "), at = l.find(" and time ");
    if (ms == std::string::npos || at == std::string::npos || at < ms)
      throw Error("CalculiX .dat: unreadable contact statistics line " + std::to_string(i + 1));
    f.slave = l.substr(key.size(), ms - key.size());
    f.master = l.substr(ms + 13, at - ms - 13);
    f.time = std::strtod(l.c_str() + at + 10, nullptr);
    // The next four lines of numbers: force and moment; centroid and mean normal; moment about
    // the centroid; area, normal and shear force.
    std::vector<std::vector<double>> rows;
    // A pair with no active contact (open flanks) has zero force and area and NaN centroid and
    // normal: strtod reads "NaN", istream does not.
    for (std::size_t k = i + 1; k < lines.size() && rows.size() < 4; ++k) {
      std::istringstream ss(lines[k]);
      std::vector<double> v;
      std::string tok;
      bool numbers = true;
      while (numbers && ss >> tok) {
        char* end = nullptr;
        const double x = std::strtod(tok.c_str(), &end);
        numbers = end && *end == '\0' && end != tok.c_str();
        if (numbers) v.push_back(x);
      }
      if (!v.empty() && numbers) rows.push_back(v);
    }
    if (rows.size() < 4 || rows[0].size() != 6 || rows[1].size() != 6 || rows[3].size() != 3)
      throw Error("CalculiX .dat: the contact force block at line " + std::to_string(i + 1) + " is cut short");
    for (int k = 0; k < 3; ++k) {
      f.force[k] = rows[0][k];
      f.moment[k] = rows[0][3 + k];
      f.centroid[k] = rows[1][k];
      f.mean_normal[k] = rows[1][3 + k];
    }
    f.area = rows[3][0];
    f.normal_force = rows[3][1];
    f.shear_force = rows[3][2];
    bool replaced = false;
    for (auto& g : out)
      if (g.slave == f.slave && g.master == f.master) { g = f; replaced = true; } // later times replace earlier ones
    if (!replaced) out.push_back(f);
  }
  return out;
}

} // namespace gearquad
