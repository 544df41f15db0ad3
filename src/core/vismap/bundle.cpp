#include "core/vismap/bundle.h"

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/image/image_io.h"
#include "core/vismap/vismap.h"

namespace pbrt {

namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'P', 'B', 'R', 'T', 'V', 'M', 'B', 'N'};
constexpr uint32_t kVersion = 1;
constexpr size_t kHeaderBytes = 8 + 4 + 4 + 8 + 8;  // magic, version, count, begin, end
constexpr size_t kEntryBytes = 8 + 8 + 8;           // index, offset, size

void putU32(std::string& out, uint32_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
}
void putU64(std::string& out, uint64_t v) {
    for (int k = 0; k < 8; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
}
uint64_t getU64(const std::string& s, size_t at) {
    uint64_t v = 0;
    for (int k = 0; k < 8; ++k)
        v |= static_cast<uint64_t>(static_cast<uint8_t>(s[at + k])) << (8 * k);
    return v;
}
uint32_t getU32(const std::string& s, size_t at) {
    uint32_t v = 0;
    for (int k = 0; k < 4; ++k)
        v |= static_cast<uint32_t>(static_cast<uint8_t>(s[at + k])) << (8 * k);
    return v;
}

}  // namespace

std::string entryBytes(const BundleChunk& chunk, const BundleChunk::Entry& entry) {
    std::ifstream in(chunk.path, std::ios::binary);
    std::string bytes(entry.size, '\0');
    if (!in.seekg(static_cast<std::streamoff>(entry.offset)) ||
        !in.read(bytes.data(), static_cast<std::streamsize>(entry.size)))
        throw VismapError(chunk.path, entry.offset,
                          "cannot read frame " + std::to_string(entry.index));
    return bytes;
}

std::string bundleChunkName(int64_t begin, int64_t end) {
    char name[64];
    std::snprintf(name, sizeof name, "frames-%012" PRId64 "-%012" PRId64 ".chunk", begin, end);
    return name;
}

std::optional<std::pair<int64_t, int64_t>> parseBundleChunkName(const std::string& name) {
    long long begin = 0, end = 0;
    int used = 0;
    if (name.size() != 38 ||
        std::sscanf(name.c_str(), "frames-%12lld-%12lld.chunk%n", &begin, &end, &used) != 2 ||
        used != 38 || begin < 0 || end <= begin || bundleChunkName(begin, end) != name)
        return std::nullopt;
    return std::make_pair(static_cast<int64_t>(begin), static_cast<int64_t>(end));
}

std::vector<std::pair<int64_t, int64_t>> bundleChunkRanges(int64_t first, int64_t last) {
    std::vector<std::pair<int64_t, int64_t>> ranges;
    for (int64_t b = first; b < last;) {
        const int64_t e = std::min(last, (b / kBundleChunkFrames + 1) * kBundleChunkFrames);
        ranges.emplace_back(b, e);
        b = e;
    }
    return ranges;
}

std::string encodeBundleChunk(int64_t begin, int64_t end, const std::vector<BundleFrame>& frames) {
    if (begin < 0 || end <= begin)
        throw std::logic_error("bundle chunk: an empty or negative range");
    for (size_t k = 0; k < frames.size(); ++k)
        if (frames[k].index < begin || frames[k].index >= end ||
            (k > 0 && frames[k].index <= frames[k - 1].index))
            throw std::logic_error("bundle chunk: frames out of order or outside the range");
    std::string out(kMagic, sizeof kMagic);
    putU32(out, kVersion);
    putU32(out, static_cast<uint32_t>(frames.size()));
    putU64(out, static_cast<uint64_t>(begin));
    putU64(out, static_cast<uint64_t>(end));
    uint64_t offset = kHeaderBytes + kEntryBytes * frames.size();
    for (const BundleFrame& f : frames) {
        putU64(out, static_cast<uint64_t>(f.index));
        putU64(out, offset);
        putU64(out, f.bytes.size());
        offset += f.bytes.size();
    }
    for (const BundleFrame& f : frames) out += f.bytes;
    putU32(out, crc32Ieee(out.data(), out.size()));
    return out;
}

