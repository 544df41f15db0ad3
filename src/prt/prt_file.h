// The transfer file (.prt): per-vertex transfer vectors in one basis, spherical harmonics
// (dense float32 coefficients) or Haar wavelets on a world-axis cube map (sparse
// (index, float32) pairs). Little-endian on every host, ending with a CRC-32 (crc32Ieee) of
// everything before it. docs/formats.md ("Transfer files (.prt)") describes the bytes.
//
//   offset  size  field
//        0     8  magic "PBRTPRT" followed by one 0 byte
//        8     4  uint32 version (1)
//       12     4  uint32 basis: 0 = spherical harmonics, 1 = Haar
//       16     4  uint32 SH order (1..12) or Haar cube-map resolution R (a power of two)
//       20     4  uint32 vertex count N
//       24        N records: uint32 vertex index, uint32 value count C, then
//                   SH:   C = order^2 float32 coefficients
//                   Haar: C <= 6 R^2 pairs (uint32 index < 6 R^2, strictly increasing;
//                         float32 value)
//   end - 4    4  uint32 CRC-32 of bytes [0, end - 4)
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace pbrt::prt {

constexpr uint32_t kPrtVersion = 1;
constexpr char kPrtMagic[8] = {'P', 'B', 'R', 'T', 'P', 'R', 'T', '\0'};
constexpr uint32_t kPrtHeaderBytes = 24;
// The largest Haar resolution a file may hold (6 R^2 coefficients per vertex at most).
constexpr int kPrtMaxHaarResolution = 8192;

struct PrtTransfer {
    enum class Basis : uint32_t { Sh = 0, Haar = 1 } basis = Basis::Sh;
    int order = 0;       // Sh: bands (1..kMaxShOrder)
    int resolution = 0;  // Haar: cube-map face resolution (a power of two)
    std::vector<uint32_t> vertices;
    std::vector<std::vector<float>> dense;                        // Sh: order^2 per vertex
    std::vector<std::vector<std::pair<uint32_t, float>>> sparse;  // Haar: (index, value)
};

// "sh" or "haar".
const char* prtBasisName(PrtTransfer::Basis basis);

// The file's bytes. Throws std::invalid_argument for an inconsistent PrtTransfer (bad order or
// resolution, vector sizes that disagree, an index out of range or repeated, a non-finite
// value). Haar pairs are written sorted by index (the input need not be sorted).
std::string encodePrt(const PrtTransfer& transfer);
// Throws std::runtime_error "<name>: <reason>" for any malformed input; checks, in order: the
// size (at least a header and the CRC), the magic, the version, the CRC, the basis, the order or
// resolution, the vertex count against the bytes left (before allocating), then each record
// (its value count against the bytes left before allocating, Haar indices in range and strictly
// increasing, values finite), and that no bytes are left over.
PrtTransfer decodePrt(const std::string& bytes, const std::string& nameForMessages);

// Atomic (writeFileAtomically). Throws std::invalid_argument as encodePrt, std::runtime_error
// naming the file when it cannot be written.
void writePrtFile(const std::string& path, const PrtTransfer& transfer);
// Throws std::runtime_error naming the file.
PrtTransfer readPrtFile(const std::string& path);

}  // namespace pbrt::prt
