// What a Renderer plugin gets: the loaded scene and plugins, and how to run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/plugin/plugin.h"
#include "core/plugin/scene.h"

namespace pbrt {

struct RenderOptions {
    bool quiet = false;
    bool progress = true;  // draw a progress bar when stderr is a terminal
    // Frames [frameBegin, frameEnd) of a sequence (--frames A:B); -1 = not restricted.
    int64_t frameBegin = -1, frameEnd = -1;
    // Skip the frames whose files an earlier run left complete (Film::frameFiles).
    bool resume = false;
    // --shard I/N: this run renders shard I of the frames (core/pipeline/shard.h); count 1 = all.
    int64_t shardIndex = 0, shardCount = 1;
    // --manifest FILE: the shard's manifest (core/pipeline/shard.h); empty = none.
    std::string manifestPath;
    std::vector<std::string> sceneFiles;   // for the manifest
    std::vector<std::string> commandLine;  // argv, for the manifest (to rerun the shard)
};

struct RenderJob {
    const Scene& scene;
    Sampler& sampler;
    Camera& camera;
    SurfaceIntegrator& integrator;
    Film& film;
    Mat4 cameraToWorld{1.0};  // from the scene's Camera directive
    RenderOptions options;
    Diagnostics& diagnostics;
    std::vector<std::string> filesWritten;
    // Frames that could not be rendered (bad input), each with the reason; the others are
    // rendered regardless. pbrt exits with status 1 if any frame failed.
    std::vector<std::pair<int64_t, std::string>> failedFrames;
    // Frames skipped because an earlier run left their files complete (--resume).
    int64_t framesResumed = 0;
    // Frames not started because a stop was asked for (core/runtime/interrupt.h); 0 if none.
    int64_t framesInterrupted = 0;
};

// The pipeline for frames, shared by every renderer: the film begins each frame, the
// integrator renders them (its unit of work: one frame, or a batch it asked for; see
// SurfaceIntegrator::renderFrames), then the film writes each. Blocks of a BlockIntegrator run
// in parallel when parallelBlocks is set (a renderer that runs frames in parallel passes
// false). Returns, per frame, the paths written (and records them in Stats); it does not touch
// job.filesWritten, so frames may run concurrently. progress (samples) may be null.
class ProgressReporter;
std::vector<std::vector<std::string>> renderFrames(const RenderJob& job,
                                                   const std::vector<FrameContext>& frames,
                                                   ProgressReporter* progress,
                                                   bool parallelBlocks = true);
// renderFrames for one frame.
std::vector<std::string> renderFrame(const RenderJob& job, const FrameContext& frame,
                                     ProgressReporter* progress, bool parallelBlocks = true);

}  // namespace pbrt
