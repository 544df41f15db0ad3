#include "core/runtime/stats.h"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>

namespace pbrt {

Stats& Stats::instance() {
    static Stats stats;
    return stats;
}

namespace {
void addUnique(std::vector<std::string>& list, const std::string& value) {
    if (std::find(list.begin(), list.end(), value) == list.end()) list.push_back(value);
}
std::string jsonList(const std::vector<std::string>& list) {
    std::string out = "[";
    for (size_t i = 0; i < list.size(); ++i) out += (i ? ", " : "") + jsonQuote(list[i]);
    return out + "]";
}
}  // namespace

void Stats::addPluginLoaded(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    addUnique(plugins_, name);
}

void Stats::addFileRead(const std::string& path) {
    std::lock_guard<std::mutex> lock(mutex_);
    addUnique(filesRead_, path);
}

void Stats::addFileWritten(const std::string& path) {
    std::lock_guard<std::mutex> lock(mutex_);
    filesWritten_.push_back(path);
}

void Stats::setValue(const std::string& key, const std::string& jsonValue) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& kv : extra_)
        if (kv.first == key) {
            kv.second = jsonValue;
            return;
        }
    extra_.emplace_back(key, jsonValue);
}

const char* Stats::stageName(Stage stage) {
    switch (stage) {
        case Placement:
            return "placement";
        case RayGeneration:
            return "ray_generation";
        case Visibility:
            return "visibility";
        case Film:
            return "film";
        case FileIO:
            return "file_io";
        default:
            return "unknown";
    }
}

namespace {
thread_local std::array<double, Stats::kStageCount> tThreadStageSeconds{};
}  // namespace

void Stats::addStageTime(Stage stage, double seconds) {
    if (stage < 0 || stage >= kStageCount) return;
    stageNanoseconds_[stage] += static_cast<int64_t>(seconds * 1e9);
    tThreadStageSeconds[stage] += seconds;
}

double Stats::threadStageSeconds(Stage stage) {
    if (stage < 0 || stage >= kStageCount) return 0;
    return tThreadStageSeconds[stage];
}

double Stats::stageSeconds(Stage stage) const {
    if (stage < 0 || stage >= kStageCount) return 0;
    return static_cast<double>(stageNanoseconds_[stage].load()) * 1e-9;
}

int64_t peakResidentBytes() {
    struct rusage usage {};
    if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
    return static_cast<int64_t>(usage.ru_maxrss) * 1024;  // Linux reports KiB
}

std::vector<std::string> Stats::pluginsLoaded() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return plugins_;
}

std::vector<std::string> Stats::filesRead() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return filesRead_;
}

std::vector<std::string> Stats::filesWritten() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return filesWritten_;
}

std::string Stats::toJson(double seconds) const {
    std::lock_guard<std::mutex> lock(mutex_);
    char secondsText[64];
    std::snprintf(secondsText, sizeof secondsText, "%.6f", seconds);
    std::string out = "{\n";
    out += "  \"plugins_loaded\": " + jsonList(plugins_) + ",\n";
    out += "  \"rays_traced\": " + std::to_string(raysTraced.load()) + ",\n";
    out += "  \"texels_computed\": " + std::to_string(texelsComputed.load()) + ",\n";
    out += "  \"faces_rendered\": " + std::to_string(facesRendered.load()) + ",\n";
    out += "  \"rays_blocked\": " + std::to_string(raysBlocked.load()) + ",\n";
    out += "  \"rays_culled\": " + std::to_string(raysCulled.load()) + ",\n";
    out += "  \"rays_in_open_tiles\": " + std::to_string(raysInOpenTiles.load()) + ",\n";
    out += "  \"shading_samples_dropped\": " + std::to_string(shadingSamplesDropped.load()) + ",\n";
    out += "  \"accelerator_built\": " + std::string(acceleratorBuilt ? "true" : "false") + ",\n";
    out += "  \"frames\": " + std::to_string(frames.load()) + ",\n";
    out += "  \"files_read\": " + jsonList(filesRead_) + ",\n";
    out += "  \"files_written\": " + jsonList(filesWritten_) + ",\n";
    out += "  \"stage_seconds\": {";
    for (int k = 0; k < kStageCount; ++k) {
        char value[64];
        std::snprintf(value, sizeof value, "%.6f", stageSeconds(static_cast<Stage>(k)));
        out +=
            std::string(k ? ", " : "") + jsonQuote(stageName(static_cast<Stage>(k))) + ": " + value;
    }
    out += "},\n";
    out += "  \"peak_rss_bytes\": " + std::to_string(peakResidentBytes()) + ",\n";
    for (const auto& kv : extra_) out += "  " + jsonQuote(kv.first) + ": " + kv.second + ",\n";
    out += "  \"seconds\": " + std::string(secondsText) + "\n}\n";
    return out;
}

void Stats::reset() {
    std::lock_guard<std::mutex> lock(mutex_);
    raysTraced = 0;
    texelsComputed = 0;
    facesRendered = 0;
    frames = 0;
    acceleratorBuilt = false;
    raysBlocked = 0;
    raysCulled = 0;
    raysInOpenTiles = 0;
    shadingSamplesDropped = 0;
    for (auto& ns : stageNanoseconds_) ns = 0;
    plugins_.clear();
    filesRead_.clear();
    filesWritten_.clear();
    extra_.clear();
}

std::string jsonQuote(const std::string& s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        switch (c) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\t':
                out += "\\t";
                break;
            case '\r':
                out += "\\r";
                break;
            default:
                if (c < 0x20) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\u%04x", c);
                    out += buf;
                } else {
                    out += static_cast<char>(c);
                }
        }
    }
    return out + "\"";
}

}  // namespace pbrt
