// Stopping a long run cleanly. The first SIGINT (Ctrl-C) or SIGTERM asks the run to stop: the
// sequence renderer starts no new frame, the frames in flight finish and are written, and pbrt
// exits with status 130 saying how to resume (--resume). A second signal ends the process at
// once (the signal's default action); files are written atomically, so none is left partial.
#pragma once

namespace pbrt {

// Installs the handlers (pbrt does, at start).
void installInterruptHandler();
// Whether a stop was asked for.
bool interruptRequested();
// Asks for a stop (what the handler does; for tests).
void requestInterrupt();
// Forgets a request (for tests running several jobs in one process).
void clearInterrupt();

}  // namespace pbrt
