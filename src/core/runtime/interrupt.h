// Stopping a long run cleanly. While a sequence renders its frames (an InterruptibleSection),
// the first SIGINT (Ctrl-C) or SIGTERM asks the run to stop: no new frame starts, the frames in
// flight finish and are written, and pbrt exits with status 130 saying how to resume
// (--resume). Outside such a section (parsing, loading, a still image) the first signal stops
// the process at once, also with status 130 and a message; a second signal takes the signal's
// default action. Files are written atomically, so none is left partial either way.
#pragma once

namespace pbrt {

// Installs the handlers (pbrt does, at start).
void installInterruptHandler();
// Whether a stop was asked for.
bool interruptRequested();
// Asks for a stop (what the handler does inside a section; for tests).
void requestInterrupt();
// Forgets a request (for tests running several jobs in one process).
void clearInterrupt();

// Signals are deferred (turned into a stop request) only while one of these is alive.
class InterruptibleSection {
  public:
    InterruptibleSection();
    ~InterruptibleSection();
    InterruptibleSection(const InterruptibleSection&) = delete;
    InterruptibleSection& operator=(const InterruptibleSection&) = delete;
};

}  // namespace pbrt
