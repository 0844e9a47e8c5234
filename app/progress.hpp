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

    // `note`: more to show after the counts (e.g. a study's failures and rate).
    void update(std::int64_t done, std::int64_t total, const std::string& note = "") {
        if (quiet_ || total <= 0)
            return;
        const double fraction = static_cast<double>(done) / static_cast<double>(total);
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        const double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
        if (tty_) {
            constexpr int width = 30;
            const int filled = static_cast<int>(fraction * width);
            std::fprintf(stderr, "\r%s [%s%s] %3d%% %lld/%lld %s %.1fs elapsed, ETA %.1fs ",
                         label_.c_str(), std::string(filled, '#').c_str(),
                         std::string(width - filled, '.').c_str(), static_cast<int>(100 * fraction),
                         static_cast<long long>(done), static_cast<long long>(total), note.c_str(),
                         elapsed, eta);
            if (done >= total)
                std::fputc('\n', stderr);
        } else {
            // Not a terminal (a log file, CI): a line per 10 %, or per item when `every_item`.
            const int decile = static_cast<int>(10 * fraction);
            if (decile > last_decile_ || (every_item_ && done > last_done_)) {
                last_decile_ = decile;
                last_done_ = done;
                std::fprintf(stderr, "%s: %d%% (%lld/%lld) %s %.1fs elapsed, ETA %.1fs\n",
                             label_.c_str(), static_cast<int>(100 * fraction),
                             static_cast<long long>(done), static_cast<long long>(total),
                             note.c_str(), elapsed, eta);
            }
        }
        std::fflush(stderr);
    }

    // A plain line per item done instead of per 10 % (a study's realisations: few, long).
    void every_item() { every_item_ = true; }

  private:
    std::string label_;
    bool quiet_, tty_;
    std::chrono::steady_clock::time_point start_;
    int last_decile_ = 0;
    bool every_item_ = false;
    std::int64_t last_done_ = 0;
};

} // namespace cdem::app
