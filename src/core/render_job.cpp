#include "core/render_job.h"

#include "core/parallel.h"
#include "core/progress.h"
#include "core/stats.h"

namespace pbrt {

std::vector<std::string> renderFrame(const RenderJob& job, const FrameContext& frame,
                                     ProgressReporter* progress, bool parallelBlocks) {
    job.integrator.preprocess(job.scene, frame);
    std::unique_ptr<FilmFrame> filmFrame = job.film.beginFrame(frame);
    auto runBlock = [&](int64_t b) {
        // Per-task buffers: a block is a whole tile or face, so allocation is amortized.
        SampleBlock block;
        RayBlock rays;
        ValueBlock values;
        job.sampler.generateBlock(frame.index, static_cast<int>(b), block);
        job.camera.generateRays(frame, block, rays);
        job.integrator.evaluate(job.scene, frame, block, rays, values);
        filmFrame->addBlock(block, values);
        Stats& stats = Stats::instance();
        if (!job.integrator.countsOwnTexels())
            stats.texelsComputed += static_cast<int64_t>(block.samples.size());
        if (block.face >= 0) stats.facesRendered += 1;
        if (progress) progress->update(static_cast<int64_t>(block.samples.size()));
    };
    const int blocks = job.sampler.blockCount();
    if (parallelBlocks) {
        parallelFor(blocks, runBlock);
    } else {
        for (int b = 0; b < blocks; ++b) runBlock(b);
    }
    std::vector<std::string> written = filmFrame->write();
    for (const std::string& path : written) Stats::instance().addFileWritten(path);
    Stats::instance().frames += 1;
    return written;
}

}  // namespace pbrt
