#include "core/runtime/interrupt.h"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace pbrt {

namespace {
std::atomic<bool> gInterrupted{false};
std::atomic<int> gSections{0};
bool gStderrIsTerminal = false;

// Only async-signal-safe calls: write(2) of fixed texts, _exit.
void writeAll(const char* text, size_t size) {
    while (size > 0) {
        const ssize_t n = ::write(STDERR_FILENO, text, size);
        if (n <= 0) return;
        text += n;
        size -= static_cast<size_t>(n);
    }
}

extern "C" void onInterrupt(int signal) {
    // The next one of this signal takes its default action: a user can always force a stop.
    std::signal(signal, SIG_DFL);
    if (gSections.load() > 0) {
        gInterrupted.store(true);
        return;
    }
    // Outside a section (parsing, loading, a still image) nothing can finish early: stop now,
    // with the status and a message, as a stopped sequence does. Files are written atomically,
    // so none is left partial.
    static constexpr char kClearLine[] = "\r\033[K";  // a progress bar's line
    static constexpr char kTerm[] = "pbrt: stopped by SIGTERM; no file is left partly written\n";
    static constexpr char kInt[] = "pbrt: stopped by SIGINT; no file is left partly written\n";
    if (gStderrIsTerminal) writeAll(kClearLine, sizeof kClearLine - 1);
    if (signal == SIGTERM) {
        writeAll(kTerm, sizeof kTerm - 1);
    } else {
        writeAll(kInt, sizeof kInt - 1);
    }
    _exit(130);
}
}  // namespace

void installInterruptHandler() {
    gStderrIsTerminal = isatty(STDERR_FILENO) == 1;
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
