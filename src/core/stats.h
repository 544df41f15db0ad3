// What a run did, so a test (or a curious user, via `pbrt --stats FILE`) can check that only
// what the scene calls for was simulated. One process-wide instance, shared by plugins.
#pragma once

#include <atomic>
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
};

// JSON string literal with escapes.
std::string jsonQuote(const std::string& s);

}  // namespace pbrt
