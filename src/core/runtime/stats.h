// What a run did, so a test (or a curious user, via `pbrt --stats FILE`) can check that only
// what the scene calls for was simulated. One process-wide instance, shared by plugins.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace pbrt {

class Stats {
  public:
    static Stats& instance();

    std::atomic<int64_t> raysTraced{0};
    std::atomic<int64_t> texelsComputed{0};  // samples (pixels or hemicube texels) evaluated
    std::atomic<int64_t> facesRendered{0};   // hemicube faces computed (by any back end)
    std::atomic<int64_t> frames{0};
    std::atomic<bool> acceleratorBuilt{false};
    std::atomic<int64_t> raysBlocked{0};  // of raysTraced, those an occluder stopped
    // Shading estimates that were not finite (or negative) and so were written as 0.
    std::atomic<int64_t> shadingSamplesDropped{0};
    // Samples decided open without a ray: their cone of directions holds no geometry.
    std::atomic<int64_t> raysCulled{0};
    // With culling: the rays of tiles whose every ray escaped (what culling could save at most).
    std::atomic<int64_t> raysInOpenTiles{0};

    // Where a frame's time goes, summed over threads (thread-seconds): what the benchmarks
    // call visibility work (ray generation and visibility) against the sequence's own overhead
    // (placing the frames; the film accumulating, building and encoding its output; the file
    // system opening, writing and renaming the files).
    enum Stage { Placement, RayGeneration, Visibility, Film, FileIO, kStageCount };
    static const char* stageName(Stage stage);
    void addStageTime(Stage stage, double seconds);
    double stageSeconds(Stage stage) const;
    // What this thread has added to a stage so far (to take nested file I/O out of a film's
    // time).
    static double threadStageSeconds(Stage stage);

    void addPluginLoaded(const std::string& name);
    void addFileRead(const std::string& path);
    void addFileWritten(const std::string& path);
    void setValue(const std::string& key, const std::string& jsonValue);  // extra entries

    std::vector<std::string> pluginsLoaded() const;
    std::vector<std::string> filesRead() const;
    std::vector<std::string> filesWritten() const;

    // The JSON object written by --stats.
    std::string toJson(double seconds) const;
    void reset();

  private:
    mutable std::mutex mutex_;
    std::vector<std::string> plugins_, filesRead_, filesWritten_;
    std::vector<std::pair<std::string, std::string>> extra_;
    std::array<std::atomic<int64_t>, kStageCount> stageNanoseconds_{};
};

// Adds the time from construction to destruction to a stage.
class StageTimer {
  public:
    explicit StageTimer(Stats::Stage stage)
        : stage_(stage), start_(std::chrono::steady_clock::now()) {}
    ~StageTimer() {
        Stats::instance().addStageTime(
            stage_,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
    }
    StageTimer(const StageTimer&) = delete;
    StageTimer& operator=(const StageTimer&) = delete;

  private:
    Stats::Stage stage_;
    std::chrono::steady_clock::time_point start_;
};

// The process's peak resident set so far, in bytes (getrusage); 0 when unknown.
int64_t peakResidentBytes();

// JSON string literal with escapes.
std::string jsonQuote(const std::string& s);

}  // namespace pbrt