BundleChunk decodeBundleChunk(const std::string& bytes, const std::string& name) {
    if (bytes.size() < kHeaderBytes + 4)
        throw VismapError(name, bytes.size(),
                          "truncated bundle chunk (" + std::to_string(bytes.size()) + " bytes)");
    if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
        throw VismapError(name, 0, "not a vismap bundle chunk (bad magic)");
    const uint32_t version = getU32(bytes, 8);
    if (version != kVersion)
        throw VismapError(
            name, 8,
            "bundle chunk version " + std::to_string(version) + " (this build reads version 1)");
    const uint32_t stored = getU32(bytes, bytes.size() - 4);
    if (crc32Ieee(bytes.data(), bytes.size() - 4) != stored)
        throw VismapError(name, bytes.size() - 4, "bundle chunk CRC mismatch (corrupt)");
    BundleChunk chunk;
    chunk.path = name;
    const uint64_t count = getU32(bytes, 12);
    chunk.begin = static_cast<int64_t>(getU64(bytes, 16));
    chunk.end = static_cast<int64_t>(getU64(bytes, 24));
    if (chunk.begin < 0 || chunk.end <= chunk.begin)
        throw VismapError(name, 16, "bundle chunk range is empty or negative");
    if (count > static_cast<uint64_t>(chunk.end - chunk.begin) ||
        kHeaderBytes + kEntryBytes * count > bytes.size() - 4)
        throw VismapError(name, 12, "bundle chunk index larger than the chunk");
    uint64_t expected = kHeaderBytes + kEntryBytes * count;
    for (uint64_t k = 0; k < count; ++k) {
        const size_t at = kHeaderBytes + kEntryBytes * k;
        BundleChunk::Entry e{static_cast<int64_t>(getU64(bytes, at)), getU64(bytes, at + 8),
                             getU64(bytes, at + 16)};
        if (e.index < chunk.begin || e.index >= chunk.end ||
            (!chunk.entries.empty() && e.index <= chunk.entries.back().index))
            throw VismapError(name, at,
                              "bundle chunk index: frame " + std::to_string(e.index) +
                                  " out of order or outside the chunk's range");
        if (e.offset != expected || e.size > bytes.size() - 4 - e.offset)
            throw VismapError(name, at + 8,
                              "bundle chunk index: frame " + std::to_string(e.index) +
                                  " is not where the index says");
        expected += e.size;
        chunk.entries.push_back(e);
    }
    if (expected != bytes.size() - 4)
        throw VismapError(name, expected, "bundle chunk: bytes after the last frame");
    return chunk;
}

BundleChunk readBundleChunk(const std::string& path, std::vector<BundleFrame>* frames) {
    const std::string bytes = readVismapBytes(path);
    BundleChunk chunk = decodeBundleChunk(bytes, path);
    if (frames) {
        frames->clear();
        for (const BundleChunk::Entry& e : chunk.entries)
            frames->push_back({e.index, bytes.substr(e.offset, e.size)});
    }
    return chunk;
}

BundleReader::BundleReader(const std::string& path, bool skipDamaged) : directory_(path) {
    std::error_code error;
    std::vector<std::string> paths;
    if (fs::is_regular_file(path, error)) {
        paths.push_back(path);  // one chunk file
    } else if (fs::is_directory(path, error)) {
        for (const fs::directory_entry& entry : fs::directory_iterator(path, error))
            if (parseBundleChunkName(entry.path().filename().string()))
                paths.push_back(entry.path().string());
        if (error)
            throw VismapError(path, VismapError::kNoOffset, "cannot list: " + error.message());
    } else {
        throw VismapError(path, VismapError::kNoOffset,
                          "no such vismap bundle (a directory of frames-*.chunk files)");
    }
    std::sort(paths.begin(), paths.end());
    for (const std::string& chunkPath : paths) {
        const auto named = parseBundleChunkName(fs::path(chunkPath).filename().string());
        BundleChunk chunk;
        try {
            chunk = readBundleChunk(chunkPath);
            const auto range = named ? *named : std::make_pair(chunk.begin, chunk.end);
            if (range.first != chunk.begin || range.second != chunk.end)
                throw VismapError(chunk.path, 16,
                                  "bundle chunk holds frames [" + std::to_string(chunk.begin) +
                                      ", " + std::to_string(chunk.end) +
                                      "), not the range its name says");
        } catch (const VismapError&) {
            if (!skipDamaged || !named) throw;
            damaged_.push_back({chunkPath, named->first, named->second});
            continue;
        }
        const size_t c = chunks_.size();
        for (size_t k = 0; k < chunk.entries.size(); ++k) {
            const int64_t index = chunk.entries[k].index;
            auto it = where_.find(index);
            if (it == where_.end()) {
                where_[index] = {c, k};
            } else if (entryBytes(chunk, chunk.entries[k]) != frameBytes(index)) {
                throw VismapError(chunk.path, chunk.entries[k].offset,
                                  "frame " + std::to_string(index) + " differs from the one in " +
                                      chunks_[it->second.first].path);
            }
        }
        chunks_.push_back(std::move(chunk));
    }
}

