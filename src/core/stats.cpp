#include "core/stats.h"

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
    out += "  \"accelerator_built\": " + std::string(acceleratorBuilt ? "true" : "false") + ",\n";
    out += "  \"frames\": " + std::to_string(frames.load()) + ",\n";
    out += "  \"files_read\": " + jsonList(filesRead_) + ",\n";
    out += "  \"files_written\": " + jsonList(filesWritten_) + ",\n";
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
