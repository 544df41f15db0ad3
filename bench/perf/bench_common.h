// What the benchmark subcommands share: a wall clock, command-line arguments, JSON output.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

namespace pbrt {
struct Geometry;
}

namespace pbrt::bench {

// The sequence renderer's frames (camera-to-world) for the first `count` usable vertices of
// shape 0 (core/geometry/vertex_frames.h); defined in pbrt_bench.cpp.
std::vector<glm::dmat4> vertexFrames(const Geometry& geometry, int64_t count);

class Timer {
  public:
    Timer() : start_(std::chrono::steady_clock::now()) {}
    double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }

  private:
    std::chrono::steady_clock::time_point start_;
};

// "--name value" options, "--flag" flags and positional arguments.
class Args {
  public:
    Args(int argc, char** argv) : args_(argv, argv + argc) {}

    bool flag(const std::string& name) const {
        for (const std::string& a : args_)
            if (a == name) return true;
        return false;
    }
    std::string text(const std::string& name, const std::string& fallback) const {
        for (size_t k = 0; k + 1 < args_.size(); ++k)
            if (args_[k] == name) return args_[k + 1];
        return fallback;
    }
    int64_t integer(const std::string& name, int64_t fallback) const {
        const std::string t = text(name, "");
        if (t.empty()) return fallback;
        size_t used = 0;
        const int64_t v = std::stoll(t, &used);
        if (used != t.size()) throw std::runtime_error(name + " needs an integer, not '" + t + "'");
        return v;
    }
    // "1,2,4"
    std::vector<int64_t> integers(const std::string& name, std::vector<int64_t> fallback) const {
        const std::string t = text(name, "");
        if (t.empty()) return fallback;
        std::vector<int64_t> out;
        size_t start = 0;
        while (start <= t.size()) {
            size_t comma = t.find(',', start);
            if (comma == std::string::npos) comma = t.size();
            out.push_back(std::stoll(t.substr(start, comma - start)));
            start = comma + 1;
        }
        return out;
    }
    // Arguments that are neither options nor their values.
    std::vector<std::string> positionals() const {
        std::vector<std::string> out;
        for (size_t k = 0; k < args_.size(); ++k) {
            if (args_[k].rfind("--", 0) == 0) {
                if (k + 1 < args_.size() && args_[k + 1].rfind("--", 0) != 0 && !isFlag(args_[k]))
                    ++k;
                continue;
            }
            out.push_back(args_[k]);
        }
        return out;
    }
    std::string positional(size_t index) const {
        std::vector<std::string> p = positionals();
        if (index >= p.size())
            throw std::runtime_error("missing argument " + std::to_string(index + 1));
        return p[index];
    }

  private:
    static bool isFlag(const std::string& a) { return a == "--global" || a == "--no-cull"; }
    std::vector<std::string> args_;
};

// One flat JSON object, keys in insertion order.
class Json {
  public:
    void add(const std::string& key, const std::string& value) { raw(key, quote(value)); }
    void add(const std::string& key, const char* value) { raw(key, quote(value)); }
    void add(const std::string& key, int64_t value) { raw(key, std::to_string(value)); }
    void add(const std::string& key, int value) { raw(key, std::to_string(value)); }
    void add(const std::string& key, double value) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.6g", value);
        raw(key, buf);
    }
    void addRaw(const std::string& key, const std::string& json) { raw(key, json); }
    std::string str() const { return "{" + body_ + "}"; }

  private:
    void raw(const std::string& key, const std::string& value) {
        body_ += (body_.empty() ? "" : ", ") + quote(key) + ": " + value;
    }
    static std::string quote(const std::string& s) {
        std::string out = "\"";
        for (char c : s) {
            if (c == '"' || c == '\\') out += '\\';
            out += c;
        }
        return out + "\"";
    }
    std::string body_;
};

}  // namespace pbrt::bench
