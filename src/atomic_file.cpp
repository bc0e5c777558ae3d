#include "gearquad/writers.h"
#include "gearquad/error.h"

#include <atomic>
#include <mutex>
#include <cerrno>
#include <csignal>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace gearquad {

// ---------------------------------------------------------------------------------- Sink
void Sink::flush() {
  if (len_ == 0) return;
  drain(buf_.get(), len_);
  drained_ += len_;
  len_ = 0;
}

void Sink::write_slow(const char* data, std::size_t n) {
  flush();
  if (n >= cap_) {
    drain(data, n);
    drained_ += n;
    return;
  }
  std::copy_n(data, n, buf_.get());
  len_ = n;
}

void Sink::patch(std::uint64_t pos, const void* data, std::size_t n) {
  const char* d = static_cast<const char*>(data);
  if (pos + n > position()) throw Error("internal: patch beyond the written bytes");
  // The part already drained, then the part still in the buffer.
  if (pos < drained_) {
    const std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(n, drained_ - pos));
    rewrite(pos, d, k);
    pos += k; d += k; n -= k;
  }
  if (n) std::copy_n(d, n, buf_.get() + (pos - drained_));
}

String_sink::~String_sink() {
  try { flush(); } catch (...) {}
}

void String_sink::rewrite(std::uint64_t pos, const char* data, std::size_t n) {
  std::copy_n(data, n, out_.begin() + static_cast<std::ptrdiff_t>(pos));
}

// ------------------------------------------------------- temporary files and signals
namespace {

// Temporary files in progress, for the signal handler (fixed slots: async-signal-safe).
constexpr int slots = 64;
char temp_paths[slots][4096];
std::atomic<bool> temp_used[slots];    // the path is complete: the handler may unlink it
std::atomic<bool> temp_claimed[slots]; // the slot belongs to a writer (several threads write files)

void on_signal(int sig) {
  for (int i = 0; i < slots; ++i)
    if (temp_used[i].load()) ::unlink(temp_paths[i]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old{};
      if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_DFL) std::signal(sig, on_signal);
    }
  });
}

int register_temp(const std::string& p) {
  if (p.size() >= sizeof temp_paths[0]) return -1;
  for (int i = 0; i < slots; ++i)
    if (!temp_claimed[i].exchange(true)) {
      std::memcpy(temp_paths[i], p.c_str(), p.size() + 1);
      temp_used[i].store(true);
      return i;
    }
  return -1;
}

void unregister_temp(int slot) {
  if (slot < 0) return;
  temp_used[slot].store(false);
  temp_claimed[slot].store(false);
}

std::string errno_text() { return std::strerror(errno); }

// Where the bytes for `path` go: through symbolic links to the file they name (a link is
// written through, not replaced), and `direct` for targets that are not regular files (a
// device, a FIFO) and for the process's own descriptors (/dev/stdout, /dev/fd/N,
// /proc/self/fd/N: `fd` >= 0), which are written in place, never replaced.
struct Target {
  std::string path;
  bool direct = false;
  int fd = -1; // the descriptor a /dev/stdout-like name stands for
};

// N for /dev/stdout (1), /dev/stderr (2), /dev/fd/N and /proc/self/fd/N, else -1.
int own_descriptor(const std::string& p) {
  if (p == "/dev/stdout") return 1;
  if (p == "/dev/stderr") return 2;
  if (p == "/dev/stdin") return 0;
  for (const char* prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    const std::string pre(prefix);
    if (p.size() > pre.size() && p.compare(0, pre.size(), pre) == 0 &&
        p.find_first_not_of("0123456789", pre.size()) == std::string::npos && p.size() - pre.size() < 9)
      return std::stoi(p.substr(pre.size()));
  }
  return -1;
}

Target resolve_target(const std::string& path) {
  if (const int fd = own_descriptor(path); fd >= 0) return {path, true, fd};
  struct stat st{};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) return {path, true};
  std::string p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat ls{};
    if (::lstat(p.c_str(), &ls) != 0 || !S_ISLNK(ls.st_mode)) break;
    std::string link(4096, '\0');
    const ssize_t n = ::readlink(p.c_str(), link.data(), link.size());
    if (n <= 0 || static_cast<std::size_t>(n) >= link.size()) break;
    link.resize(static_cast<std::size_t>(n));
    if (const int fd = own_descriptor(link); fd >= 0) return {path, true, fd};
    if (link.rfind("/proc/", 0) == 0 || link.find(":[") != std::string::npos) return {path, true};
    if (link[0] != '/') {
      const auto slash = p.rfind('/');
      link = (slash == std::string::npos ? std::string() : p.substr(0, slash + 1)) + link;
    }
    p = link;
  }
  return {p, false};
}

} // namespace

