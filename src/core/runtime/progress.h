// A progress bar with rate and ETA on stderr, shown only when stderr is a terminal (and not
// --quiet). Updates are atomic increments; a background thread redraws a few times a second.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace pbrt {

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
