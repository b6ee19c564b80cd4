#pragma once
// A progress bar on standard error for the commands whose work can run for seconds: drawn once
// the work has taken a second, redrawn at most every 50 ms, and closed with a newline when done
// (or when the bar is destroyed, on an error). Only where standard error is a terminal
// (StderrIsTerminal); elsewhere the commands pass no bar and nothing is written.
#include <chrono>
#include <string>

namespace coldgas {

bool StderrIsTerminal();

class ProgressBar {
 public:
  /// "label [#####.....] done/total unit, 2.3 s"; the counts printed with `decimals` decimals.
  ProgressBar(std::string label, std::string unit, int decimals = 0);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void Update(double done, double total);
  void Finish();

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  std::string unit_;
  int decimals_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_draw_{};
  bool drawn_ = false;
  bool finished_ = false;
};

}  // namespace coldgas
