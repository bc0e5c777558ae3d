// Internal: work run on a second thread beside the calling one (make_pair_model: the base meshes
// beside the pair analysis, gear 2 beside gear 1), when the machine has a second core. The
// work's stage reports are kept and replayed in order at join(), so the progress reads as if it
// had run after the calling thread's work; its error is rethrown there. The results do not
// depend on it: the work touches only its own data.
#pragma once
#include "gearquad/pipeline.h"

#include <cstdlib>
#include <exception>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

namespace gearquad::detail {

class Side_work {
public:
  // f(const Stage_progress&): the work, reporting its stages to the given callback.
  template <class F> Side_work(const Stage_progress& progress, F&& f) : progress_(progress) {
    Stage_progress record;
    if (progress_) record = [this](const std::string& s, double secs, const std::string& d) { calls_.push_back({s, secs, d}); };
    auto run = [this, f = std::forward<F>(f), record]() mutable {
      try {
        f(record);
      } catch (...) {
        error_ = std::current_exception();
      }
    };
    if (parallel()) {
      try {
        thread_ = std::thread(run);
        return;
      } catch (const std::system_error&) {
        // No thread to be had (many cycle workers at once): the work runs here instead.
      }
    }
    run();
  }
  Side_work(const Side_work&) = delete;
  Side_work& operator=(const Side_work&) = delete;
  // Waits for the work, replays its stage reports, rethrows its error.
  void join() {
    if (thread_.joinable()) thread_.join();
    for (const Call& c : calls_) progress_(c.stage, c.seconds, c.detail);
    calls_.clear();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }
  // On an error of the calling thread: the work is waited for, its result and error dropped.
  ~Side_work() {
    if (thread_.joinable()) thread_.join();
  }
  // A second thread only when there is a second core; GEARQUAD_THREADS=1 keeps one.
  static bool parallel() {
    const char* e = std::getenv("GEARQUAD_THREADS");
    if (e && std::string(e) == "1") return false;
    return std::thread::hardware_concurrency() > 1;
  }

private:
  struct Call { std::string stage; double seconds; std::string detail; };
  Stage_progress progress_;
  std::vector<Call> calls_;
  std::exception_ptr error_;
  std::thread thread_;
};

// f(from, mid) here and f(mid, to) on a second thread when there are at least `min_count` items
// and a second core, else f(from, to) here. The first error in item order is thrown: this
// thread's, or the second's only when this one has none (Side_work's destructor drops it).
template <class F> void split_in_two(std::size_t from, std::size_t mid, std::size_t to, std::size_t min_count, F&& f) {
  if (to - from >= min_count && Side_work::parallel()) {
    Side_work second({}, [&](const Stage_progress&) { f(mid, to); });
    f(from, mid);
    second.join();
  } else {
    f(from, to);
  }
}

} // namespace gearquad::detail
