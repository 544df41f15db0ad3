// The frame scheduler: what a sequence's renderer hands its frames to. The renderer decides
// which frames exist and where each camera stands (sequence_renderer: one per placement or
// mesh vertex); the scheduler owns the rest of the run:
// this shard's part of the range (--shard), --resume (frames whose film files are complete are
// skipped), how frames run (in parallel, or in order in the batches the integrator asks for,
// on one thread), progress, Ctrl-C and SIGTERM (the frames in flight finish), per-frame timing
// and the manifest (--manifest).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "core/plugin/plugin.h"

namespace pbrt {

struct RenderJob;

struct FrameSchedule {
    // The run's frames [runBegin, runEnd) (after --frames) and this shard's part of them.
    int64_t runBegin = 0, runEnd = 0, shardBegin = 0, shardEnd = 0;
    // The shard's frames that will be rendered, in order, and those that have no frame (a mesh
    // vertex with no normal: not an error; listed in the manifest as skipped).
    std::vector<FrameContext> frames;
    std::vector<int64_t> skippedFrames;
    bool resume = false;  // the renderer's own "resume" parameter (or --resume)
    std::chrono::steady_clock::time_point started;
    std::string startedAt;  // UTC, for the manifest
};

// The schedule of the run's frames [runBegin, runEnd): this shard's range (core/pipeline/shard.h)
// and the start time. The renderer then fills frames and skippedFrames for [shardBegin, shardEnd).
FrameSchedule scheduleFrames(const RenderJob& job, int64_t runBegin, int64_t runEnd);

// Renders the schedule's frames through renderFrames (core/pipeline/render_job.h) as the
// integrator's scheduling() declares: frames in parallel (each frame's blocks in order), or in
// order in batches (a batch's seconds are shared out over its frames' timings). Records the files
// written, frames resumed and frames not started after a stop in `job`, and writes the manifest
// when job.options.manifestPath is set.
void runFrames(RenderJob& job, const FrameSchedule& schedule);

}  // namespace pbrt
