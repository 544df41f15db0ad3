// The vismap file format: one frame of visibility (1 = unoccluded / sky visible, 0 = blocked),
// written by the "vismap" and "hemicube_vismap" films and the fast hemicube integrators, read by
// the tools and tests. A frame is binary (texel encoding BinaryRle, format version 1: each texel
// 0 or 1) or fractional (CoverageFloat, format version 2: each texel the visible fraction of its
// solid angle, a float in [0, 1], plus optional exact per-frame fractions in the header). This
// header and vismap.cpp are the only code that knows the bytes; docs/formats.md describes them byte
// by byte.
//
// A frame is one of
//   Image  : one width x height image in some parameterization (e.g. the hemisphere camera);
//   Local  : a hemicube above a vertex, in the frame's own axes (camera +z = view = normal):
//            5 faces +X, -X, +Y, -Y, +Z of R x R texels. Only the upper half of each side face
//            is above the horizon; the writer stores full faces with the lower halves forced
//            to 0 and the reader rejects a 1 (a nonzero coverage) below the horizon (see
//            vismapClearBelowHorizon);
//   Global : a cube map in world axes: 6 faces +X, -X, +Y, -Y, +Z, -Z of R x R texels.
// Faces, their orientation and the horizon are core/hemicube/hemicube.h's (the OpenGL cube map
// order and orientation); the file's face i is CubeFace(i). Every face or image is row-major, row 0
// first, column 0 first within a row: texel (column i, row j) is at index j * width + i.
//
// Files are little-endian on every host and end with a CRC-32 of everything before it, so
// truncation and corruption are detected. Readers reject with a VismapError naming the file and
// the byte offset: a newer format version, an unknown texel encoding, sizes above the limits
// (checked before anything is allocated), malformed run-length streams, any mismatch.
//
// Binary maps fill `faces`. Coverage maps fill `coverage`; their `faces` is the binary view
// (1 where coverage >= 0.5, else 0), which the reader fills and vismapUpdateBinaryView
// recomputes, so every consumer of `faces` keeps working on either kind; the writer ignores the
// binary view of a coverage map. vismapTexelValue reads a texel of either kind as a double.
//
// Typical use:
//     Vismap map = makeVismap(VismapFrameType::Local, 32, 32);
//     map.header.position = p; map.header.view = n; map.header.up = u;
//     map.header.frameIndex = vertex;
//     map.at(face, i, j) = 1;                       // or fill map.faces[face] directly
//     writeVismapFile("out/foo.17.vismap", map);   // atomic: temporary + rename
//     Vismap back = readVismapFile("out/foo.17.vismap");
//
//     Vismap c = makeCoverageVismap(VismapFrameType::Local, 32, 32);
//     c.coverageAt(face, i, j) = 0.375f;            // or fill c.coverage[face] directly
//     c.header.exactVisible = 0.8125;               // optional; NaN = not given
//     vismapUpdateBinaryView(c);                    // only if this code reads c.faces itself
//     writeVismapFile("out/foo.17.vismap", c);      // version 2, set by the writer
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/geometry/transform.h"

namespace pbrt {

// A bad vismap file or a bad Vismap handed to the writer. what() reads
//     <name>: byte <offset>: <reason>      (or "<name>: <reason>" when no offset applies)
class VismapError : public std::runtime_error {
  public:
    static constexpr uint64_t kNoOffset = ~uint64_t(0);
    VismapError(const std::string& name, uint64_t offset, const std::string& reason);
    const std::string& name() const { return name_; }
    uint64_t offset() const { return offset_; }  // kNoOffset when not tied to a byte
    const std::string& reason() const { return reason_; }

