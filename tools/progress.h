// Progress of long runs on stderr: stage names with their elapsed times, once the run has
// taken more than about a second (earlier stages are then printed too); a stage that runs
// longer than a few seconds says so while it runs. Nothing with --quiet, never on stdout.
#pragma once
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace gearquad::cli {

class Progress {
public:
  using Clock = std::chrono::steady_clock;
  Progress(std::string command, bool quiet, double after_s = 1.0)
      : command_(std::move(command)), quiet_(quiet), after_(after_s), t0_(Clock::now()) {
    if (!quiet_) ticker_ = std::thread([this] { tick(); });
  }
  ~Progress() {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    if (ticker_.joinable()) ticker_.join();
  }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Seconds since the command started.
  double elapsed() const { return seconds(t0_, Clock::now()); }
  /// A stage starts; returns its start for done().
  Clock::time_point begin(const std::string& stage) {
    std::lock_guard<std::mutex> l(m_);
    stage_ = stage;
    stage_t0_ = Clock::now();
    last_tick_ = stage_t0_;
    return stage_t0_;
  }
  /// The stage begun at `t` is done: prints "stage 0.41 s (detail)"; returns its seconds.
  double done(Clock::time_point t, const std::string& what, const std::string& detail = "") {
    const double s = seconds(t, Clock::now());
    line(what, s, detail);
    std::lock_guard<std::mutex> l(m_);
    stage_.clear();
    return s;
  }
  /// A stage timed elsewhere (e.g. inside the library), reported now.
  void line(const std::string& what, double secs, const std::string& detail = "") {
    char b[64];
    std::snprintf(b, sizeof b, " %.3f s", secs);
    std::string l = "gearquad: " + command_ + ": " + what + b + (detail.empty() ? "" : " (" + detail + ")") + "\n";
    std::lock_guard<std::mutex> g(m_);
    if (quiet_) return;
    if (!printing_) {
      held_.push_back(l);
      if (elapsed() > after_) flush_held();
    } else std::fputs(l.c_str(), stderr);
  }
  /// The library's stage reports (gearquad::Stage_progress): a stage starting becomes the one
  /// the ticker names; done, it prints as a sub-line of the current stage, which resumes.
  std::function<void(const std::string&, double, const std::string&)> stage_callback() {
    return [this](const std::string& stage, double secs, const std::string& detail) {
      if (secs < 0) {
        std::lock_guard<std::mutex> l(m_);
        outer_ = {stage_, stage_t0_};
        stage_ = stage;
        stage_t0_ = last_tick_ = Clock::now();
        return;
      }
      line("  " + stage, secs, detail);
      std::lock_guard<std::mutex> l(m_);
      stage_ = outer_.first;
      stage_t0_ = last_tick_ = outer_.second;
    };
  }
  /// A note for the user (e.g. an output skipped), on stderr unless quiet.
  void note(const std::string& text) {
    std::lock_guard<std::mutex> g(m_);
    if (!quiet_) std::fprintf(stderr, "gearquad: note: %s\n", text.c_str());
  }
  /// The run's end: the total, when the run was long enough to report at all.
  void finish(const std::string& detail) {
    const double s = elapsed();
    std::lock_guard<std::mutex> g(m_);
    if (quiet_ || s <= after_) return;
    flush_held();
    std::fprintf(stderr, "gearquad: %s: done in %.3f s%s\n", command_.c_str(), s, detail.empty() ? "" : (" (" + detail + ")").c_str());
  }

private:
  static double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }
  void flush_held() { // m_ held
    printing_ = true;
    for (const auto& h : held_) std::fputs(h.c_str(), stderr);
    held_.clear();
  }
  void tick() {
    std::unique_lock<std::mutex> l(m_);
    while (!stop_) {
      cv_.wait_for(l, std::chrono::milliseconds(250));
      if (stop_ || stage_.empty()) continue;
      const auto now = Clock::now();
      if (seconds(stage_t0_, now) > 3.0 && seconds(last_tick_, now) > 3.0) {
        flush_held();
        std::fprintf(stderr, "gearquad: %s: %s ... %.0f s\n", command_.c_str(), stage_.c_str(), seconds(stage_t0_, now));
        last_tick_ = now;
      }
    }
  }
  std::string command_;
  bool quiet_;
  double after_;
  Clock::time_point t0_, stage_t0_, last_tick_;
  std::string stage_;
  std::pair<std::string, Clock::time_point> outer_; // the stage a library stage runs within
  std::vector<std::string> held_;
  bool printing_ = false, stop_ = false;
  std::mutex m_;
  std::condition_variable cv_;
  std::thread ticker_;
};

} // namespace gearquad::cli
