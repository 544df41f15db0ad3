#include "core/pipeline/render_job.h"

#include <chrono>

#include "core/runtime/parallel.h"
#include "core/runtime/progress.h"
#include "core/runtime/stats.h"

namespace pbrt {

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) {
    return std::chrono::duration<double>(d).count();
}

}  // namespace

void BlockIntegrator::renderFrames(const FrameWork& work, const std::vector<FrameContext>& frames,
                                   const std::vector<FilmFrame*>& films) {
    for (size_t f = 0; f < frames.size(); ++f) {
        const FrameContext& frame = frames[f];
        FilmFrame& filmFrame = *films[f];
        preprocess(work.scene, frame);
        auto runBlock = [&](int64_t b) {
            // Per-thread buffers, reused from block to block and frame to frame: no allocation
            // once they have grown to a block's size.
            thread_local SampleBlock block;
            thread_local RayBlock rays;
            thread_local ValueBlock values;
            const Clock::time_point t0 = Clock::now();
            // Reset to a fresh block, keeping the capacity: plugins may fill only some fields.
            std::vector<CameraSample> samples = std::move(block.samples);
            samples.clear();
            block = SampleBlock{};
            block.samples = std::move(samples);
            rays.rays.clear();
            rays.weights.clear();
            values.values.clear();
            work.sampler.generateBlock(frame.index, static_cast<int>(b), block);
            work.camera.generateRays(frame, block, rays);
            const Clock::time_point t1 = Clock::now();
            evaluate(work.scene, frame, block, rays, values);
            const Clock::time_point t2 = Clock::now();
            filmFrame.addBlock(block, values);
            const Clock::time_point t3 = Clock::now();
            Stats& stats = Stats::instance();
            stats.addStageTime(Stats::RayGeneration, seconds(t1 - t0));
            stats.addStageTime(Stats::Visibility, seconds(t2 - t1));
            stats.addStageTime(Stats::Film, seconds(t3 - t2));
            stats.texelsComputed += static_cast<int64_t>(block.samples.size());
            if (block.face >= 0) stats.facesRendered += 1;
            if (work.progress) work.progress->update(static_cast<int64_t>(block.samples.size()));
        };
        const int blocks = work.sampler.blockCount();
        if (work.parallelBlocks) {
            parallelFor(blocks, runBlock);
        } else {
            for (int b = 0; b < blocks; ++b) runBlock(b);
        }
    }
}

std::vector<std::vector<std::string>> renderFrames(const RenderJob& job,
                                                   const std::vector<FrameContext>& frames,
                                                   ProgressReporter* progress,
                                                   bool parallelBlocks) {
    std::vector<std::unique_ptr<FilmFrame>> filmFrames;
    std::vector<FilmFrame*> films;
    {
        StageTimer timer(Stats::Film);
        for (const FrameContext& frame : frames) {
            filmFrames.push_back(job.film.beginFrame(frame));
            films.push_back(filmFrames.back().get());
        }
    }
    const FrameWork work{job.scene, job.sampler, job.camera, parallelBlocks, progress};
    job.integrator.renderFrames(work, frames, films);
    std::vector<std::vector<std::string>> written(frames.size());
    for (size_t f = 0; f < frames.size(); ++f) {
        // The film's own time, without the file system's (recorded by the writers as FileIO).
        const double fileBefore = Stats::threadStageSeconds(Stats::FileIO);
        const Clock::time_point writeStart = Clock::now();
        written[f] = filmFrames[f]->write();
        filmFrames[f].reset();
        Stats::instance().addStageTime(Stats::Film,
                                       seconds(Clock::now() - writeStart) -
                                           (Stats::threadStageSeconds(Stats::FileIO) - fileBefore));
        for (const std::string& path : written[f]) Stats::instance().addFileWritten(path);
        Stats::instance().frames += 1;
    }
    return written;
}

std::vector<std::string> renderFrame(const RenderJob& job, const FrameContext& frame,
                                     ProgressReporter* progress, bool parallelBlocks) {
    return renderFrames(job, {frame}, progress, parallelBlocks).front();
}

}  // namespace pbrt
