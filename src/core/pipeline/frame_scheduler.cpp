#include "core/pipeline/frame_scheduler.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <map>
#include <optional>

#include "core/pipeline/render_job.h"
#include "core/pipeline/shard.h"
#include "core/runtime/interrupt.h"
#include "core/runtime/parallel.h"
#include "core/runtime/progress.h"
#include "core/runtime/stats.h"

namespace pbrt {

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string hostName() {
    char name[256] = {};
    if (gethostname(name, sizeof name - 1) != 0) return "unknown";
    return name;
}

// The frames whose film files are not all there and whole; the others are counted in
// job.framesResumed. A frame that writes no file at all is always rendered.
std::vector<FrameContext> incompleteFrames(RenderJob& job,
                                           const std::vector<FrameContext>& frames) {
    std::vector<uint8_t> complete(frames.size(), 0);
    parallelFor(static_cast<int64_t>(frames.size()), [&](int64_t k) {
        const FrameContext& f = frames[k];
        bool any = false, all = true;
        for (const std::string& path : job.film.frameFiles(f)) {
            any = true;
            all = all && job.film.frameFileComplete(path, f);
        }
        complete[k] = any && all;
    });
    std::vector<FrameContext> todo;
    for (size_t k = 0; k < frames.size(); ++k) {
        if (complete[k]) {
            ++job.framesResumed;
        } else {
            todo.push_back(frames[k]);
        }
    }
    return todo;
}

}  // namespace

FrameSchedule scheduleFrames(const RenderJob& job, int64_t runBegin, int64_t runEnd) {
    FrameSchedule s;
    s.runBegin = runBegin;
    s.runEnd = runEnd;
    shardRange(runBegin, runEnd, ShardSpec{job.options.shardIndex, job.options.shardCount},
               &s.shardBegin, &s.shardEnd);
    s.started = std::chrono::steady_clock::now();
    s.startedAt = utcTimestamp();
    return s;
}

void runFrames(RenderJob& job, const FrameSchedule& schedule) {
    const std::vector<FrameContext>& shardFrames = schedule.frames;
    job.film.beginRun(schedule.shardBegin, schedule.shardEnd);
    // Without --resume the shard's own list, not a copy (a million frames are 170 MB).
    std::vector<FrameContext> toResume;
    if (schedule.resume) toResume = incompleteFrames(job, shardFrames);
    const std::vector<FrameContext>& frames = schedule.resume ? toResume : shardFrames;
    {
        std::vector<int64_t> indices;
        indices.reserve(frames.size());
        for (const FrameContext& f : frames) indices.push_back(f.index);
        job.film.willRender(indices);
    }
    ProgressReporter progress(
        static_cast<int64_t>(frames.size()), "Frames",
        job.options.progress && !job.options.quiet && ProgressReporter::terminalAttached());
    std::vector<std::vector<std::string>> written(frames.size());
    std::vector<double> frameSeconds(frames.size(), -1);  // -1: not rendered (stopped)
    // From here a Ctrl-C lets the frames in flight finish (core/runtime/interrupt.h).
    InterruptibleSection interruptible;
    const FrameScheduling scheduling = job.integrator.scheduling();
    if (scheduling.parallelFrames) {
        std::atomic<int64_t> notStarted{0};
        parallelFor(static_cast<int64_t>(frames.size()), [&](int64_t k) {
            if (interruptRequested()) {
                ++notStarted;
                return;
            }
            const auto t0 = std::chrono::steady_clock::now();
            written[k] = renderFrame(job, frames[k], nullptr, /*parallelBlocks=*/false);
            frameSeconds[k] = secondsSince(t0);
            progress.update(1);
        });
        job.framesInterrupted = notStarted;
    } else {
        // In order, on this thread (GL integrators keep their context on it), in the
        // batches the integrator asks for.
        const size_t batch = static_cast<size_t>(std::max(1, scheduling.batchSize));
        for (size_t start = 0; start < frames.size(); start += batch) {
            if (interruptRequested()) {
                job.framesInterrupted = static_cast<int64_t>(frames.size() - start);
                break;
            }
            const size_t end = std::min(frames.size(), start + batch);
            const auto t0 = std::chrono::steady_clock::now();
            std::vector<std::vector<std::string>> paths = renderFrames(
                job, std::vector<FrameContext>(frames.begin() + start, frames.begin() + end),
                nullptr, /*parallelBlocks=*/true);
            // The batch rendered its frames at once: each gets its share of the time.
            const double share = secondsSince(t0) / static_cast<double>(end - start);
            for (size_t k = start; k < end; ++k) {
                written[k] = std::move(paths[k - start]);
                frameSeconds[k] = share;
            }
            progress.update(static_cast<int64_t>(end - start));
        }
    }
    progress.finish();
    for (const auto& w : written)
        job.filesWritten.insert(job.filesWritten.end(), w.begin(), w.end());
    // What the film still held (a bundle's chunks not complete at a stop).
    for (const std::string& path : job.film.endRun()) {
        Stats::instance().addFileWritten(path);
        job.filesWritten.push_back(path);
    }
    if (!job.options.manifestPath.empty()) {
        ShardManifest m;
        m.scenes = job.options.sceneFiles;
        m.shard = ShardSpec{job.options.shardIndex, job.options.shardCount};
        m.runBegin = schedule.runBegin;
        m.runEnd = schedule.runEnd;
        m.shardBegin = schedule.shardBegin;
        m.shardEnd = schedule.shardEnd;
        m.host = hostName();
        std::error_code cwdError;
        m.workingDirectory = std::filesystem::current_path(cwdError).string();
        m.commandLine = job.options.commandLine;
        m.started = schedule.startedAt;
        std::map<int64_t, ManifestFrame> byFrame;
        for (int64_t i : schedule.skippedFrames) byFrame[i] = ManifestFrame{i, "skipped", 0, {}};
        for (const auto& failed : job.failedFrames)
            byFrame[failed.first] = ManifestFrame{failed.first, "failed", 0, {}};
        std::map<int64_t, size_t> todo;
        for (size_t k = 0; k < frames.size(); ++k) todo[frames[k].index] = k;
        // A bundle's chunk holds many frames: each file is described once.
        std::map<std::string, std::optional<ManifestFile>> described;
        for (const FrameContext& f : shardFrames) {
            ManifestFrame mf{f.index, "resumed", 0, {}};
            auto it = todo.find(f.index);
            if (it != todo.end()) {
                const double t = frameSeconds[it->second];
                mf.status = t < 0 ? "interrupted" : "rendered";
                mf.seconds = std::max(t, 0.0);
            }
            if (mf.status != "interrupted") {
                for (const std::string& p : job.film.frameFiles(f)) {
                    auto it = described.find(p);
                    if (it == described.end()) it = described.emplace(p, describeFile(p)).first;
                    if (!it->second) {
                        mf.status = "failed";
                        continue;
                    }
                    mf.files.push_back(*it->second);
                }
            }
            byFrame[f.index] = mf;
        }
        for (auto& entry : byFrame) m.frames.push_back(std::move(entry.second));
        m.seconds = secondsSince(schedule.started);
        writeShardManifest(job.options.manifestPath, m);
        Stats::instance().addFileWritten(job.options.manifestPath);
    }
}

}  // namespace pbrt
