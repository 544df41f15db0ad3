#include "core/interrupt.h"

#include <atomic>
#include <csignal>

namespace pbrt {

namespace {
std::atomic<bool> gInterrupted{false};

extern "C" void onInterrupt(int signal) {
    gInterrupted.store(true);
    // The next one of this signal takes its default action: a user can always force a stop.
    std::signal(signal, SIG_DFL);
}
}  // namespace

void installInterruptHandler() {
    std::signal(SIGINT, onInterrupt);
    std::signal(SIGTERM, onInterrupt);
}

bool interruptRequested() {
    return gInterrupted.load(std::memory_order_relaxed);
}

void requestInterrupt() {
    gInterrupted.store(true);
}

void clearInterrupt() {
    gInterrupted.store(false);
}

}  // namespace pbrt
