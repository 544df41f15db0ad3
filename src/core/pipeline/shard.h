// Sharding a sequence for a cluster scheduler: which frames shard I of N renders, and the
// manifest each shard leaves beside its files (docs/cluster.md).
//
// A run's frames [begin, end) are cut into N contiguous, nearly equal ranges; shard I renders
// [begin + (end - begin) I / N, begin + (end - begin) (I + 1) / N). The split depends only on
// (begin, end, I, N), so the shards' files together are exactly a single run's.
//
// The manifest is a text file, one record a line, fields separated by tabs:
//     pbrt-shard-manifest	1
//     scene	<scene file>	(one line per scene file, as given to pbrt)
//     shard	<I>	<N>
//     run_frames	<begin>	<end>		the whole run's frames (all shards)
//     shard_frames	<begin>	<end>		this shard's
//     host	<hostname>
//     cwd	<working directory of the run>
//     command	<argument>	<argument>...	(the pbrt command line, for rerunning the shard)
//     started	<UTC time, ISO 8601>
//     seconds	<wall-clock seconds of the shard>
//     frame	<i>	<status>	<seconds>	[<path>	<bytes>	<FNV-1a 64, 16 hex
//     digits>]... end
// status is rendered, resumed (complete from an earlier run), skipped (a vertex with no
// normal: no frame, not an error), failed, or interrupted (a signal stopped the shard first); paths
// are relative to the manifest's directory (or absolute when they are not below it); the hash is
// the 64-bit FNV-1a of the whole file (not a CRC-32: a vismap ends with its own CRC, so a CRC-32 of
// the whole file is the same constant for every vismap).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pbrt {

struct ShardSpec {
    int64_t index = 0, count = 1;
};

// "I/N" with 0 <= I < N; nullopt (and *error) otherwise.
std::optional<ShardSpec> parseShard(const std::string& text, std::string* error);

// Shard I's part of [begin, end).
void shardRange(int64_t begin, int64_t end, const ShardSpec& shard, int64_t* shardBegin,
                int64_t* shardEnd);

struct ManifestFile {
    std::string path;  // as recorded (relative to the manifest's directory, or absolute)
    uint64_t bytes = 0;
    uint64_t hash = 0;  // FNV-1a 64
};

struct ManifestFrame {
    int64_t frame = 0;
    std::string status;  // rendered, resumed, skipped, failed, interrupted
    double seconds = 0;
    std::vector<ManifestFile> files;
};

struct ShardManifest {
    std::vector<std::string> scenes;
    ShardSpec shard;
    int64_t runBegin = 0, runEnd = 0, shardBegin = 0, shardEnd = 0;
    std::string host, started, workingDirectory;
    std::vector<std::string> commandLine;  // argv of the run (argv[0] first)
    double seconds = 0;
    std::vector<ManifestFrame> frames;
};

// The file's size and hash; nullopt if it cannot be read.
std::optional<ManifestFile> describeFile(const std::string& path);

// Writes the manifest atomically; file paths in `manifest` are as the run wrote them (relative
// to the working directory) and are recorded relative to the manifest's directory.
void writeShardManifest(const std::string& path, ShardManifest manifest);
// Throws std::runtime_error naming the file and the line for anything malformed.
ShardManifest readShardManifest(const std::string& path);

// The current UTC time as 2026-12-14T21:09:03Z.
std::string utcTimestamp();

}  // namespace pbrt
