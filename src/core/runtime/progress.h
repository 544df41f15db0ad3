// A progress line on stderr, shown only when stderr is a terminal (and not --quiet): a bar,
// the percentage, done/total, the rate, the time elapsed and the ETA, fitted to the terminal's
// width (narrow terminals lose the bar first), redrawn in place a few times a second by a
// background thread; updates are atomic increments. The last line says how long the whole
// took, or, where the work stopped short of the total (Ctrl-C), where it stopped.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace pbrt {

enum class ProgressState { Running, Finished, Stopped };

// One progress line, at most columns - 1 characters (the last column wraps on some terminals):
//   Frames [=========>          ]  45% 1040/2304 520/s 2.0s ETA 2.4s
//   Frames [====================] 100% 2304/2304 512/s took 4.5s
//   Frames [=========>          ]  45% 1040/2304 520/s stopped after 2.0s
std::string formatProgressLine(const std::string& title, int64_t done, int64_t total,
                               double elapsed, ProgressState state, int columns);
// 12.3s under a minute, else m:ss or h:mm:ss.
std::string formatProgressDuration(double seconds);
// The width of the terminal on stderr, else $COLUMNS, else 80.
int progressTerminalColumns();

class ProgressReporter {
  public:
    // enabled = false draws nothing (but still counts).
    ProgressReporter(int64_t total, std::string title, bool enabled);
    ~ProgressReporter();
    ProgressReporter(const ProgressReporter&) = delete;
    ProgressReporter& operator=(const ProgressReporter&) = delete;

    void update(int64_t amount = 1) { done_.fetch_add(amount, std::memory_order_relaxed); }
    void finish();
    int64_t done() const { return done_.load(); }

    // True if progress should be drawn: stderr is a terminal and the user did not ask for quiet.
    static bool terminalAttached();

  private:
    void draw(bool final);
    int64_t total_;
    std::string title_;
    bool enabled_;
    std::atomic<int64_t> done_{0};
    std::atomic<bool> finished_{false};
    std::chrono::steady_clock::time_point start_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::thread thread_;
};

}  // namespace pbrt
