#include "core/runtime/progress.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace pbrt {

bool ProgressReporter::terminalAttached() {
    return isatty(STDERR_FILENO) == 1;
}

ProgressReporter::ProgressReporter(int64_t total, std::string title, bool enabled)
    : total_(total > 0 ? total : 1),
      title_(std::move(title)),
      enabled_(enabled),
      start_(std::chrono::steady_clock::now()) {
    if (!enabled_) return;
    thread_ = std::thread([this] {
        std::unique_lock<std::mutex> lock(mutex_);
        while (!finished_) {
            wake_.wait_for(lock, std::chrono::milliseconds(200));
            if (!finished_) draw(false);
        }
    });
}

ProgressReporter::~ProgressReporter() {
    finish();
}

void ProgressReporter::finish() {
    if (finished_.exchange(true)) return;
    if (!enabled_) return;
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
    draw(true);
}

void ProgressReporter::draw(bool final) {
    double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    int64_t done = final ? total_ : done_.load();
    if (done > total_) done = total_;
    double fraction = static_cast<double>(done) / static_cast<double>(total_);
    constexpr int kWidth = 30;
    int filled = static_cast<int>(fraction * kWidth);
    char bar[kWidth + 1];
    for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '=' : ' ';
    bar[kWidth] = 0;
    double rate = elapsed > 0 ? done / elapsed : 0;
    double eta = rate > 0 ? (total_ - done) / rate : 0;
    std::fprintf(stderr, "\r%s [%s] %3d%% %.0f/s %s %.1fs", title_.c_str(), bar,
                 static_cast<int>(fraction * 100), rate, final ? "took" : "ETA",
                 final ? elapsed : eta);
    if (final) std::fputc('\n', stderr);
    std::fflush(stderr);
}

}  // namespace pbrt
