#include "core/render_job.h"

#include "core/parallel.h"
#include "core/progress.h"
#include "core/stats.h"

namespace pbrt {

std::vector<std::string> renderFrame(RenderJob& job, const FrameContext& frame,
                                     ProgressReporter* progress) {
    job.integrator.preprocess(job.scene, frame);
    std::unique_ptr<FilmFrame> filmFrame = job.film.beginFrame(frame);
    const int blocks = job.sampler.blockCount();
    parallelFor(blocks, [&](int64_t b) {
        // Per-task buffers: a block is a whole tile or face, so allocation is amortized.
        SampleBlock block;
        RayBlock rays;
        ValueBlock values;
        job.sampler.generateBlock(frame.index, static_cast<int>(b), block);
        job.camera.generateRays(frame, block, rays);
        job.integrator.evaluate(job.scene, frame, block, rays, values);
        filmFrame->addBlock(block, values);
        Stats::instance().texelsComputed += static_cast<int64_t>(block.samples.size());
        if (progress) progress->update(static_cast<int64_t>(block.samples.size()));
    });
    std::vector<std::string> written = filmFrame->write();
    for (const std::string& path : written) Stats::instance().addFileWritten(path);
    Stats::instance().frames += 1;
    job.filesWritten.insert(job.filesWritten.end(), written.begin(), written.end());
    return written;
}

}  // namespace pbrt
