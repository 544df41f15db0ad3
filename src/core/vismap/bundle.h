// Vismap bundles: the frames of a sequence in a few files. A bundle is a directory, named by the
// film's filename (a name ending in ".vismaps", for example bunny.vismaps), of chunk files; a
// chunk holds the frames of one range [begin, end) of frame indices, each frame as the bytes of
// a whole vismap file (its header, encoding and CRC kept), behind an index for random access by
// frame index, and ends with a CRC-32 of the chunk (docs/formats.md, "Bundles").
//
// A run writes one chunk per kBundleChunkFrames frame indices (the range [k K, (k + 1) K) cut to
// the frames of the run, or of the shard), each whole under a temporary name and then renamed:
// every chunk on disk is complete and valid, and a run stopped at any moment (SIGKILL, a full
// disk) leaves a bundle that lacks only the chunks it had not finished; --resume renders
// exactly their frames. Shards write disjoint chunks (their ranges do not overlap), so they may
// share one bundle directory; `pbrt-vismap merge` rewrites the chunks of shards into those a
// single run writes, byte for byte.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/image/image_io.h"

namespace pbrt {

constexpr int64_t kBundleChunkFrames = 1024;
// A bundle's name ends in ".vismaps": isBundlePath (core/image/image_io.h, the file-name rules).

// "frames-000000001024-000000002048.chunk": the chunk of frames [begin, end); and its inverse
// (nullopt for any other name).
std::string bundleChunkName(int64_t begin, int64_t end);
std::optional<std::pair<int64_t, int64_t>> parseBundleChunkName(const std::string& name);

// The canonical chunk ranges of the frames [first, last) (a run's, or a shard's): the
// multiples of kBundleChunkFrames cut to the range.
std::vector<std::pair<int64_t, int64_t>> bundleChunkRanges(int64_t first, int64_t last);

struct BundleFrame {
    int64_t index = 0;
    std::string bytes;  // a whole vismap file
};

// A chunk's bytes from its range and frames (sorted by index, distinct, inside the range).
std::string encodeBundleChunk(int64_t begin, int64_t end, const std::vector<BundleFrame>& frames);

// A chunk as read: its range and each frame's place in the file.
struct BundleChunk {
    std::string path;
    int64_t begin = 0, end = 0;
    struct Entry {
        int64_t index;
        uint64_t offset, size;
    };
    std::vector<Entry> entries;  // sorted by index
};

// Reads and checks a chunk's bytes (magic, version, index, every frame inside the file, the
// CRC); throws VismapError naming `name` and the byte offset.
BundleChunk decodeBundleChunk(const std::string& bytes, const std::string& name);
// One frame's bytes, read from the chunk's file.
std::string entryBytes(const BundleChunk& chunk, const BundleChunk::Entry& entry);
// decodeBundleChunk of the file, and its frames' bytes when `frames` is given.
BundleChunk readBundleChunk(const std::string& path, std::vector<BundleFrame>* frames = nullptr);

// A bundle directory as read: every chunk in it, each frame's chunk. Chunks whose ranges
// overlap (a resume that re-chunked, between its rename and its cleanup) are allowed when the
// frames they share are identical; the first chunk in name order is then used.
class BundleReader {
  public:
    // A bundle directory, or one chunk file. Throws VismapError for a path that is neither,
    // and for any chunk that is not whole and valid.
    // With `skipDamaged` (a resume's scan), a chunk that is not whole and valid is listed in
    // damaged() and its frames count as missing, instead.
    explicit BundleReader(const std::string& path, bool skipDamaged = false);
    // The damaged chunks skipped: path and the range their names say.
    struct Damaged {
        std::string path;
        int64_t begin, end;
    };
    const std::vector<Damaged>& damaged() const { return damaged_; }
    const std::string& directory() const { return directory_; }
    const std::vector<BundleChunk>& chunks() const { return chunks_; }
    // The frame indices the bundle holds, ascending.
    std::vector<int64_t> frames() const;
    bool has(int64_t index) const { return where_.count(index) != 0; }
    // The frame's vismap file bytes (checked by the caller's decoder); throws for a frame the
    // bundle does not hold.
    std::string frameBytes(int64_t index) const;
    // A name for messages: "<directory>[<index>]".
    std::string frameName(int64_t index) const;

  private:
    std::string directory_;
    std::vector<BundleChunk> chunks_;
    std::vector<Damaged> damaged_;
    std::map<int64_t, std::pair<size_t, size_t>> where_;  // index -> (chunk, entry)
    // The bytes of the chunks last read from (the most recent first): readers take a bundle's
    // frames in order, a few threads at a time, and opening and seeking the file for each frame
    // cost more than decoding it.
    static constexpr size_t kCachedChunks = 4;
    mutable std::mutex cacheMutex_;
    mutable std::vector<std::pair<size_t, std::shared_ptr<const std::string>>> cache_;
};

// Writes a chunk whole: under a temporary name in the directory (made if missing), then
// renamed; throws VismapError on failure (a full disk leaves no partial chunk).
void writeBundleChunk(const std::string& directory, int64_t begin, int64_t end,
                      const std::vector<BundleFrame>& frames);

// Writes a run's frames into a bundle directory, chunk by chunk, for the vismap films. Frames
// arrive in any order from any thread; a chunk is written once every frame the run renders in
// its range has arrived, with the frames an earlier run left in that range (a --resume) carried
// over, and chunks it supersedes (other ranges, wholly covered by what this run wrote) removed
// after it is in place. Without a run (a still), each frame is its own chunk.
class BundleWriter {
  public:
    explicit BundleWriter(std::string directory) : directory_(std::move(directory)) {}

    // The frames [begin, end) are this run's (the shard's part of the range): chunks are cut at
    // the multiples of kBundleChunkFrames inside it.
    void beginRun(int64_t begin, int64_t end);
    // The frames the run renders (after --resume), so that a chunk is written when its last one
    // arrives.
    void willRender(const std::vector<int64_t>& frames);
    // Adds a frame (the bytes of its vismap file); returns the chunk files written now.
    std::vector<std::string> add(int64_t index, std::string bytes);
    // Writes the chunks still held (a stopped run's): returns the files written.
    std::vector<std::string> finish();

    // The bytes of the frame in the bundle as it was when the run began (for --resume), if any.
    std::optional<std::string> existingFrame(int64_t index) const;
    // The chunk file that holds the frame: the one on disk that does, else the one this run
    // writes it to.
    std::string chunkPathFor(int64_t index) const;

  private:
    struct Pending {
        int64_t begin = 0, end = 0;
        size_t expected = 0;  // frames this run renders in the range
        std::vector<BundleFrame> frames;
    };
    std::pair<int64_t, int64_t> rangeOf(int64_t index) const;
    const BundleReader* existing() const;  // the bundle as the run found it; null if none
    std::string writeChunk(Pending& pending);

    std::string directory_;
    bool inRun_ = false;
    int64_t runBegin_ = 0, runEnd_ = 0;
    mutable std::mutex mutex_;
    mutable std::once_flag scanned_;
    mutable std::unique_ptr<BundleReader> existing_;
    std::map<int64_t, Pending> pending_;  // by chunk begin
    std::vector<std::pair<int64_t, int64_t>> written_;
};

}  // namespace pbrt
