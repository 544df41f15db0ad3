#include "core/render_job.h"

#include <chrono>

#include "core/parallel.h"
#include "core/progress.h"
#include "core/stats.h"

namespace pbrt {

std::vector<std::string> renderFrame(const RenderJob& job, const FrameContext& frame,
                                     ProgressReporter* progress, bool parallelBlocks) {
    job.integrator.preprocess(job.scene, frame);
    std::unique_ptr<FilmFrame> filmFrame;
    {
        StageTimer timer(Stats::Film);
        filmFrame = job.film.beginFrame(frame);
    }
    auto runBlock = [&](int64_t b) {
        // Per-thread buffers, reused from block to block and frame to frame: no allocation
        // once they have grown to a block's size.
        thread_local SampleBlock block;
        thread_local RayBlock rays;
        thread_local ValueBlock values;
        using Clock = std::chrono::steady_clock;
        const Clock::time_point t0 = Clock::now();
        // Reset to a fresh block, keeping the capacity: plugins may fill only some fields.
        std::vector<CameraSample> samples = std::move(block.samples);
        samples.clear();
        block = SampleBlock{};
        block.samples = std::move(samples);
        rays.rays.clear();
        rays.weights.clear();
        values.values.clear();
        job.sampler.generateBlock(frame.index, static_cast<int>(b), block);
        job.camera.generateRays(frame, block, rays);
        const Clock::time_point t1 = Clock::now();
        job.integrator.evaluate(job.scene, frame, block, rays, values);
        const Clock::time_point t2 = Clock::now();
        filmFrame->addBlock(block, values);
        const Clock::time_point t3 = Clock::now();
        Stats& stats = Stats::instance();
        auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
        stats.addStageTime(Stats::RayGeneration, seconds(t1 - t0));
        stats.addStageTime(Stats::Visibility, seconds(t2 - t1));
        stats.addStageTime(Stats::Film, seconds(t3 - t2));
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
    // The film's own time, without the file system's (recorded by the writers as FileIO).
    const double fileBefore = Stats::threadStageSeconds(Stats::FileIO);
    const auto writeStart = std::chrono::steady_clock::now();
    std::vector<std::string> written = filmFrame->write();
    const double writeSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - writeStart).count();
    Stats::instance().addStageTime(
        Stats::Film, writeSeconds - (Stats::threadStageSeconds(Stats::FileIO) - fileBefore));
    for (const std::string& path : written) Stats::instance().addFileWritten(path);
    Stats::instance().frames += 1;
    return written;
}

}  // namespace pbrt
