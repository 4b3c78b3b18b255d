// Progress reporting on stderr: a redrawn bar on a terminal, plain lines otherwise,
// nothing when quiet.
#pragma once
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace musa {

class Progress {
public:
    Progress(size_t total, bool quiet);
    /// Adds `n` done units and `samples`; redraws at most a few times per second. Thread-safe.
    void advance(size_t n, uint64_t samples);
    /// Final redraw and newline.
    void finish();
    double elapsed() const;

private:
    void draw(bool final);
    size_t total_;
    bool quiet_, tty_;
    std::atomic<size_t> done_{0};
    std::atomic<uint64_t> samples_{0};
    std::chrono::steady_clock::time_point start_;
    std::atomic<double> lastDraw_{-1};
    std::mutex mutex_;
    int lastPercentLine_ = -1;
};

/// "1m 23s", "4.2s".
std::string formatDuration(double seconds);
/// "12.3 M", "950 k".
std::string formatCount(double v);
/// Peak resident memory of this process in bytes.
size_t peakMemoryBytes();

}  // namespace musa
