#include "render/progress.h"
#include <sys/resource.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>

namespace musa {

std::string formatDuration(double s) {
    char buf[64];
    if (!std::isfinite(s)) return "?";
    if (s < 60) {
        std::snprintf(buf, sizeof buf, "%.1fs", s);
    } else if (s < 3600) {
        std::snprintf(buf, sizeof buf, "%dm %02ds", int(s) / 60, int(s) % 60);
    } else {
        std::snprintf(buf, sizeof buf, "%dh %02dm", int(s) / 3600, (int(s) / 60) % 60);
    }
    return buf;
}

std::string formatCount(double v) {
    char buf[64];
    if (v >= 1e9) std::snprintf(buf, sizeof buf, "%.2f G", v / 1e9);
    else if (v >= 1e6) std::snprintf(buf, sizeof buf, "%.2f M", v / 1e6);
    else if (v >= 1e3) std::snprintf(buf, sizeof buf, "%.1f k", v / 1e3);
    else std::snprintf(buf, sizeof buf, "%.0f ", v);
    return buf;
}

size_t peakMemoryBytes() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return size_t(ru.ru_maxrss) * 1024;
}

Progress::Progress(size_t total, bool quiet)
    : total_(total), quiet_(quiet), tty_(isatty(STDERR_FILENO)), start_(std::chrono::steady_clock::now()) {}

double Progress::elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::advance(size_t n, uint64_t samples) {
    done_ += n;
    samples_ += samples;
    if (quiet_) return;
    double now = elapsed();
    double interval = tty_ ? 0.25 : 5.0;
    double last = lastDraw_.load();
    if (now - last < interval) return;
    if (!lastDraw_.compare_exchange_strong(last, now)) return;
    std::unique_lock lock(mutex_, std::try_to_lock);
    if (lock) draw(false);
}

void Progress::finish() {
    if (quiet_) return;
    std::lock_guard lock(mutex_);
    draw(true);
}

void Progress::draw(bool final) {
    double t = elapsed();
    double frac = total_ ? double(done_) / double(total_) : 1;
    double eta = frac > 0 ? t * (1 - frac) / frac : INFINITY;
    double sps = t > 0 ? double(samples_) / t : 0;
    int pct = int(frac * 100);
    if (tty_) {
        const int width = 30;
        int filled = int(frac * width);
        std::string bar(size_t(filled), '#');
        bar += std::string(size_t(width - filled), '.');
        std::fprintf(stderr, "\r[%s] %3d%%  %s elapsed  ETA %s  %ssamples/s   ", bar.c_str(), pct,
                     formatDuration(t).c_str(), final ? "0.0s" : formatDuration(eta).c_str(),
                     formatCount(sps).c_str());
        if (final) std::fputc('\n', stderr);
    } else {
        if (pct == lastPercentLine_ && !final) return;
        lastPercentLine_ = pct;
        std::fprintf(stderr, "progress %3d%%  elapsed %s  ETA %s  %ssamples/s\n", pct, formatDuration(t).c_str(),
                     final ? "0.0s" : formatDuration(eta).c_str(), formatCount(sps).c_str());
    }
    std::fflush(stderr);
}

}  // namespace musa
