#include "core/vismap/rle.h"

#include <cstring>

namespace pbrt {

RleError::RleError(size_t offset, const std::string& reason)
    : std::runtime_error("byte " + std::to_string(offset) + ": " + reason),
      offset_(offset),
      reason_(reason) {}

void rleWriteVarint(uint32_t value, std::vector<uint8_t>& out) {
    while (value >= 0x80) {
        out.push_back(static_cast<uint8_t>((value & 0x7F) | 0x80));
        value >>= 7;
    }
    out.push_back(static_cast<uint8_t>(value));
}

uint32_t rleReadVarint(const uint8_t* data, size_t size, size_t& pos) {
    const size_t start = pos;
    uint64_t value = 0;
    for (size_t i = 0;; ++i) {
        if (i == kRleMaxVarintBytes)
            throw RleError(start, "over-long run length (more than " +
                                      std::to_string(kRleMaxVarintBytes) + " varint bytes)");
        if (pos >= size)
            throw RleError(pos,
                           "truncated: the stream ends inside a run length that began at byte " +
                               std::to_string(start));
        const uint8_t byte = data[pos++];
        value |= static_cast<uint64_t>(byte & 0x7F) << (7 * i);
        if ((byte & 0x80) == 0) {
            if (byte == 0 && i > 0)
                throw RleError(start, "non-minimal run length (redundant trailing varint byte)");
            if (value > 0xFFFFFFFFu)
                throw RleError(start,
                               "run length " + std::to_string(value) + " does not fit in 32 bits");
            return static_cast<uint32_t>(value);
        }
    }
}

void rleEncodeAppend(const uint8_t* bits, size_t count, std::vector<uint8_t>& out) {
    if (count > kRleMaxCount)
        throw std::length_error("rleEncode: " + std::to_string(count) +
                                " texels exceed the limit of " + std::to_string(kRleMaxCount));
    size_t i = 0;
    bool one = true;  // the first run counts 1s and may be empty
    while (i < count) {
        size_t j = i;
        if (one) {
            while (j < count && bits[j] != 0) ++j;
        } else {
            while (j < count && bits[j] == 0) ++j;
        }
        rleWriteVarint(static_cast<uint32_t>(j - i), out);
        i = j;
        one = !one;
    }
}

std::vector<uint8_t> rleEncode(const uint8_t* bits, size_t count) {
    std::vector<uint8_t> out;
    rleEncodeAppend(bits, count, out);
    return out;
}

namespace {

// Walks the runs; writes them to out unless out is null (validation only).
void decodeRuns(const uint8_t* data, size_t size, size_t count, uint8_t* out) {
    size_t pos = 0, filled = 0;
    bool one = true;
    bool first = true;
    while (filled < count) {
        if (pos >= size)
            throw RleError(pos, "truncated: the stream ends after " + std::to_string(filled) +
                                    " of " + std::to_string(count) + " texels");
        const size_t runStart = pos;
        // Most runs fit one varint byte: read those here, the rest (and every error) there.
        const uint32_t run = data[pos] < 0x80 ? data[pos++] : rleReadVarint(data, size, pos);
        if (run == 0 && !first)
            throw RleError(runStart, "zero-length run (only the first run, of 1s, may be empty)");
        if (run > count - filled)
            throw RleError(runStart, "run of " + std::to_string(run) + " texels overflows the " +
                                         std::to_string(count) + " declared texels (" +
                                         std::to_string(count - filled) + " remain)");
        if (out) std::memset(out + filled, one ? 1 : 0, run);
        filled += run;
        one = !one;
        first = false;
    }
    if (pos != size)
        throw RleError(pos, std::to_string(size - pos) +
                                " unexpected byte(s) after the last run (all " +
                                std::to_string(count) + " texels are already decoded)");
}

}  // namespace

void rleDecode(const uint8_t* data, size_t size, size_t count, uint8_t* out) {
    decodeRuns(data, size, count, out);
}

void rleValidate(const uint8_t* data, size_t size, size_t count) {
    decodeRuns(data, size, count, nullptr);
}

}  // namespace pbrt
