// Progress: what a long bind says on stderr while it works, and the stage timings of its report.
//
// stage() starts a named stage (printed at once), update() reports a fraction of it (printed at most once
// a second, so short stages stay quiet), and end() closes it and records its wall time. Thread-safe.
#pragma once
#include <chrono>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace aiw {

class Progress {
 public:
  explicit Progress(bool print = true) : print_(print) {}
  void stage(const std::string& name);
  void update(double fraction);
  void end();
  void note(const std::string& line);  // one line on stderr (when printing)
  // (stage name, seconds) for every ended stage, in order.
  const std::vector<std::pair<std::string, double>>& timings() const { return timings_; }

 private:
  using Clock = std::chrono::steady_clock;
  bool print_;
  std::mutex mutex_;
  std::string current_;
  Clock::time_point started_{}, last_print_{};
  std::vector<std::pair<std::string, double>> timings_;
};

// Peak resident memory of this process so far, in bytes.
size_t peak_resident_bytes();

}  // namespace aiw
