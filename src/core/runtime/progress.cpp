#include "core/runtime/progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace pbrt {

bool ProgressReporter::terminalAttached() {
    return isatty(STDERR_FILENO) == 1;
}

int progressTerminalColumns() {
    winsize size{};
    if (ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
    if (const char* columns = std::getenv("COLUMNS")) {
        const int n = std::atoi(columns);
        if (n > 0) return n;
    }
    return 80;
}

std::string formatProgressDuration(double seconds) {
    char b[32];
    if (!(seconds >= 0)) seconds = 0;
    if (seconds < 60) {
        std::snprintf(b, sizeof b, "%.1fs", seconds);
    } else {
        const long long s = std::llround(seconds);
        if (s < 3600) {
            std::snprintf(b, sizeof b, "%lld:%02lld", s / 60, s % 60);
        } else {
            std::snprintf(b, sizeof b, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
        }
    }
    return b;
}

namespace {

std::string formatRate(double rate) {
    char b[32];
    std::snprintf(b, sizeof b, rate >= 100 ? "%.0f/s" : "%.3g/s", rate);
    return b;
}

}  // namespace

std::string formatProgressLine(const std::string& title, int64_t done, int64_t total,
                               double elapsed, ProgressState state, int columns) {
    done = std::clamp<int64_t>(done, 0, total);
    const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1;
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0;
    char percent[8], counts[48];
    std::snprintf(percent, sizeof percent, "%3d%%", static_cast<int>(fraction * 100));
    std::snprintf(counts, sizeof counts, "%lld/%lld", static_cast<long long>(done),
                  static_cast<long long>(total));
    std::string time;
    switch (state) {
        case ProgressState::Running:
            time = formatProgressDuration(elapsed) + " ETA " +
                   (rate > 0 ? formatProgressDuration(static_cast<double>(total - done) / rate)
                             : std::string("?"));
            break;
        case ProgressState::Finished:
            time = "took " + formatProgressDuration(elapsed);
            break;
        case ProgressState::Stopped:
            time = "stopped after " + formatProgressDuration(elapsed);
            break;
    }
    // The pieces in the order they are dropped when the terminal is too narrow: the bar, then
    // the rate, then the title; what is left is cut to the width.
    const std::string tail = std::string(counts) + " " + formatRate(rate) + " " + time;
    const int width = std::max(columns - 1, 1);  // the last column would wrap on some terminals
    std::string line = title + " " + percent + " " + tail;
    const int barWidth = std::min(40, width - static_cast<int>(line.size()) - 3);
    if (barWidth >= 10) {
        const int filled = static_cast<int>(fraction * barWidth);
        std::string bar(static_cast<size_t>(barWidth), ' ');
        std::fill(bar.begin(), bar.begin() + filled, '=');
        if (filled < barWidth && state != ProgressState::Finished) bar[filled] = '>';
        return title + " [" + bar + "] " + percent + " " + tail;
    }
    if (static_cast<int>(line.size()) > width)
        line = title + " " + percent + " " + counts + " " + time;
    if (static_cast<int>(line.size()) > width)
        line = std::string(percent) + " " + counts + " " + time;
    if (static_cast<int>(line.size()) > width) line.resize(static_cast<size_t>(width));
    return line;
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
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int64_t done = std::min(done_.load(), total_);
    const ProgressState state = !final           ? ProgressState::Running
                                : done >= total_ ? ProgressState::Finished
                                                 : ProgressState::Stopped;
    const std::string line =
        formatProgressLine(title_, done, total_, elapsed, state, progressTerminalColumns());
    // Back to the line's start, the line, and clear what a longer previous line left.
    std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), final ? "\n" : "");
    std::fflush(stderr);
}

}  // namespace pbrt
