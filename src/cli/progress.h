#pragma once
// A progress bar on stderr that appears only when a task runs longer than a second. On a
// terminal it redraws one line with \r; into a file or pipe (a log) it writes a plain line
// every 10% instead, so logs hold no \r frames.
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace snell::cli {

class ProgressBar {
  public:
    explicit ProgressBar(std::string label);
    ~ProgressBar();
    // Thread-safe; cheap when nothing needs redrawing.
    void update(double fraction);
    void finish();

  private:
    std::string label_;
    std::chrono::steady_clock::time_point start_;
    std::mutex mutex_;
    bool shown_ = false;
    bool finished_ = false;
    int lastPercent_ = -1;
    bool terminal_ = false;  // stderr is a terminal
};

// An estimated relative RMSE (image/film.h) as a percentage with `decimals` digits, or
// "unknown (needs 2 samples per pixel)" when it is not a number: one sample per pixel has no
// sample variance to estimate it from.
std::string relativeErrorText(double relativeRmse, int decimals);

}  // namespace snell::cli
