#include "core/runtime/interrupt.h"

#include <atomic>
#include <csignal>

namespace pbrt {

namespace {
std::atomic<bool> gInterrupted{false};
std::atomic<int> gSections{0};

extern "C" void onInterrupt(int signal) {
    // The next one of this signal (or this one, outside a section) takes its default action:
    // a user can always force a stop.
    std::signal(signal, SIG_DFL);
    if (gSections.load() > 0) {
        gInterrupted.store(true);
    } else {
        std::raise(signal);
    }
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

InterruptibleSection::InterruptibleSection() {
    ++gSections;
}

InterruptibleSection::~InterruptibleSection() {
    --gSections;
}

}  // namespace pbrt
