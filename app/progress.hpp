// A progress bar on a terminal (stderr), a plain line every 10 % otherwise, nothing when quiet.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace cdem::app {

class ProgressBar {
  public:
    ProgressBar(std::string label, bool quiet)
        : label_(std::move(label)), quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0),
          start_(std::chrono::steady_clock::now()) {}

    void update(std::int64_t done, std::int64_t total) {
        if (quiet_ || total <= 0)
            return;
        const double fraction = static_cast<double>(done) / static_cast<double>(total);
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        const double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
        if (tty_) {
            constexpr int width = 30;
            const int filled = static_cast<int>(fraction * width);
            std::fprintf(stderr, "\r%s [%s%s] %3d%% %lld/%lld  %.1fs elapsed, ETA %.1fs ",
                         label_.c_str(), std::string(filled, '#').c_str(),
                         std::string(width - filled, '.').c_str(), static_cast<int>(100 * fraction),
                         static_cast<long long>(done), static_cast<long long>(total), elapsed, eta);
            if (done >= total)
                std::fputc('\n', stderr);
        } else {
            const int decile = static_cast<int>(10 * fraction);
            if (decile > last_decile_) {
                last_decile_ = decile;
                std::fprintf(stderr, "%s: %d%% (%lld/%lld), %.1fs elapsed, ETA %.1fs\n",
                             label_.c_str(), 10 * decile, static_cast<long long>(done),
                             static_cast<long long>(total), elapsed, eta);
            }
        }
        std::fflush(stderr);
    }

  private:
    std::string label_;
    bool quiet_, tty_;
    std::chrono::steady_clock::time_point start_;
    int last_decile_ = 0;
};

} // namespace cdem::app