// A temporary file written through the Sink's buffer with write(2), patched with pwrite(2); or,
// for a target that is not a regular file, the bytes held until commit and written in place.
struct Output_files::File final : Sink {
  std::string path, dest, tmp; // as given; what it names (through links); the temporary file
  int fd = -1, slot = -1;
  bool closed = false, moved = false, direct = false;
  std::string held; // direct targets: the whole file, so that patches work on a pipe too

  int own_fd = -1; // direct: the process's descriptor the name stands for, else -1 (opened at commit)

  explicit File(const std::string& p) : path(p) {
    const Target t = resolve_target(p);
    direct = t.direct;
    own_fd = t.fd;
    // Direct targets are opened only when written (commit): a FIFO's open blocks until its
    // reader opens it, and the reader may read our outputs in order.
    if (direct) return;
    dest = t.path;
    tmp = dest + ".tmp" + std::to_string(::getpid());
    install_handlers();
    slot = register_temp(tmp);
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) {
      const std::string why = errno_text();
      unregister_temp(slot);
      throw Error("cannot write '" + path + "' (" + why + "): check that the output directory exists and is writable");
    }
  }
  ~File() override {
    if (fd >= 0) ::close(fd);
    if (!moved && !direct) ::unlink(tmp.c_str());
    unregister_temp(slot);
  }
  void write_all(const char* d, std::size_t n) {
    while (n) {
      const ssize_t w = ::write(fd, d, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) throw Error("failed writing '" + path + "': " + errno_text() + " (disk full?)");
      d += w; n -= static_cast<std::size_t>(w);
    }
  }
  void drain(const char* d, std::size_t n) override {
    if (direct) held.append(d, n);
    else write_all(d, n);
  }
  void rewrite(std::uint64_t pos, const char* d, std::size_t n) override {
    if (direct) { std::copy_n(d, n, held.begin() + static_cast<std::ptrdiff_t>(pos)); return; }
    while (n) {
      const ssize_t w = ::pwrite(fd, d, n, static_cast<off_t>(pos));
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) throw Error("failed writing '" + path + "': " + errno_text());
      d += w; n -= static_cast<std::size_t>(w); pos += static_cast<std::uint64_t>(w);
    }
  }
  void close_file() {
    if (closed) return;
    flush();
    closed = true;
    if (direct) return; // written at commit
    const int r = ::close(fd);
    fd = -1;
    if (r != 0) throw Error("failed writing '" + path + "': " + errno_text());
  }
  // Direct targets, after every regular file is in place. /dev/stdout and the like are written
  // through a duplicate of the descriptor (its offset shared: a redirected stdout is appended
  // to, not overwritten from its start), after what the program printed there so far.
  void write_direct() {
    if (own_fd >= 0) {
      std::fflush(nullptr);
      fd = ::fcntl(own_fd, F_DUPFD_CLOEXEC, 3);
    } else {
      fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    }
    if (fd < 0) throw Error("cannot write '" + path + "' (" + errno_text() + ")");
    write_all(held.data(), held.size());
    held.clear();
    const int r = ::close(fd);
    fd = -1;
    if (r != 0) throw Error("failed writing '" + path + "': " + errno_text());
  }
};

Output_files::Output_files() = default;

Output_files::~Output_files() = default; // File's destructor removes what was not moved

void Output_files::finish_current() {
  for (auto& p : files_) { // the last one, or those started with open_also
    File& f = *p;
    if (f.closed) continue;
    f.close_file();
    sizes_.push_back({f.path, f.position()});
  }
}

Sink& Output_files::open(const std::string& path) {
  if (committed_) throw Error("internal: Output_files::open after commit");
  finish_current();
  files_.push_back(std::make_unique<File>(path));
  return *files_.back();
}

Sink& Output_files::open_also(const std::string& path) {
  if (committed_) throw Error("internal: Output_files::open_also after commit");
  files_.push_back(std::make_unique<File>(path));
  return *files_.back();
}

void Output_files::commit() {
  finish_current();
  committed_ = true;
  // A target that cannot be replaced (a directory in its place) fails the whole set first.
  for (auto& f : files_) {
    struct stat st{};
    if (!f->direct && ::stat(f->dest.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      throw Error("cannot write '" + f->path + "': a directory of that name is in the way");
  }
  for (auto& f : files_) {
    if (f->direct) continue;
    if (::rename(f->tmp.c_str(), f->dest.c_str()) != 0)
      throw Error("cannot move the new file into place at '" + f->path + "': " + errno_text());
    f->moved = true;
    unregister_temp(f->slot);
    f->slot = -1;
  }
  for (auto& f : files_)
    if (f->direct) f->write_direct();
}

void write_file_atomic(const std::string& path, const std::string& content) { write_files_atomic({{path, content}}); }

void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files) {
  Output_files out;
  for (const auto& f : files) out.open(f.first).write(f.second);
  out.commit();
}

} // namespace gearquad
