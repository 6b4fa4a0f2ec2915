#include "progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace snell::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)),
      start_(std::chrono::steady_clock::now()),
      terminal_(isatty(fileno(stderr)) != 0) {}

ProgressBar::~ProgressBar() {
    finish();
}

void ProgressBar::update(double fraction) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed < 1.0) return;
    const int step = terminal_ ? 1 : 10;  // not a terminal: whole tens only, a line each
    const int percent = static_cast<int>(fraction * 100.0) / step * step;
    std::lock_guard<std::mutex> lock(mutex_);
    if (finished_ || percent == lastPercent_) return;
    lastPercent_ = percent;
    const double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    if (!terminal_) {
        std::fprintf(stderr, "%s: %d%%, %.1fs elapsed, %.1fs left\n", label_.c_str(), percent,
                     elapsed, eta);
        std::fflush(stderr);
        return;
    }
    shown_ = true;
    constexpr int kWidth = 40;
    const int filled = percent * kWidth / 100;
    std::fprintf(stderr, "\r%s [%s%s] %3d%%  %.1fs elapsed, %.1fs left ", label_.c_str(),
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), percent,
                 elapsed, eta);
    std::fflush(stderr);
}

void ProgressBar::finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (shown_ && !finished_) std::fprintf(stderr, "\n");
    finished_ = true;
}

std::string relativeErrorText(double relativeRmse, int decimals) {
    if (std::isnan(relativeRmse)) return "unknown (needs 2 samples per pixel)";
    char text[64];
    std::snprintf(text, sizeof text, "%.*f%%", decimals, 100.0 * relativeRmse);
    return text;
}

}  // namespace snell::cli
