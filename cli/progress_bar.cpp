#include "cli/progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <iostream>

#include <fmt/format.h>

namespace coldgas {

bool StderrIsTerminal() { return isatty(STDERR_FILENO) != 0; }

ProgressBar::ProgressBar(std::string label, std::string unit, int decimals)
    : label_(std::move(label)), unit_(std::move(unit)), decimals_(decimals) {}

ProgressBar::~ProgressBar() { Finish(); }

void ProgressBar::Update(double done, double total) {
  const Clock::time_point now = Clock::now();
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  if (elapsed_s <= 1.0 || (drawn_ && now - last_draw_ < std::chrono::milliseconds(50) && done < total)) return;
  constexpr int kWidth = 40;
  const double fraction = total > 0.0 ? std::clamp(done / total, 0.0, 1.0) : 0.0;
  const int filled = static_cast<int>(kWidth * fraction);
  std::cerr << fmt::format("\r{} [{}{}] {:.{}f}/{:.{}f} {}, {:.1f} s", label_, std::string(filled, '#'),
                           std::string(kWidth - filled, '.'), done, decimals_, total, decimals_, unit_, elapsed_s)
            << std::flush;
  drawn_ = true;
  last_draw_ = now;
}

void ProgressBar::Finish() {
  if (drawn_ && !finished_) std::cerr << '\n' << std::flush;
  finished_ = true;
}

}  // namespace coldgas
