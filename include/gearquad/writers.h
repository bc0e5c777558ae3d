// gearquad, writers: outputs are streamed into a temporary file beside their target and moved
// into place (rename) only once every output of the command has been written, so that a
// failure never leaves a half-written file and never replaces only some of the outputs.
#pragma once
#include "gearquad/section.h"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gearquad {

/// A byte stream with its own buffer, which the writers fill; see String_sink and Output_files.
class Sink {
public:
  virtual ~Sink() = default;
  Sink(const Sink&) = delete;
  Sink& operator=(const Sink&) = delete;

  void write(const void* data, std::size_t n) {
    if (n <= cap_ - len_) {
      std::copy_n(static_cast<const char*>(data), n, buf_.get() + len_);
      len_ += n;
    } else write_slow(static_cast<const char*>(data), n);
  }
  void write(std::string_view s) { write(s.data(), s.size()); }
  void put(char c) {
    if (len_ == cap_) flush();
    buf_[len_++] = c;
  }
  /// Room for at least n (<= 4096) bytes at the returned pointer; then advance(end).
  char* reserve(std::size_t n) {
    if (n > cap_ - len_) flush();
    return buf_.get() + len_;
  }
  void advance(char* end) { len_ = static_cast<std::size_t>(end - buf_.get()); }
  /// Bytes written so far.
  std::uint64_t position() const { return drained_ + len_; }
  /// Overwrites n bytes already written at `pos` (pos + n <= position()).
  void patch(std::uint64_t pos, const void* data, std::size_t n);
  /// Hands the buffered bytes on.
  void flush();

protected:
  explicit Sink(std::size_t capacity = std::size_t(1) << 20) : buf_(new char[capacity]), cap_(capacity) {}
  virtual void drain(const char* data, std::size_t n) = 0;
  /// Overwrites bytes already drained.
  virtual void rewrite(std::uint64_t pos, const char* data, std::size_t n) = 0;

private:
  void write_slow(const char* data, std::size_t n);
  std::unique_ptr<char[]> buf_;
  std::size_t cap_, len_ = 0;
  std::uint64_t drained_ = 0;
};

/// Collects the bytes in a string (small outputs, tests).
class String_sink final : public Sink {
public:
  explicit String_sink(std::string& out) : Sink(std::size_t(1) << 16), out_(out) {}
  ~String_sink() override;

private:
  void drain(const char* data, std::size_t n) override { out_.append(data, n); }
  void rewrite(std::uint64_t pos, const char* data, std::size_t n) override;
  std::string& out_;
};

/// The outputs of one command. open() starts a file (a temporary file beside it, written
/// through a 1 MB buffer); commit() closes the last one and renames every temporary file onto
/// its target. Without commit (an exception, an early return), the destructor removes the
/// temporary files and no target is touched. SIGINT/SIGTERM/SIGHUP remove them as well.
class Output_files {
public:
  Output_files();
  ~Output_files();
  Output_files(const Output_files&) = delete;
  Output_files& operator=(const Output_files&) = delete;
  /// Starts `path`; the previously opened file is finished (flushed, closed, errors thrown).
  Sink& open(const std::string& path);
  /// Starts `path` and leaves the files opened before open: for writing several at once, each
  /// from one thread. The next open() or commit() (after the writing threads are joined)
  /// finishes every open file, in open() order.
  Sink& open_also(const std::string& path);
  /// Finishes the current file, then moves every file into place.
  void commit();
  /// Bytes of each file written so far (after it was finished), in open() order.
  const std::vector<std::pair<std::string, std::uint64_t>>& sizes() const { return sizes_; }

private:
  struct File;
  void finish_current();
  std::vector<std::unique_ptr<File>> files_;
  std::vector<std::pair<std::string, std::uint64_t>> sizes_;
  bool committed_ = false;
};

void write_file_atomic(const std::string& path, const std::string& content);
/// Writes several files, all moved into place only once all of them have been written.
void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files);

/// `tooth,curve,t,x,y`, one row per sampled point (samples+1 per curve); numbers in the
/// shortest form that reads back to the same double.
std::string boundary_csv(const Section& section, int samples_per_curve = 64);
/// `tooth,name,x,y` for P1..P8 of every tooth.
std::string points_csv(const Section& section);
/// A picture of the section with its curves and points labelled.
std::string section_svg(const Section& section);

} // namespace gearquad
