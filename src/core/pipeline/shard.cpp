#include "core/pipeline/shard.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/image/image_io.h"

namespace pbrt {

namespace fs = std::filesystem;

std::optional<ShardSpec> parseShard(const std::string& text, std::string* error) {
    const size_t slash = text.find('/');
    auto fail = [&](const std::string& why) -> std::optional<ShardSpec> {
        if (error) *error = why;
        return std::nullopt;
    };
    if (slash == std::string::npos) return fail("needs I/N (for example 0/4), not '" + text + "'");
    auto number = [](const std::string& part, int64_t* out) {
        if (part.empty() || part.size() > 12) return false;
        for (char c : part)
            if (c < '0' || c > '9') return false;
        *out = std::stoll(part);
        return true;
    };
    ShardSpec s;
    if (!number(text.substr(0, slash), &s.index) || !number(text.substr(slash + 1), &s.count))
        return fail("needs whole numbers I/N, not '" + text + "'");
    if (s.count < 1 || s.index >= s.count) return fail("needs 0 <= I < N, not '" + text + "'");
    // shardRange multiplies frame counts (below 2^40) by indices: at most 2^20 shards.
    if (s.count > (int64_t(1) << 20))
        return fail("allows at most 1048576 shards, not '" + text + "'");
    return s;
}

void shardRange(int64_t begin, int64_t end, const ShardSpec& shard, int64_t* shardBegin,
                int64_t* shardEnd) {
    const int64_t n = std::max<int64_t>(end - begin, 0);
    // n * index fits: frame counts are far below 2^40 and shard counts below 2^20.
    *shardBegin = begin + n * shard.index / shard.count;
    *shardEnd = begin + n * (shard.index + 1) / shard.count;
}

std::optional<ManifestFile> describeFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    ManifestFile f;
    f.path = path;
    char buffer[1 << 16];
    uint64_t hash = 0xcbf29ce484222325ULL;  // FNV-1a 64 offset basis
    while (in) {
        in.read(buffer, sizeof buffer);
        const std::streamsize got = in.gcount();
        if (got <= 0) break;
        for (std::streamsize i = 0; i < got; ++i) {
            hash ^= static_cast<unsigned char>(buffer[i]);
            hash *= 0x100000001b3ULL;
        }
        f.bytes += static_cast<uint64_t>(got);
    }
    if (in.bad()) return std::nullopt;
    f.hash = hash;
    return f;
}

std::string utcTimestamp() {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return text;
}

void writeShardManifest(const std::string& path, ShardManifest m) {
    std::error_code ec;
    const fs::path dir = fs::absolute(fs::path(path), ec).parent_path();
    std::ostringstream out;
    out << "pbrt-shard-manifest\t1\n";
    for (const std::string& s : m.scenes) out << "scene\t" << s << "\n";
    out << "shard\t" << m.shard.index << "\t" << m.shard.count << "\n";
    out << "run_frames\t" << m.runBegin << "\t" << m.runEnd << "\n";
    out << "shard_frames\t" << m.shardBegin << "\t" << m.shardEnd << "\n";
    out << "host\t" << m.host << "\n";
    out << "cwd\t" << m.workingDirectory << "\n";
    out << "command";
    for (const std::string& a : m.commandLine) out << "\t" << a;
    out << "\n";
    out << "started\t" << m.started << "\n";
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.3f", m.seconds);
    out << "seconds\t" << seconds << "\n";
    for (const ManifestFrame& f : m.frames) {
        std::snprintf(seconds, sizeof seconds, "%.4f", f.seconds);
        out << "frame\t" << f.frame << "\t" << f.status << "\t" << seconds;
        for (const ManifestFile& file : f.files) {
            fs::path p = fs::absolute(fs::path(file.path), ec);
            fs::path rel = p.lexically_relative(dir);
            std::string recorded =
                (!rel.empty() && rel.native().rfind("..", 0) != 0) ? rel.string() : p.string();
            char hash[24];
            std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(file.hash));
            out << "\t" << recorded << "\t" << file.bytes << "\t" << hash;
        }
        out << "\n";
    }
    out << "end\n";
    writeFileAtomically(path, out.str());
}