std::vector<int64_t> BundleReader::frames() const {
    std::vector<int64_t> out;
    out.reserve(where_.size());
    for (const auto& w : where_) out.push_back(w.first);
    return out;
}

std::string BundleReader::frameBytes(int64_t index) const {
    auto it = where_.find(index);
    if (it == where_.end())
        throw VismapError(directory_, VismapError::kNoOffset,
                          "the bundle holds no frame " + std::to_string(index));
    const BundleChunk& chunk = chunks_[it->second.first];
    const BundleChunk::Entry& entry = chunk.entries[it->second.second];
    std::shared_ptr<const std::string> bytes;
    {
        std::lock_guard<std::mutex> lock(cacheMutex_);
        for (size_t k = 0; k < cache_.size(); ++k)
            if (cache_[k].first == it->second.first) {
                bytes = cache_[k].second;
                std::rotate(cache_.begin(), cache_.begin() + long(k), cache_.begin() + long(k) + 1);
                break;
            }
    }
    if (!bytes) {  // read outside the lock: other threads go on with the chunks they have
        bytes = std::make_shared<const std::string>(readVismapBytes(chunk.path));
        std::lock_guard<std::mutex> lock(cacheMutex_);
        cache_.insert(cache_.begin(), {it->second.first, bytes});
        if (cache_.size() > kCachedChunks) cache_.pop_back();
    }
    if (entry.offset + entry.size > bytes->size())
        throw VismapError(chunk.path, entry.offset,
                          "cannot read frame " + std::to_string(index) +
                              ": the chunk is shorter than when the bundle was opened");
    return bytes->substr(entry.offset, entry.size);
}

std::string BundleReader::frameName(int64_t index) const {
    return directory_ + "[" + std::to_string(index) + "]";
}

void writeBundleChunk(const std::string& directory, int64_t begin, int64_t end,
                      const std::vector<BundleFrame>& frames) {
    const std::string bytes = encodeBundleChunk(begin, end, frames);
    const std::string path = (fs::path(directory) / bundleChunkName(begin, end)).string();
    std::error_code error;
    fs::create_directories(directory, error);
    if (error)
        throw VismapError(directory, VismapError::kNoOffset,
                          "cannot create the bundle directory: " + error.message());
    try {
        writeFileAtomically(path, bytes);
    } catch (const std::runtime_error& e) {
        throw VismapError(path, VismapError::kNoOffset, e.what());
    }
}

void BundleWriter::beginRun(int64_t begin, int64_t end) {
    std::lock_guard<std::mutex> lock(mutex_);
    inRun_ = true;
    runBegin_ = begin;
    runEnd_ = end;
}

std::pair<int64_t, int64_t> BundleWriter::rangeOf(int64_t index) const {
    if (!inRun_ || index < runBegin_ || index >= runEnd_) return {index, index + 1};
    const int64_t b = std::max(runBegin_, index / kBundleChunkFrames * kBundleChunkFrames);
    const int64_t e = std::min(runEnd_, (index / kBundleChunkFrames + 1) * kBundleChunkFrames);
    return {b, e};
}

void BundleWriter::willRender(const std::vector<int64_t>& frames) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (int64_t index : frames) {
        const auto range = rangeOf(index);
        Pending& p = pending_[range.first];
        p.begin = range.first;
        p.end = range.second;
        ++p.expected;
    }
}