  private:
    std::string name_;
    uint64_t offset_;
    std::string reason_;
};

enum class VismapFrameType : uint8_t { Image = 0, Local = 1, Global = 2 };
// How the texels are laid out; implied by the frame type in version 1 (stored and checked).
enum class VismapLayout : uint8_t { Image = 0, CubeFaces = 1 };
// How texel values are stored per face (docs/formats.md):
//   BinaryRle     : 0/1 texels as alternating run lengths (format version 1);
//   Coverage16    : fractional coverage quantized to 16 bits; reserved, rejected by reader and
//                   writer;
//   CoverageFloat : per texel the visible (unoccluded) fraction of its solid angle, a float32 in
//                   [0, 1] (1 = fully visible), as runs of equal values (format version 2).
enum class VismapTexelEncoding : uint8_t { BinaryRle = 0, Coverage16 = 1, CoverageFloat = 2 };

// The newest format version this code reads. A file's version follows from its texel encoding
// (vismapVersionFor): BinaryRle files are version 1, byte for byte as before version 2 existed;
// CoverageFloat files are version 2. The reader accepts versions 1 and 2 with exactly that
// pairing and refuses newer ones; the writer sets the version from the encoding itself.
constexpr uint32_t kVismapVersion = 2;
// 1 for BinaryRle, 2 for CoverageFloat (and for the reserved Coverage16, never written).
constexpr uint32_t vismapVersionFor(VismapTexelEncoding encoding) {
    return encoding == VismapTexelEncoding::BinaryRle ? 1u : 2u;
}
// Per face (or image): width * height must not exceed this (16384^2 texels), and each side
// must be in [1, kVismapMaxSide]. Checked before allocating.
constexpr uint64_t kVismapMaxTexelsPerFace = uint64_t(16384) * 16384;
constexpr uint32_t kVismapMaxSide = 1u << 24;
// Flags: the low 16 bits are reserved for the format (all must be 0 in version 1; a reader
// rejects a set one); the high 16 bits are the application's, stored and returned unchanged.
constexpr uint32_t kVismapReservedFlagsMask = 0x0000FFFFu;

// Cube faces are numbered in file order (the OpenGL cube map order): 0 = +X, 1 = -X, 2 = +Y,
// 3 = -Y, 4 = +Z, 5 = -Z. Local frames store faces 0-4.
// "+X", "-X", ..., or "image" for an Image frame.
const char* vismapFaceName(VismapFrameType type, int face);
// "image", "local", "global" (as pbrt-vismap prints them), or "frame type N".
std::string vismapFrameTypeName(VismapFrameType type);
// "binary-rle", "coverage-16", "coverage-float" (as pbrt-vismap prints them), or
// "texel encoding N".
std::string vismapTexelEncodingName(VismapTexelEncoding encoding);

struct VismapHeader {
    // vismapVersionFor(texelEncoding) in a file read; the writer ignores it and writes that.
    uint32_t version = vismapVersionFor(VismapTexelEncoding::BinaryRle);
    VismapFrameType frameType = VismapFrameType::Image;
    uint32_t width = 0, height = 0;  // per face; R, R for Local and Global
    uint32_t faceCount = 1;          // 1 (Image), 5 (Local) or 6 (Global)
    glm::dvec3 position{0.0}, view{0.0, 0.0, 1.0}, up{0.0, 1.0, 0.0};  // finite; bit-exact
    int64_t frameIndex = 0;  // the frame's index in its sequence
    uint32_t flags = 0;
    VismapTexelEncoding texelEncoding = VismapTexelEncoding::BinaryRle;
    // CoverageFloat maps only (stored in the version-2 header extension): the frame's exact
    // visible fractions as the integrator that made it computed them, solid-angle weighted
    // (vismap_stats.h's visible_fraction) and cosine weighted
    // (cosine_weighted_visible_fraction). Each is NaN = not given, or finite in [0, 1]; the writer
    // refuses anything else, and a non-NaN value in a BinaryRle map. Finite values round-trip bit
    // for bit; NaN is stored as the canonical quiet NaN 0x7FF8000000000000.
    double exactVisible = std::numeric_limits<double>::quiet_NaN();
    double exactCosineWeighted = std::numeric_limits<double>::quiet_NaN();
};

struct Vismap {
    VismapHeader header;
    // header.faceCount arrays of width * height texels, each 0 or 1, in file face order. For a
    // CoverageFloat map this is the binary view of `coverage` (1 where coverage >= 0.5, else 0):
    // filled by the reader and makeCoverageVismap, recomputed by vismapUpdateBinaryView, ignored
    // by the writer.
    std::vector<std::vector<uint8_t>> faces;
    // CoverageFloat maps only (empty otherwise): header.faceCount arrays of width * height
    // visible fractions in [0, 1], laid out as `faces`.
    std::vector<std::vector<float>> coverage;