ShardManifest readShardManifest(const std::string& path) {
    std::ifstream in(path);
    if (!in)
        throw std::runtime_error("cannot open manifest '" + path + "': " + std::strerror(errno));
    ShardManifest m;
    std::string line;
    int number = 0;
    bool sawEnd = false, sawHeader = false, sawShard = false, sawRun = false, sawFrames = false;
    auto fail = [&](const std::string& why) {
        throw std::runtime_error(path + ":" + std::to_string(number) + ": " + why);
    };
    auto integer = [&](const std::string& s) -> int64_t {
        try {
            size_t used = 0;
            const long long v = std::stoll(s, &used);
            if (used != s.size()) fail("'" + s + "' is not a whole number");
            return v;
        } catch (const std::exception&) {
            fail("'" + s + "' is not a whole number");
        }
        return 0;
    };
    while (std::getline(in, line)) {
        ++number;
        if (sawEnd) fail("text after the 'end' line");
        std::vector<std::string> f;
        std::string field;
        std::istringstream fields(line);
        while (std::getline(fields, field, '\t')) f.push_back(field);
        if (f.empty()) fail("empty line");
        const std::string& key = f[0];
        if (!sawHeader) {
            if (key != "pbrt-shard-manifest" || f.size() != 2 || f[1] != "1")
                fail("not a pbrt shard manifest (version 1)");
            sawHeader = true;
        } else if (key == "scene" && f.size() == 2) {
            m.scenes.push_back(f[1]);
        } else if (key == "shard" && f.size() == 3) {
            m.shard.index = integer(f[1]);
            m.shard.count = integer(f[2]);
            if (m.shard.count < 1 || m.shard.index < 0 || m.shard.index >= m.shard.count)
                fail("shard " + f[1] + " of " + f[2] + " is not 0 <= I < N");
            sawShard = true;
        } else if (key == "run_frames" && f.size() == 3) {
            m.runBegin = integer(f[1]);
            m.runEnd = integer(f[2]);
            sawRun = true;
        } else if (key == "shard_frames" && f.size() == 3) {
            m.shardBegin = integer(f[1]);
            m.shardEnd = integer(f[2]);
            sawFrames = true;
        } else if (key == "host" && f.size() <= 2) {  // an empty value has no field
            m.host = f.size() == 2 ? f[1] : "";
        } else if (key == "cwd" && f.size() <= 2) {
            m.workingDirectory = f.size() == 2 ? f[1] : "";
        } else if (key == "command") {
            m.commandLine.assign(f.begin() + 1, f.end());
        } else if (key == "started" && f.size() <= 2) {
            m.started = f.size() == 2 ? f[1] : "";
        } else if (key == "seconds" && f.size() == 2) {
            m.seconds = std::atof(f[1].c_str());
        } else if (key == "frame" && f.size() >= 4 && (f.size() - 4) % 3 == 0) {
            ManifestFrame frame;
            frame.frame = integer(f[1]);
            frame.status = f[2];
            if (frame.status != "rendered" && frame.status != "resumed" &&
                frame.status != "skipped" && frame.status != "failed" &&
                frame.status != "interrupted")
                fail("frame status '" + frame.status +
                     "' is not rendered, resumed, skipped, failed or interrupted");
            frame.seconds = std::atof(f[3].c_str());
            for (size_t k = 4; k + 2 < f.size(); k += 3) {
                ManifestFile file;
                file.path = f[k];
                file.bytes = static_cast<uint64_t>(integer(f[k + 1]));
                if (f[k + 2].size() != 16 ||
                    f[k + 2].find_first_not_of("0123456789abcdef") != std::string::npos)
                    fail("a file hash has 16 hex digits, not '" + f[k + 2] + "'");
                file.hash = std::stoull(f[k + 2], nullptr, 16);
                frame.files.push_back(file);
            }
            m.frames.push_back(frame);
        } else if (key == "end" && f.size() == 1) {
            sawEnd = true;
        } else {
            fail("unknown or malformed record '" + key + "'");
        }
    }
    if (!sawHeader) throw std::runtime_error(path + ": empty, not a pbrt shard manifest");
    if (!sawShard || !sawRun || !sawFrames)
        throw std::runtime_error(path + ": missing its shard, run_frames or shard_frames line");
    if (!sawEnd) throw std::runtime_error(path + ": truncated (no 'end' line)");
    return m;
}

}  // namespace pbrt
