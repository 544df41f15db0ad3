// What a Renderer plugin gets: the loaded scene and plugins, and how to run.
#pragma once

#include <string>
#include <vector>

#include "core/plugin.h"
#include "core/scene.h"

namespace pbrt {

struct RenderOptions {
    bool quiet = false;
    bool progress = true;  // draw a progress bar when stderr is a terminal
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
};

// The pipeline for one frame, shared by every renderer: integrator.preprocess, then for each
// sample block (in parallel): sampler -> camera -> integrator -> film; then the film writes.
// Returns the paths written. progress may be null.
class ProgressReporter;
std::vector<std::string> renderFrame(RenderJob& job, const FrameContext& frame,
                                     ProgressReporter* progress);

}  // namespace pbrt