    uint8_t& at(int face, uint32_t i, uint32_t j) {
        return faces[static_cast<size_t>(face)][static_cast<size_t>(j) * header.width + i];
    }
    uint8_t at(int face, uint32_t i, uint32_t j) const {
        return faces[static_cast<size_t>(face)][static_cast<size_t>(j) * header.width + i];
    }
    float& coverageAt(int face, uint32_t i, uint32_t j) {
        return coverage[static_cast<size_t>(face)][static_cast<size_t>(j) * header.width + i];
    }
    float coverageAt(int face, uint32_t i, uint32_t j) const {
        return coverage[static_cast<size_t>(face)][static_cast<size_t>(j) * header.width + i];
    }
};

// 1, 5 or 6.
uint32_t vismapFaceCount(VismapFrameType type);
VismapLayout vismapLayout(VismapFrameType type);

// A Vismap with the header's type, sizes and face count set and every texel `fill`. For Local
// and Global frames width and height are both R. Throws VismapError if the sizes are invalid.
Vismap makeVismap(VismapFrameType type, uint32_t width, uint32_t height, uint8_t fill = 0);
// The same for a CoverageFloat map (version 2, exact fractions NaN): every coverage texel `fill`
// and `faces` its binary view. Throws VismapError if the sizes are invalid or `fill` is not in
// [0, 1].
Vismap makeCoverageVismap(VismapFrameType type, uint32_t width, uint32_t height, float fill = 0);

// The frame a map was rendered in, from its camera-to-world matrix: position (column 3), view
// (+z, column 2) and up (+y, column 1), the axes normalized where they are not unit to 1e-12
// (frames built by HemicubeFrame are, and keep their bits), and the frame index. Every writer
// of a frame's vismap fills the header through this, so that the header, --resume's check
// (vismapFileHoldsFrame) and the tools agree on one frame.
void setVismapFrame(VismapHeader& header, const Mat4& cameraToWorld, int64_t frameIndex);

// Recomputes the binary view of a CoverageFloat map: faces[f][k] = coverage[f][k] >= 0.5 (faces
// resized to match coverage). No-op for other encodings.
void vismapUpdateBinaryView(Vismap& map);

// Texel `index` (j * width + i) of face `face`: the coverage of a CoverageFloat map, else 1 or 0
// (faces nonzero or not). The caller keeps face and index in range.
double vismapTexelValue(const Vismap& map, int face, size_t index);

// Sets every below-horizon texel of a Local frame to 0, in `faces` and in `coverage` where that
// holds faces (no-op for other frame types). The horizon
// is core/hemicube/hemicube.h's (localTexelRange / aboveHorizon): +X columns i < R/2, -X columns
// i >= R/2, +Y rows j >= R/2, -Y rows j < R/2 are above; +Z is entirely above.
void vismapClearBelowHorizon(Vismap& map);

// Checks a header on its own as the writer does (frame type, layout, sizes and limits, face
// count, encoding, flags, finite vectors, exact fractions; not the version, which the writer
// sets); throws VismapError(name, kNoOffset, reason).
void validateVismapHeader(const VismapHeader& header, const std::string& name);

// The file's bytes. Validates the header and the faces (count, sizes, texels 0/1; for a
// CoverageFloat map the coverage arrays instead, every value finite in [0, 1], -0.0 written as
// +0) and throws VismapError (name "vismap writer") if anything is off; below-horizon texels of a
// Local frame are written as 0 whatever the input holds. The version written is
// vismapVersionFor(header.texelEncoding), whatever header.version says.
std::string encodeVismap(const Vismap& map);

// What a file holds, without decoding (or allocating) any texels: the header and where each
// face's run-length stream lies. The whole structure is validated (size, CRC, header, face
// extents) exactly as decodeVismap does.
struct VismapFileInfo {
    VismapHeader header;
    uint64_t fileBytes = 0;
    uint64_t headerBytes = 0;           // 120 (version 1) or 136 (version 2)
    std::vector<uint64_t> faceOffsets;  // byte offset of each face's stream in the file
    std::vector<uint32_t> faceBytes;    // and its length
};
VismapFileInfo inspectVismap(const std::string& bytes, const std::string& nameForMessages);

// Decodes a whole file. Throws VismapError naming `nameForMessages` with the byte offset.
Vismap decodeVismap(const std::string& bytes, const std::string& nameForMessages);

// Writes atomically (writeFileAtomically, image_io.h): a reader never sees a partial file.
// Throws VismapError naming the file.
void writeVismapFile(const std::string& path, const Vismap& map);
// Reads and decodes; throws VismapError naming the file.
Vismap readVismapFile(const std::string& path);
// A file's bytes (a vismap's, or a bundle chunk's); VismapError naming the path if it cannot be
// read (a directory is refused rather than read as an empty file).
std::string readVismapBytes(const std::string& path);

// For --resume: whether `path` is a whole, valid vismap (its CRC checks) of the given frame
// type, size (per face) and texel encoding for frame `frameIndex` placed at `cameraToWorld` (the
// position bit for bit, view and up to 1e-12). False for a missing, truncated, corrupt or
// different file.
bool vismapFileHoldsFrame(const std::string& path, VismapFrameType type, uint32_t width,
                          uint32_t height, int64_t frameIndex, const Mat4& cameraToWorld,
                          VismapTexelEncoding encoding = VismapTexelEncoding::BinaryRle);
// The same test on a decoded map.
bool vismapHoldsFrame(const Vismap& map, VismapFrameType type, uint32_t width, uint32_t height,
                      int64_t frameIndex, const Mat4& cameraToWorld,
                      VismapTexelEncoding encoding = VismapTexelEncoding::BinaryRle);

// CRC-32 (IEEE 802.3 polynomial 0x04C11DB7, reflected; the checksum of PNG and gzip), written
// here rather than taken from zlib: crc32Ieee("123456789", 9) == 0xCBF43926.
// Pass a previous result as `crc` to continue a running checksum.
uint32_t crc32Ieee(const void* data, size_t size, uint32_t crc = 0);

}  // namespace pbrt
