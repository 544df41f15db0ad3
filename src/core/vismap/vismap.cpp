#include "core/vismap/vismap.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <glm/geometric.hpp>

#include "core/hemicube/hemicube.h"
#include "core/image/image_io.h"
#include "core/vismap/rle.h"

namespace pbrt {

// ---- The bytes (docs/formats.md) --------------------------------------------------------------
namespace {

constexpr uint8_t kMagic[8] = {0x89, 'V', 'I', 'S', 'M', 'A', 'P', '\n'};

// Offsets of the fixed header fields.
constexpr size_t kOffVersion = 8;         // u32
constexpr size_t kOffFlags = 12;          // u32
constexpr size_t kOffFileSize = 16;       // u64
constexpr size_t kOffFrameType = 24;      // u8
constexpr size_t kOffLayout = 25;         // u8
constexpr size_t kOffFaceOrder = 26;      // u8
constexpr size_t kOffTexelEncoding = 27;  // u8
constexpr size_t kOffWidth = 28;          // u32
constexpr size_t kOffHeight = 32;         // u32
constexpr size_t kOffFaceCount = 36;      // u32
constexpr size_t kOffFrameIndex = 40;     // i64
constexpr size_t kOffPosition = 48;       // 3 x f64
constexpr size_t kOffView = 72;           // 3 x f64
constexpr size_t kOffUp = 96;             // 3 x f64
constexpr size_t kHeaderBytes = 120;      // version 1: the fixed fields above
// Version 2 extends the header (CoverageFloat files only) with the exact fractions.
constexpr size_t kOffExactVisible = 120;  // f64
constexpr size_t kOffExactCosine = 128;   // f64
constexpr size_t kHeaderBytesV2 = 136;
constexpr size_t kCrcBytes = 4;
// The bytes of the one NaN the format stores (a quiet NaN, sign 0, payload 0).
constexpr uint64_t kCanonicalNaN = 0x7FF8000000000000ull;
// The bytes of a coverage value -0.0, which the format does not store (the writer stores +0).
constexpr uint32_t kFloatNegativeZero = 0x80000000u;

size_t headerBytesFor(uint32_t version) {
    return version >= 2 ? kHeaderBytesV2 : kHeaderBytes;
}

// Face order codes.
constexpr uint8_t kFaceOrderNone = 0;    // a single image
constexpr uint8_t kFaceOrderOpenGL = 1;  // +X, -X, +Y, -Y, +Z, -Z (Local: the first five)

void putU8(std::string& out, uint8_t v) {
    out.push_back(static_cast<char>(v));
}
void putU32(std::string& out, uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void putU64(std::string& out, uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void putF64(std::string& out, double d) {
    uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    putU64(out, bits);
}
void putVec(std::string& out, const glm::dvec3& v) {
    putF64(out, v.x);
    putF64(out, v.y);
    putF64(out, v.z);
}
// An optional exact fraction: NaN as the canonical quiet NaN, anything else bit for bit.
void putExact(std::string& out, double d) {
    if (std::isnan(d))
        putU64(out, kCanonicalNaN);
    else
        putF64(out, d);
}
void putF32(std::vector<uint8_t>& out, float f) {
    uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>((bits >> (8 * i)) & 0xFF));
}
void patchU64(std::string& out, size_t at, uint64_t v) {
    for (int i = 0; i < 8; ++i) out[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

// Callers check bounds first.
const uint8_t* bytesOf(const std::string& s) {
    return reinterpret_cast<const uint8_t*>(s.data());
}
uint32_t getU32(const std::string& s, size_t at) {
    const uint8_t* p = bytesOf(s) + at;
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(p[i]) << (8 * i);
    return v;
}
uint64_t getU64(const std::string& s, size_t at) {
    const uint8_t* p = bytesOf(s) + at;
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
    return v;
}
double getF64(const std::string& s, size_t at) {
    uint64_t bits = getU64(s, at);
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
}
glm::dvec3 getVec(const std::string& s, size_t at) {
    return {getF64(s, at), getF64(s, at + 8), getF64(s, at + 16)};
}

std::string hex32(uint32_t v) {
    std::ostringstream os;
    os << "0x" << std::hex << v;
    return os.str();
}

// Eight tables for the CRC, eight bytes a step ("slicing by 8"): table[0] is the classic
// byte-at-a-time table, table[k][n] the CRC of byte n followed by k zero bytes.
using CrcTables = std::array<std::array<uint32_t, 256>, 8>;
CrcTables makeCrcTables() {
    CrcTables t{};
    for (uint32_t n = 0; n < 256; ++n) {
        uint32_t c = n;
        for (int k = 0; k < 8; ++k) c = (c & 1) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
        t[0][n] = c;
    }
    for (uint32_t n = 0; n < 256; ++n)
        for (int k = 1; k < 8; ++k) t[k][n] = (t[k - 1][n] >> 8) ^ t[0][t[k - 1][n] & 0xFF];
    return t;
}

std::string numberText(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

// Header checks shared by the writer (offsets not reported; the version is not checked, the
// writer sets it) and the reader (offsets of the fields in the file; the version's range was
// checked before, its pairing with the encoding is checked here).
void checkHeader(const VismapHeader& h, const std::string& name, bool inFile) {
    auto fail = [&](size_t offset, const std::string& reason) {
        throw VismapError(name, inFile ? offset : VismapError::kNoOffset, reason);
    };
    const uint8_t type = static_cast<uint8_t>(h.frameType);
    if (type > static_cast<uint8_t>(VismapFrameType::Global))
        fail(kOffFrameType,
             "unknown frame type " + std::to_string(type) + " (0 = image, 1 = local, 2 = global)");
    const uint8_t encoding = static_cast<uint8_t>(h.texelEncoding);
    if (h.texelEncoding == VismapTexelEncoding::Coverage16)
        fail(kOffTexelEncoding,
             "texel encoding 1 (16-bit quantized coverage) is reserved for a later version and "
             "not supported; only texel encodings 0 (binary run-length) and 2 (float coverage) "
             "are");
    if (h.texelEncoding != VismapTexelEncoding::BinaryRle &&
        h.texelEncoding != VismapTexelEncoding::CoverageFloat)
        fail(kOffTexelEncoding, "unknown texel encoding " + std::to_string(encoding) +
                                    "; only texel encodings 0 (binary run-length) and 2 (float "
                                    "coverage) are supported");
    if (inFile && h.version != vismapVersionFor(h.texelEncoding))
        fail(kOffTexelEncoding,
             h.texelEncoding == VismapTexelEncoding::BinaryRle
                 ? "texel encoding 0 (binary run-length) is stored as format version 1, but the "
                   "file is version " +
                       std::to_string(h.version)
                 : "texel encoding 2 (float coverage) needs format version 2, but the file is "
                   "version " +
                       std::to_string(h.version));
    if (h.flags & kVismapReservedFlagsMask)
        fail(kOffFlags, "reserved flag bits " + hex32(h.flags & kVismapReservedFlagsMask) +
                            " are set (versions 1 and 2 define none)");
    if (h.width < 1 || h.width > kVismapMaxSide)
        fail(kOffWidth, "width " + std::to_string(h.width) + " is outside [1, " +
                            std::to_string(kVismapMaxSide) + "]");
    if (h.height < 1 || h.height > kVismapMaxSide)
        fail(kOffHeight, "height " + std::to_string(h.height) + " is outside [1, " +
                             std::to_string(kVismapMaxSide) + "]");
    if (uint64_t(h.width) * h.height > kVismapMaxTexelsPerFace)
        fail(kOffWidth, std::to_string(h.width) + " x " + std::to_string(h.height) +
                            " texels per face exceed the limit of 16384 x 16384");
    if (h.frameType != VismapFrameType::Image) {
        if (h.width != h.height)
            fail(kOffHeight, "a " + vismapFrameTypeName(h.frameType) +
                                 " frame has square faces, not " + std::to_string(h.width) + " x " +
                                 std::to_string(h.height));
        if (h.frameType == VismapFrameType::Local && h.width % 2 != 0)
            fail(kOffWidth,
                 "a local hemicube needs an even resolution (the horizon falls on a "
                 "texel edge), not " +
                     std::to_string(h.width));
    }
    const uint32_t faces = vismapFaceCount(h.frameType);
    if (h.faceCount != faces)
        fail(kOffFaceCount, "a " + vismapFrameTypeName(h.frameType) + " frame has " +
                                std::to_string(faces) + " face(s), not " +
                                std::to_string(h.faceCount));
    auto finite = [](const glm::dvec3& v) {
        return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    };
    if (!finite(h.position)) fail(kOffPosition, "the frame position is not finite");
    if (!finite(h.view)) fail(kOffView, "the frame view vector is not finite");
    if (!finite(h.up)) fail(kOffUp, "the frame up vector is not finite");
    const bool coverage = h.texelEncoding == VismapTexelEncoding::CoverageFloat;
    auto checkExact = [&](double v, size_t offset, const char* what) {
        if (std::isnan(v)) return;
        if (!coverage)
            fail(offset, std::string("the exact ") + what +
                             " is given, but only a coverage-float map stores exact fractions");
        if (!(v >= 0 && v <= 1))
            fail(offset, std::string("the exact ") + what + " " + numberText(v) +
                             " is neither NaN (not given) nor in [0, 1]");
    };
    checkExact(h.exactVisible, kOffExactVisible, "visible fraction");
    checkExact(h.exactCosineWeighted, kOffExactCosine, "cosine-weighted visible fraction");
}

// Zeroes the texels of an R x R face outside `keep`, a row span at a time.
template <typename T>
void clearOutside(T* face, int R, const TexelRange& keep) {
    for (int j = 0; j < R; ++j) {
        T* row = face + size_t(j) * R;
        if (j < keep.j0 || j >= keep.j1 || keep.empty()) {
            std::fill(row, row + R, T(0));
            continue;
        }
        std::fill(row, row + keep.i0, T(0));
        std::fill(row + keep.i1, row + R, T(0));
    }
}

// CoverageFloat face streams (docs/formats.md): runs of equal values, each a varint run length
// (>= 1, rle.h's spelling) then the value as float32 little-endian; neighbouring runs differ
// (bit for bit); values finite in [0, 1], never -0.0.
void coverageEncodeAppend(const float* values, size_t count, std::vector<uint8_t>& out) {
    auto bitsOf = [](float f) {
        uint32_t b;
        std::memcpy(&b, &f, sizeof b);
        return b == kFloatNegativeZero ? 0u : b;  // -0.0 is stored as +0
    };
    size_t i = 0;
    while (i < count) {
        const uint32_t bits = bitsOf(values[i]);
        size_t j = i + 1;
        while (j < count && bitsOf(values[j]) == bits) ++j;
        rleWriteVarint(static_cast<uint32_t>(j - i), out);
        float v;
        std::memcpy(&v, &bits, sizeof v);
        putF32(out, v);
        i = j;
    }
}

// Walks a coverage stream of exactly `size` bytes holding exactly `count` texels, writing them
// to out unless it is null (validation only). Throws RleError with the offset in the stream.
void coverageDecodeRuns(const uint8_t* data, size_t size, size_t count, float* out) {
    size_t pos = 0, filled = 0;
    bool first = true;
    uint32_t previous = 0;
    while (filled < count) {
        if (pos >= size)
            throw RleError(pos, "truncated: the stream ends after " + std::to_string(filled) +
                                    " of " + std::to_string(count) + " texels");
        const size_t runStart = pos;
        const uint32_t run = rleReadVarint(data, size, pos);
        if (run == 0) throw RleError(runStart, "zero-length run");
        if (run > count - filled)
            throw RleError(runStart, "run of " + std::to_string(run) + " texels overflows the " +
                                         std::to_string(count) + " declared texels (" +
                                         std::to_string(count - filled) + " remain)");
        if (size - pos < 4)
            throw RleError(pos,
                           "truncated: the stream ends inside the coverage value of the "
                           "run that began at byte " +
                               std::to_string(runStart));
        const uint32_t bits = uint32_t(data[pos]) | uint32_t(data[pos + 1]) << 8 |
                              uint32_t(data[pos + 2]) << 16 | uint32_t(data[pos + 3]) << 24;
        float value;
        std::memcpy(&value, &bits, sizeof value);
        if (!std::isfinite(value))
            throw RleError(pos, "coverage value " + hex32(bits) + " is not finite");
        if (bits == kFloatNegativeZero)
            throw RleError(pos, "coverage value -0 (the format stores +0 only)");
        if (!(value >= 0 && value <= 1))
            throw RleError(pos, "coverage value " + numberText(value) + " is outside [0, 1]");
        if (!first && bits == previous)
            throw RleError(runStart,
                           "run repeats the value of the run before it (runs of "
                           "equal values are merged)");
        if (out) std::fill(out + filled, out + filled + run, value);
        pos += 4;
        filled += run;
        previous = bits;
        first = false;
    }
    if (pos != size)
        throw RleError(pos, std::to_string(size - pos) +
                                " unexpected byte(s) after the last run (all " +
                                std::to_string(count) + " texels are already decoded)");
}

std::string encodeImpl(const Vismap& map, const std::string& name) {
    const VismapHeader& h = map.header;
    checkHeader(h, name, false);
    const bool coverage = h.texelEncoding == VismapTexelEncoding::CoverageFloat;
    auto fail = [&](const std::string& reason) {
        throw VismapError(name, VismapError::kNoOffset, reason);
    };
    const size_t faceCount = coverage ? map.coverage.size() : map.faces.size();
    if (faceCount != h.faceCount)
        fail("the header declares " + std::to_string(h.faceCount) + " face(s) but the map holds " +
             std::to_string(faceCount) + (coverage ? " coverage array(s)" : ""));
    if (!coverage && !map.coverage.empty())
        fail("a " + vismapTexelEncodingName(h.texelEncoding) +
             " map holds coverage arrays (set header.texelEncoding to CoverageFloat, or use "
             "makeCoverageVismap)");
    const size_t texels = size_t(h.width) * h.height;
    auto texelName = [&](const char* faceName, size_t k) {
        return std::string("face ") + faceName + " texel (" + std::to_string(k % h.width) + ", " +
               std::to_string(k / h.width) + ")";
    };
    for (size_t f = 0; f < faceCount; ++f) {
        const size_t size = coverage ? map.coverage[f].size() : map.faces[f].size();
        const char* faceName = vismapFaceName(h.frameType, static_cast<int>(f));
        if (size != texels)
            fail(std::string("face ") + faceName + " holds " + std::to_string(size) +
                 " texels, not " + std::to_string(h.width) + " x " + std::to_string(h.height));
        if (coverage) {
            const std::vector<float>& face = map.coverage[f];
            for (size_t k = 0; k < texels; ++k)
                if (!(face[k] >= 0 && face[k] <= 1))
                    fail(texelName(faceName, k) + " has coverage " + numberText(face[k]) +
                         ", not a value in [0, 1]");
            continue;
        }
        const std::vector<uint8_t>& face = map.faces[f];
        // The common case, all texels 0 or 1, in one pass without a branch per texel.
        uint8_t any = 0;
        for (size_t k = 0; k < texels; ++k) any |= face[k];
        if (any <= 1) continue;
        for (size_t k = 0; k < texels; ++k)
            if (face[k] > 1)
                fail(texelName(faceName, k) + " is " + std::to_string(face[k]) + ", not 0 or 1");
    }

    const uint32_t version = vismapVersionFor(h.texelEncoding);
    std::string out;
    out.append(reinterpret_cast<const char*>(kMagic), sizeof kMagic);
    putU32(out, version);
    putU32(out, h.flags);
    putU64(out, 0);  // file size, patched below
    putU8(out, static_cast<uint8_t>(h.frameType));
    putU8(out, static_cast<uint8_t>(vismapLayout(h.frameType)));
    putU8(out, h.frameType == VismapFrameType::Image ? kFaceOrderNone : kFaceOrderOpenGL);
    putU8(out, static_cast<uint8_t>(h.texelEncoding));
    putU32(out, h.width);
    putU32(out, h.height);
    putU32(out, h.faceCount);
    putU64(out, static_cast<uint64_t>(h.frameIndex));
    putVec(out, h.position);
    putVec(out, h.view);
    putVec(out, h.up);
    if (version >= 2) {
        putExact(out, h.exactVisible);
        putExact(out, h.exactCosineWeighted);
    }

    std::vector<uint8_t> masked, stream;
    std::vector<float> maskedCoverage;
    for (size_t f = 0; f < faceCount; ++f) {
        const bool clip =
            h.frameType == VismapFrameType::Local &&
            localTexelRange(static_cast<CubeFace>(f), int(h.width)).count() != int64_t(texels);
        const TexelRange above =
            clip ? localTexelRange(static_cast<CubeFace>(f), int(h.width)) : TexelRange{};
        stream.clear();
        if (coverage) {
            const float* values = map.coverage[f].data();
            if (clip) {
                maskedCoverage.assign(map.coverage[f].begin(), map.coverage[f].end());
                clearOutside(maskedCoverage.data(), int(h.width), above);
                values = maskedCoverage.data();
            }
            coverageEncodeAppend(values, texels, stream);
        } else {
            const uint8_t* texelData = map.faces[f].data();
            if (clip) {
                masked.assign(map.faces[f].begin(), map.faces[f].end());
                clearOutside(masked.data(), int(h.width), above);
                texelData = masked.data();
            }
            rleEncodeAppend(texelData, texels, stream);
        }
        if (stream.size() > 0xFFFFFFFFu)
            fail(std::string("face ") + vismapFaceName(h.frameType, static_cast<int>(f)) +
                 " encodes to more than 2^32 - 1 bytes");
        putU32(out, static_cast<uint32_t>(stream.size()));
        out.append(reinterpret_cast<const char*>(stream.data()), stream.size());
    }
    patchU64(out, kOffFileSize, out.size() + kCrcBytes);
    putU32(out, crc32Ieee(out.data(), out.size()));
    return out;
}

}  // namespace

// ---- Public API -------------------------------------------------------------------------------

std::string vismapFrameTypeName(VismapFrameType t) {
    switch (t) {
        case VismapFrameType::Image:
            return "image";
        case VismapFrameType::Local:
            return "local";
        case VismapFrameType::Global:
            return "global";
    }
    return "frame type " + std::to_string(static_cast<int>(t));
}

std::string vismapTexelEncodingName(VismapTexelEncoding e) {
    switch (e) {
        case VismapTexelEncoding::BinaryRle:
            return "binary-rle";
        case VismapTexelEncoding::Coverage16:
            return "coverage-16";
        case VismapTexelEncoding::CoverageFloat:
            return "coverage-float";
    }
    return "texel encoding " + std::to_string(static_cast<int>(e));
}

VismapError::VismapError(const std::string& name, uint64_t offset, const std::string& reason)
    : std::runtime_error(
          name + ": " +
          (offset == kNoOffset ? std::string() : "byte " + std::to_string(offset) + ": ") + reason),
      name_(name),
      offset_(offset),
      reason_(reason) {}

const char* vismapFaceName(VismapFrameType type, int face) {
    if (type == VismapFrameType::Image) return "image";
    std::optional<CubeFace> cubeFace = cubeFaceFromIndex(face);
    return cubeFace ? cubeFaceName(*cubeFace) : "?";
}

uint32_t vismapFaceCount(VismapFrameType type) {
    switch (type) {
        case VismapFrameType::Image:
            return 1;
        case VismapFrameType::Local:
            return kLocalFaceCount;
        case VismapFrameType::Global:
            return kCubeFaceCount;
    }
    return 0;
}

VismapLayout vismapLayout(VismapFrameType type) {
    return type == VismapFrameType::Image ? VismapLayout::Image : VismapLayout::CubeFaces;
}

Vismap makeVismap(VismapFrameType type, uint32_t width, uint32_t height, uint8_t fill) {
    Vismap map;
    map.header.frameType = type;
    map.header.width = width;
    map.header.height = height;
    map.header.faceCount = vismapFaceCount(type);
    checkHeader(map.header, "makeVismap", false);
    map.faces.assign(map.header.faceCount, std::vector<uint8_t>(size_t(width) * height, fill));
    return map;
}

void setVismapFrame(VismapHeader& header, const Mat4& cameraToWorld, int64_t frameIndex) {
    // Normalizing a unit axis again would move it by an ulp.
    auto unit = [](const glm::dvec3& v) {
        const double length = glm::length(v);
        return std::abs(length - 1) > 1e-12 && length > 0 ? v / length : v;
    };
    header.position = glm::dvec3(cameraToWorld[3]);
    header.view = unit(glm::dvec3(cameraToWorld[2]));
    header.up = unit(glm::dvec3(cameraToWorld[1]));
    header.frameIndex = frameIndex;
}

Vismap makeCoverageVismap(VismapFrameType type, uint32_t width, uint32_t height, float fill) {
    Vismap map;
    map.header.frameType = type;
    map.header.width = width;
    map.header.height = height;
    map.header.faceCount = vismapFaceCount(type);
    map.header.texelEncoding = VismapTexelEncoding::CoverageFloat;
    map.header.version = vismapVersionFor(VismapTexelEncoding::CoverageFloat);
    checkHeader(map.header, "makeCoverageVismap", false);
    if (!(fill >= 0 && fill <= 1))
        throw VismapError("makeCoverageVismap", VismapError::kNoOffset,
                          "fill " + numberText(fill) + " is not a coverage in [0, 1]");
    const size_t texels = size_t(width) * height;
    map.coverage.assign(map.header.faceCount, std::vector<float>(texels, fill));
    map.faces.assign(map.header.faceCount, std::vector<uint8_t>(texels, fill >= 0.5f ? 1 : 0));
    return map;
}

void vismapUpdateBinaryView(Vismap& map) {
    if (map.header.texelEncoding != VismapTexelEncoding::CoverageFloat) return;
    map.faces.resize(map.coverage.size());
    for (size_t f = 0; f < map.coverage.size(); ++f) {
        const std::vector<float>& c = map.coverage[f];
        std::vector<uint8_t>& b = map.faces[f];
        b.resize(c.size());
        for (size_t k = 0; k < c.size(); ++k) b[k] = c[k] >= 0.5f ? 1 : 0;
    }
}

double vismapTexelValue(const Vismap& map, int face, size_t index) {
    if (map.header.texelEncoding == VismapTexelEncoding::CoverageFloat)
        return map.coverage[static_cast<size_t>(face)][index];
    return map.faces[static_cast<size_t>(face)][index] ? 1.0 : 0.0;
}

void vismapClearBelowHorizon(Vismap& map) {
    if (map.header.frameType != VismapFrameType::Local) return;
    const int R = static_cast<int>(map.header.width);  // <= 16384: within the limits
    const size_t texels = size_t(R) * size_t(R);
    for (size_t f = 0; f < map.faces.size() && f < size_t(kLocalFaceCount); ++f) {
        if (map.faces[f].size() != texels) continue;
        clearOutside(map.faces[f].data(), R, localTexelRange(static_cast<CubeFace>(f), R));
    }
    for (size_t f = 0; f < map.coverage.size() && f < size_t(kLocalFaceCount); ++f) {
        if (map.coverage[f].size() != texels) continue;
        clearOutside(map.coverage[f].data(), R, localTexelRange(static_cast<CubeFace>(f), R));
    }
}

void validateVismapHeader(const VismapHeader& header, const std::string& name) {
    checkHeader(header, name, false);
}

std::string encodeVismap(const Vismap& map) {
    return encodeImpl(map, "vismap writer");
}

VismapFileInfo inspectVismap(const std::string& bytes, const std::string& name) {
    const size_t size = bytes.size();
    const uint8_t* p = bytesOf(bytes);
    auto fail = [&](uint64_t offset, const std::string& reason) {
        throw VismapError(name, offset, reason);
    };
    const std::string minimum = std::to_string(kHeaderBytes + kCrcBytes);

    // Magic and version first: nothing else is meaningful in a file that is not ours or newer.
    const size_t magicBytes = size < sizeof kMagic ? size : sizeof kMagic;
    if (std::memcmp(p, kMagic, magicBytes) != 0)
        fail(0,
             "not a vismap file (bad magic; expected 89 56 49 53 4D 41 50 0A, \"\\x89VISMAP\\n\")");
    if (size < kOffFileSize + 8)
        fail(size, "truncated: the file is " + std::to_string(size) +
                       " bytes, shorter than the smallest vismap file (" + minimum + " bytes)");
    const uint32_t version = getU32(bytes, kOffVersion);
    if (version == 0) fail(kOffVersion, "invalid format version 0");
    if (version > kVismapVersion)
        fail(kOffVersion, "format version " + std::to_string(version) +
                              " is newer than this reader, which reads versions 1 to " +
                              std::to_string(kVismapVersion));

    // The declared size detects truncation and trailing bytes; then the CRC covers the rest.
    const size_t headerBytes = headerBytesFor(version);
    const uint64_t declared = getU64(bytes, kOffFileSize);
    if (declared < headerBytes + kCrcBytes)
        fail(kOffFileSize, "declared file size " + std::to_string(declared) +
                               " is smaller than the smallest vismap file of version " +
                               std::to_string(version) + " (" +
                               std::to_string(headerBytes + kCrcBytes) + " bytes)");
    if (size < declared)
        fail(size, "truncated: the file has " + std::to_string(size) + " of its " +
                       std::to_string(declared) + " bytes");
    if (size > declared)
        fail(declared, std::to_string(size - declared) +
                           " unexpected byte(s) after the end of the file (its header declares " +
                           std::to_string(declared) + " bytes)");
    const size_t crcAt = size - kCrcBytes;
    const uint32_t stored = getU32(bytes, crcAt);
    const uint32_t computed = crc32Ieee(p, crcAt);
    if (stored != computed)
        fail(crcAt, "checksum mismatch (stored " + hex32(stored) + ", computed " + hex32(computed) +
                        "): the file is corrupt");

    VismapFileInfo info;
    info.fileBytes = size;
    info.headerBytes = headerBytes;
    VismapHeader& h = info.header;
    h.version = version;
    h.flags = getU32(bytes, kOffFlags);
    const uint8_t type = p[kOffFrameType];
    if (type > static_cast<uint8_t>(VismapFrameType::Global))
        fail(kOffFrameType,
             "unknown frame type " + std::to_string(type) + " (0 = image, 1 = local, 2 = global)");
    h.frameType = static_cast<VismapFrameType>(type);
    h.texelEncoding = static_cast<VismapTexelEncoding>(p[kOffTexelEncoding]);
    h.width = getU32(bytes, kOffWidth);
    h.height = getU32(bytes, kOffHeight);
    h.faceCount = getU32(bytes, kOffFaceCount);
    h.frameIndex = static_cast<int64_t>(getU64(bytes, kOffFrameIndex));
    h.position = getVec(bytes, kOffPosition);
    h.view = getVec(bytes, kOffView);
    h.up = getVec(bytes, kOffUp);
    if (version >= 2) {
        h.exactVisible = getF64(bytes, kOffExactVisible);
        h.exactCosineWeighted = getF64(bytes, kOffExactCosine);
    }
    checkHeader(h, name, true);  // NaN passes there as "not given", whatever its bits
    if (version >= 2) {
        for (size_t at : {kOffExactVisible, kOffExactCosine}) {
            if (std::isnan(getF64(bytes, at)) && getU64(bytes, at) != kCanonicalNaN)
                fail(at, std::string("the exact ") +
                             (at == kOffExactVisible ? "visible fraction"
                                                     : "cosine-weighted visible fraction") +
                             " is a NaN other than the one stored for \"not given\" "
                             "(0x7ff8000000000000)");
        }
    }
    const uint8_t layout = p[kOffLayout];
    if (layout != static_cast<uint8_t>(vismapLayout(h.frameType)))
        fail(kOffLayout, "layout " + std::to_string(layout) + " does not match a " +
                             vismapFrameTypeName(h.frameType) +
                             " frame (0 = image, 1 = cube faces)");
    const uint8_t order = p[kOffFaceOrder];
    const uint8_t expectedOrder =
        h.frameType == VismapFrameType::Image ? kFaceOrderNone : kFaceOrderOpenGL;
    if (order != expectedOrder)
        fail(kOffFaceOrder, "face order code " + std::to_string(order) + " does not match a " +
                                vismapFrameTypeName(h.frameType) +
                                " frame (0 = single image, 1 = +X -X +Y -Y +Z -Z)");

    size_t pos = headerBytes;
    for (uint32_t f = 0; f < h.faceCount; ++f) {
        const std::string faceName = std::string("face ") + vismapFaceName(h.frameType, int(f));
        if (crcAt - pos < 4) fail(pos, faceName + ": its length runs into the checksum");
        const uint32_t length = getU32(bytes, pos);
        pos += 4;
        if (length > crcAt - pos)
            fail(pos - 4, faceName + ": its stream of " + std::to_string(length) +
                              " bytes runs past the end of the data (" +
                              std::to_string(crcAt - pos) + " remain)");
        info.faceOffsets.push_back(pos);
        info.faceBytes.push_back(length);
        pos += length;
    }
    if (pos != crcAt)
        fail(pos, std::to_string(crcAt - pos) + " unexpected byte(s) after the last face");
    return info;
}

Vismap decodeVismap(const std::string& bytes, const std::string& name) {
    VismapFileInfo info = inspectVismap(bytes, name);
    Vismap map;
    map.header = info.header;
    const VismapHeader& h = map.header;
    const bool coverage = h.texelEncoding == VismapTexelEncoding::CoverageFloat;
    const size_t texels = size_t(h.width) * h.height;  // within the limit: checked
    auto faceName = [&](uint32_t f) {
        return std::string("face ") + vismapFaceName(h.frameType, int(f));
    };
    // Every stream is validated before any texel is allocated, so a damaged or hostile file
    // never costs more memory than its own bytes.
    for (uint32_t f = 0; f < h.faceCount; ++f) {
        try {
            const uint8_t* data = bytesOf(bytes) + info.faceOffsets[f];
            if (coverage)
                coverageDecodeRuns(data, info.faceBytes[f], texels, nullptr);
            else
                rleValidate(data, info.faceBytes[f], texels);
        } catch (const RleError& e) {
            throw VismapError(name, info.faceOffsets[f] + e.offset(),
                              faceName(f) + ": " + e.reason());
        }
    }
    map.faces.resize(h.faceCount);
    if (coverage) map.coverage.resize(h.faceCount);
    for (uint32_t f = 0; f < h.faceCount; ++f) {
        std::vector<uint8_t>& face = map.faces[f];
        face.resize(texels);
        const uint8_t* data = bytesOf(bytes) + info.faceOffsets[f];
        if (coverage) {
            std::vector<float>& values = map.coverage[f];
            values.resize(texels);
            coverageDecodeRuns(data, info.faceBytes[f], texels, values.data());
            for (size_t k = 0; k < texels; ++k) face[k] = values[k] >= 0.5f ? 1 : 0;
        } else {
            rleDecode(data, info.faceBytes[f], texels, face.data());
        }
        if (h.frameType == VismapFrameType::Local) {
            const TexelRange above = localTexelRange(static_cast<CubeFace>(f), int(h.width));
            for (int j = 0; j < int(h.height); ++j)
                for (int i = 0; i < int(h.width); ++i) {
                    const size_t k = size_t(j) * h.width + i;
                    if (above.contains(i, j)) continue;
                    if (coverage ? map.coverage[f][k] != 0 : face[k] != 0)
                        throw VismapError(
                            name, info.faceOffsets[f],
                            faceName(f) + ": texel (" + std::to_string(i) + ", " +
                                std::to_string(j) + ") lies below the horizon but is stored as " +
                                (coverage ? "coverage " + numberText(map.coverage[f][k])
                                          : std::string("1")));
                }
        }
    }
    return map;
}

void writeVismapFile(const std::string& path, const Vismap& map) {
    const std::string bytes = encodeImpl(map, path);
    try {
        writeFileAtomically(path, bytes);
    } catch (const std::runtime_error& e) {
        throw VismapError(path, VismapError::kNoOffset, e.what());
    }
}

Vismap readVismapFile(const std::string& path) {
    return decodeVismap(readVismapBytes(path), path);
}

std::string readVismapBytes(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw VismapError(path, VismapError::kNoOffset, "cannot read: it is a directory");
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in)
        throw VismapError(path, VismapError::kNoOffset,
                          std::string("cannot open: ") + std::strerror(errno));
    // One allocation and one read of the size the file has now; whatever it gained since is
    // appended after (the checks then see it as trailing bytes).
    std::string bytes;
    const std::streamoff size = in.tellg();
    if (size > 0 && in.seekg(0)) {
        bytes.resize(static_cast<size_t>(size));
        in.read(bytes.data(), size);
        bytes.resize(static_cast<size_t>(in.gcount()));
    } else {
        in.clear();
        in.seekg(0);
    }
    char buffer[1 << 16];
    while (in && (in.read(buffer, sizeof buffer) || in.gcount() > 0))
        bytes.append(buffer, static_cast<size_t>(in.gcount()));
    if (in.bad())
        throw VismapError(path, VismapError::kNoOffset,
                          std::string("cannot read: ") + std::strerror(errno));
    return bytes;
}

uint32_t crc32Ieee(const void* data, size_t size, uint32_t crc) {
    static const CrcTables t = makeCrcTables();
    const uint8_t* p = static_cast<const uint8_t*>(data);
    uint32_t c = crc ^ 0xFFFFFFFFu;
    size_t i = 0;
    for (; i + 8 <= size; i += 8) {
        // Byte order spelled out, so the result does not depend on the machine's.
        const uint32_t lo = c ^ (uint32_t(p[i]) | uint32_t(p[i + 1]) << 8 |
                                 uint32_t(p[i + 2]) << 16 | uint32_t(p[i + 3]) << 24);
        c = t[7][lo & 0xFF] ^ t[6][(lo >> 8) & 0xFF] ^ t[5][(lo >> 16) & 0xFF] ^ t[4][lo >> 24] ^
            t[3][p[i + 4]] ^ t[2][p[i + 5]] ^ t[1][p[i + 6]] ^ t[0][p[i + 7]];
    }
    for (; i < size; ++i) c = t[0][(c ^ p[i]) & 0xFF] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

}  // namespace pbrt

namespace pbrt {

bool vismapFileHoldsFrame(const std::string& path, VismapFrameType type, uint32_t width,
                          uint32_t height, int64_t frameIndex, const Mat4& cameraToWorld,
                          VismapTexelEncoding encoding) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error)) return false;
    try {
        return vismapHoldsFrame(readVismapFile(path), type, width, height, frameIndex,
                                cameraToWorld, encoding);
    } catch (const std::exception&) {
        return false;
    }
}

bool vismapHoldsFrame(const Vismap& map, VismapFrameType type, uint32_t width, uint32_t height,
                      int64_t frameIndex, const Mat4& cameraToWorld, VismapTexelEncoding encoding) {
    const VismapHeader& h = map.header;
    auto near = [](const glm::dvec3& a, const glm::dvec3& b) {
        return glm::length(a - b) <= 1e-12;
    };
    return h.frameType == type && h.texelEncoding == encoding && h.width == width &&
           h.height == height && h.frameIndex == frameIndex &&
           h.position == glm::dvec3(cameraToWorld[3]) &&
           near(h.view, glm::dvec3(cameraToWorld[2])) && near(h.up, glm::dvec3(cameraToWorld[1]));
}

}  // namespace pbrt
