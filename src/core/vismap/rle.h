// Run-length coding of binary visibility texels (the seed's "RLE encoding abstracted into a
// class and added to pbrt's core"), used by the vismap file format (core/vismap/vismap.h).
//
// A sequence of `count` texels, one byte per texel in memory (0 = blocked, anything else = 1 =
// unoccluded), is stored as the lengths of its alternating runs, starting with a run of 1s:
//
//     ones0 zeros1 ones2 zeros3 ...      each an unsigned LEB128 varint (7 bits per byte,
//                                        least significant group first, high bit = "more")
//
// Rules that make the encoding canonical (exactly one stream per texel sequence) and let the
// decoder reject damage instead of guessing:
//   - only the first run (of 1s) may be zero long; every later run is at least 1;
//   - the runs sum to exactly `count`; nothing follows the last run; count == 0 is the empty
//     stream;
//   - a varint has at most 5 bytes, its value fits in 32 bits, and it is minimal (no redundant
//     trailing 0x80 ... 0x00 groups), so one run length has one spelling.
// Hence count is limited to 2^32 - 1 texels per stream (a vismap face holds at most 2^28).
//
// Worst case (alternating texels): one byte per texel. A run of n texels costs
// ceil(bits(n) / 7) bytes: 1 byte up to 127, 2 up to 16383, 3 up to 2^21 - 1, 4 up to 2^28 - 1.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace pbrt {

// A malformed run-length stream. offset() is the byte offset within the stream where the problem
// was found; what() reads "byte <offset>: <reason>". The vismap reader rethrows it as a
// VismapError with the file name and the offset within the file.
class RleError : public std::runtime_error {
  public:
    RleError(size_t offset, const std::string& reason);
    size_t offset() const { return offset_; }
    const std::string& reason() const { return reason_; }

  private:
    size_t offset_;
    std::string reason_;
};

// The largest number of texels one stream can hold (run lengths are 32-bit).
constexpr size_t kRleMaxCount = 0xFFFFFFFFu;
// The longest varint accepted (5 bytes carry 35 bits; values above 2^32 - 1 are rejected).
constexpr size_t kRleMaxVarintBytes = 5;

// Encodes `count` texels (nonzero = 1). Throws std::length_error if count > kRleMaxCount.
std::vector<uint8_t> rleEncode(const uint8_t* bits, size_t count);
// The same, appending to `out` (no intermediate buffer).
void rleEncodeAppend(const uint8_t* bits, size_t count, std::vector<uint8_t>& out);

// Decodes a stream of exactly `size` bytes into exactly `count` texels (values 0/1) at `out`,
// which the caller has sized. Throws RleError on a truncated stream (mid-varint or fewer texels
// than count), a run overflowing count, bytes after the last run, an over-long, oversized or
// non-minimal varint, or a zero-length run other than the first. Never reads outside
// [data, data + size) nor writes outside [out, out + count).
void rleDecode(const uint8_t* data, size_t size, size_t count, uint8_t* out);
// The checks of rleDecode without writing anything: lets a reader validate a stream before it
// allocates the texels.
void rleValidate(const uint8_t* data, size_t size, size_t count);

// Reads one varint at data[pos] (pos < size), advances pos, and returns its value; throws
// RleError as rleDecode does. Exposed for tools and tests.
uint32_t rleReadVarint(const uint8_t* data, size_t size, size_t& pos);
// Appends the minimal LEB128 spelling of value.
void rleWriteVarint(uint32_t value, std::vector<uint8_t>& out);

}  // namespace pbrt