const BundleReader* BundleWriter::existing() const {
    std::call_once(scanned_, [&] {
        std::error_code error;
        if (fs::is_directory(directory_, error))
            existing_ = std::make_unique<BundleReader>(directory_, /*skipDamaged=*/true);
    });
    return existing_.get();
}

std::optional<std::string> BundleWriter::existingFrame(int64_t index) const {
    const BundleReader* reader = existing();
    if (!reader || !reader->has(index)) return std::nullopt;
    return reader->frameBytes(index);
}

std::string BundleWriter::chunkPathFor(int64_t index) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& w : written_)
        if (w.first <= index && index < w.second)
            return (fs::path(directory_) / bundleChunkName(w.first, w.second)).string();
    const BundleReader* reader = existing();
    if (reader && reader->has(index)) {
        for (const BundleChunk& c : reader->chunks())
            if (c.begin <= index && index < c.end &&
                std::binary_search(c.entries.begin(), c.entries.end(),
                                   BundleChunk::Entry{index, 0, 0},
                                   [](const BundleChunk::Entry& a, const BundleChunk::Entry& b) {
                                       return a.index < b.index;
                                   }))
                return c.path;
    }
    const auto range = rangeOf(index);
    return (fs::path(directory_) / bundleChunkName(range.first, range.second)).string();
}

std::string BundleWriter::writeChunk(Pending& p) {
    // Carried over: the frames an earlier run left in the range that this run did not render.
    std::vector<BundleFrame> frames = std::move(p.frames);
    if (const BundleReader* reader = existing()) {
        std::vector<int64_t> fresh;
        fresh.reserve(frames.size());
        for (const BundleFrame& f : frames) fresh.push_back(f.index);
        std::sort(fresh.begin(), fresh.end());
        for (int64_t index : reader->frames())
            if (index >= p.begin && index < p.end &&
                !std::binary_search(fresh.begin(), fresh.end(), index))
                frames.push_back({index, reader->frameBytes(index)});
    }
    std::sort(frames.begin(), frames.end(),
              [](const BundleFrame& a, const BundleFrame& b) { return a.index < b.index; });
    writeBundleChunk(directory_, p.begin, p.end, frames);
    written_.emplace_back(p.begin, p.end);
    std::string path = (fs::path(directory_) / bundleChunkName(p.begin, p.end)).string();
    // Chunks of other ranges (or damaged ones) that this run's chunks now cover are superseded.
    if (const BundleReader* reader = existing()) {
        auto covered = [&](int64_t begin, int64_t end) {
            bool progress = true;
            while (begin < end && progress) {
                progress = false;
                for (const auto& w : written_)
                    if (w.first <= begin && begin < w.second) {
                        begin = w.second;
                        progress = true;
                    }
            }
            return begin >= end;
        };
        // A chunk of the same name as one this run wrote is that chunk, rewritten.
        auto rewritten = [&](int64_t begin, int64_t end) {
            return std::find(written_.begin(), written_.end(), std::make_pair(begin, end)) !=
                   written_.end();
        };
        std::error_code error;
        for (const BundleChunk& c : reader->chunks())
            if (!rewritten(c.begin, c.end) && covered(c.begin, c.end)) fs::remove(c.path, error);
        for (const BundleReader::Damaged& d : reader->damaged())
            if (!rewritten(d.begin, d.end) && covered(d.begin, d.end)) fs::remove(d.path, error);
    }
    return path;
}

std::vector<std::string> BundleWriter::add(int64_t index, std::string bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto range = rangeOf(index);
    auto it = pending_.find(range.first);
    if (it == pending_.end()) {
        // A frame nobody announced (a still, or a renderer without a run): its own chunk.
        Pending p;
        p.begin = range.first;
        p.end = range.second;
        p.frames.push_back({index, std::move(bytes)});
        return {writeChunk(p)};
    }
    Pending& p = it->second;
    p.frames.push_back({index, std::move(bytes)});
    if (p.frames.size() < p.expected) return {};
    std::vector<std::string> written = {writeChunk(p)};
    pending_.erase(it);
    return written;
}

std::vector<std::string> BundleWriter::finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> written;
    for (auto& entry : pending_)
        if (!entry.second.frames.empty()) written.push_back(writeChunk(entry.second));
    pending_.clear();
    return written;
}

}  // namespace pbrt
