#include "core/vismap/vismap.h"

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/hemicube/hemicube.h"
#include "core/vismap/rle.h"
#include "core/vismap/vismap_stats.h"

namespace pbrt {
namespace {

namespace fs = std::filesystem;

// Field offsets the tests poke at (docs/formats.md); the code under test never shares them.
constexpr size_t kVersionAt = 8, kFlagsAt = 12, kFileSizeAt = 16, kFrameTypeAt = 24, kLayoutAt = 25,
                 kFaceOrderAt = 26, kEncodingAt = 27, kWidthAt = 28, kHeightAt = 32,
                 kFaceCountAt = 36, kFrameIndexAt = 40, kPositionAt = 48, kHeaderBytes = 120;

uint32_t readU32(const std::string& s, size_t at) {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t(uint8_t(s[at + i])) << (8 * i);
    return v;
}
void writeU32(std::string& s, size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) s[at + i] = char((v >> (8 * i)) & 0xFF);
}
void writeU64(std::string& s, size_t at, uint64_t v) {
    for (int i = 0; i < 8; ++i) s[at + i] = char((v >> (8 * i)) & 0xFF);
}
// Recomputes the trailing CRC so that a deliberate change reaches the checks behind it.
void fixCrc(std::string& s) {
    writeU32(s, s.size() - 4, crc32Ieee(s.data(), s.size() - 4));
}
// Replaces the stream of one face (lengths, file size and CRC updated).
std::string withFaceStream(const std::string& file, size_t face, const std::vector<uint8_t>& rle) {
    VismapFileInfo info = inspectVismap(file, "t");
    std::string out = file.substr(0, info.faceOffsets[face] - 4);
    std::string lengthField(4, '\0');
    writeU32(lengthField, 0, uint32_t(rle.size()));
    out += lengthField;
    out.append(reinterpret_cast<const char*>(rle.data()), rle.size());
    out += file.substr(info.faceOffsets[face] + info.faceBytes[face]);
    writeU64(out, kFileSizeAt, out.size());
    fixCrc(out);
    return out;
}

VismapError decodeError(const std::string& bytes, const std::string& name = "test.vismap") {
    try {
        decodeVismap(bytes, name);
    } catch (const VismapError& e) {
        EXPECT_EQ(e.name(), name);
        EXPECT_EQ(std::string(e.what()).rfind(name + ": ", 0), 0u) << e.what();
        return e;
    }
    ADD_FAILURE() << "decoding " << bytes.size() << " bytes did not throw";
    return VismapError(name, 0, "none");
}

void expectContains(const std::exception& e, const std::string& text) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos)
        << "'" << e.what() << "' lacks '" << text << "'";
}

void expectSame(const Vismap& a, const Vismap& b) {
    const VismapHeader &x = a.header, &y = b.header;
    EXPECT_EQ(x.version, y.version);
    EXPECT_EQ(x.frameType, y.frameType);
    EXPECT_EQ(x.width, y.width);
    EXPECT_EQ(x.height, y.height);
    EXPECT_EQ(x.faceCount, y.faceCount);
    EXPECT_EQ(x.frameIndex, y.frameIndex);
    EXPECT_EQ(x.flags, y.flags);
    EXPECT_EQ(x.texelEncoding, y.texelEncoding);
    // Bit-exact doubles (distinguishes -0.0 from 0.0).
    auto bits = [](const glm::dvec3& v) {
        std::vector<uint64_t> out(3);
        std::memcpy(out.data(), &v.x, 8);
        std::memcpy(out.data() + 1, &v.y, 8);
        std::memcpy(out.data() + 2, &v.z, 8);
        return out;
    };
    EXPECT_EQ(bits(x.position), bits(y.position));
    EXPECT_EQ(bits(x.view), bits(y.view));
    EXPECT_EQ(bits(x.up), bits(y.up));
    auto bits64 = [](double d) {
        uint64_t u;
        std::memcpy(&u, &d, 8);
        return u;
    };
    EXPECT_EQ(bits64(x.exactVisible), bits64(y.exactVisible));
    EXPECT_EQ(bits64(x.exactCosineWeighted), bits64(y.exactCosineWeighted));
    ASSERT_EQ(a.faces.size(), b.faces.size());
    for (size_t f = 0; f < a.faces.size(); ++f)
        EXPECT_TRUE(a.faces[f] == b.faces[f]) << "face " << f;
    // Coverage bit for bit (memcmp: 0.0 and -0.0 differ).
    ASSERT_EQ(a.coverage.size(), b.coverage.size());
    for (size_t f = 0; f < a.coverage.size(); ++f) {
        ASSERT_EQ(a.coverage[f].size(), b.coverage[f].size()) << "face " << f;
        EXPECT_EQ(std::memcmp(a.coverage[f].data(), b.coverage[f].data(),
                              a.coverage[f].size() * sizeof(float)),
                  0)
            << "coverage of face " << f;
    }
}

void fillRandom(Vismap& map, std::mt19937& rng, double density) {
    std::bernoulli_distribution one(density);
    for (auto& face : map.faces)
        for (auto& t : face) t = one(rng) ? 1 : 0;
}

// Occluder blobs: discs of blocked texels on the faces, the rest visible.
void addBlobs(Vismap& map, std::mt19937& rng, int blobs) {
    const uint32_t W = map.header.width, H = map.header.height;
    std::uniform_int_distribution<size_t> face(0, map.faces.size() - 1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int b = 0; b < blobs; ++b) {
        size_t f = face(rng);
        double cx = u(rng) * W, cy = u(rng) * H, r = (0.08 + 0.2 * u(rng)) * W;
        for (uint32_t j = 0; j < H; ++j)
            for (uint32_t i = 0; i < W; ++i)
                if (std::hypot(i + 0.5 - cx, j + 0.5 - cy) < r) map.at(int(f), i, j) = 0;
    }
}

Vismap sampleLocal(uint32_t R = 4) {
    Vismap map = makeVismap(VismapFrameType::Local, R, R, 1);
    map.header.position = {0.25, -1.5, 3.0};
    map.header.view = {0, 0, 1};
    map.header.up = {0, 1, 0};
    map.header.frameIndex = 17;
    std::mt19937 rng(3);
    fillRandom(map, rng, 0.6);
    vismapClearBelowHorizon(map);
    return map;
}

class TempDir {
  public:
    TempDir() {
        path_ = fs::temp_directory_path() /
                ("pbrt_vismap_test_" + std::to_string(::getpid()) + "_" +
                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    const fs::path& path() const { return path_; }

  private:
    fs::path path_;
};

// ---- CRC -------------------------------------------------------------------------------------

TEST(VismapCrcTest, KnownVectors) {
    EXPECT_EQ(crc32Ieee("123456789", 9), 0xCBF43926u);
    EXPECT_EQ(crc32Ieee("", 0), 0u);
    EXPECT_EQ(crc32Ieee("The quick brown fox jumps over the lazy dog", 43), 0x414FA339u);
    // A running checksum equals the one-shot checksum.
    EXPECT_EQ(crc32Ieee("6789", 4, crc32Ieee("12345", 5)), 0xCBF43926u);
}

// The table-driven CRC (eight bytes a step) against the bit-by-bit definition of the polynomial,
// for every length up to 80 (all alignments of the 8-byte steps and the tail) and every split of
// a running checksum.
TEST(VismapCrcTest, MatchesBitwiseDefinition) {
    auto bitwise = [](const uint8_t* p, size_t n) {
        uint32_t c = 0xFFFFFFFFu;
        for (size_t i = 0; i < n; ++i) {
            c ^= p[i];
            for (int k = 0; k < 8; ++k) c = (c & 1) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
        }
        return c ^ 0xFFFFFFFFu;
    };
    std::mt19937 rng(7);
    std::vector<uint8_t> data(80);
    for (uint8_t& b : data) b = static_cast<uint8_t>(rng());
    for (size_t n = 0; n <= data.size(); ++n) {
        const uint32_t expected = bitwise(data.data(), n);
        ASSERT_EQ(crc32Ieee(data.data(), n), expected) << n << " bytes";
        for (size_t split = 0; split <= n; split += 3)
            ASSERT_EQ(crc32Ieee(data.data() + split, n - split, crc32Ieee(data.data(), split)),
                      expected)
                << n << " bytes split at " << split;
    }
}

// ---- Round trips -------------------------------------------------------------------------------

TEST(VismapTest, ImagesOfManySizesAndDensitiesRoundTrip) {
    std::mt19937 rng(2024);
    const std::vector<std::pair<uint32_t, uint32_t>> sizes = {
        {1, 1}, {1, 7}, {7, 1}, {2, 3}, {16, 9}, {64, 16}, {128, 64}, {33, 257}, {500, 3}};
    for (const auto& [w, h] : sizes) {
        for (double density : {0.0, 0.01, 0.5, 0.9, 1.0}) {
            SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " density " +
                         std::to_string(density));
            Vismap map = makeVismap(VismapFrameType::Image, w, h);
            map.header.frameIndex = w * 1000 + h;
            fillRandom(map, rng, density);
            expectSame(decodeVismap(encodeVismap(map), "mem"), map);
        }
    }
}

TEST(VismapTest, CubeMapsFromR2To512RoundTrip) {
    std::mt19937 rng(5);
    for (uint32_t R : {2u, 4u, 6u, 8u, 10u, 16u, 30u, 32u, 64u, 128u, 256u, 512u}) {
        SCOPED_TRACE("R = " + std::to_string(R));
        Vismap global = makeVismap(VismapFrameType::Global, R, R, 1);
        addBlobs(global, rng, 8);
        if (R <= 64) fillRandom(global, rng, 0.5);  // random for the small ones
        expectSame(decodeVismap(encodeVismap(global), "mem"), global);

        Vismap local = makeVismap(VismapFrameType::Local, R, R, 1);
        addBlobs(local, rng, 6);
        vismapClearBelowHorizon(local);
        expectSame(decodeVismap(encodeVismap(local), "mem"), local);
    }
}

TEST(VismapTest, UniformAndAlternatingMapsRoundTrip) {
    for (VismapFrameType type :
         {VismapFrameType::Image, VismapFrameType::Local, VismapFrameType::Global}) {
        for (uint8_t fill : {0, 1}) {
            Vismap map = makeVismap(type, 8, 8, fill);
            vismapClearBelowHorizon(map);
            expectSame(decodeVismap(encodeVismap(map), "mem"), map);
        }
        Vismap alternating = makeVismap(type, 8, 8);
        for (auto& face : alternating.faces)
            for (size_t k = 0; k < face.size(); ++k) face[k] = k % 2;
        vismapClearBelowHorizon(alternating);
        expectSame(decodeVismap(encodeVismap(alternating), "mem"), alternating);
    }
    Vismap single = makeVismap(VismapFrameType::Image, 1, 1, 1);
    expectSame(decodeVismap(encodeVismap(single), "mem"), single);
}

TEST(VismapTest, LongRunsNeedMultiByteVarints) {
    // 2048 x 2048 with one blocked texel: runs of about 2^21 and 2^22 texels.
    Vismap map = makeVismap(VismapFrameType::Image, 2048, 2048, 1);
    map.at(0, 5, 1100) = 0;
    std::string bytes = encodeVismap(map);
    VismapFileInfo info = inspectVismap(bytes, "mem");
    // 1100 * 2048 + 5 ones (> 2^21: 4 bytes), 1 zero, 1941498 ones (> 2^14: 3 bytes).
    EXPECT_EQ(info.faceBytes[0], 4u + 1u + 3u);
    expectSame(decodeVismap(bytes, "mem"), map);
}

TEST(VismapTest, HeaderFieldsRoundTripExactly) {
    Vismap map = makeVismap(VismapFrameType::Global, 2, 2, 1);
    VismapHeader& h = map.header;
    h.position = {0.1, -0.0, std::numeric_limits<double>::denorm_min()};
    h.view = {std::nextafter(1.0, 2.0), -1e308, 3.141592653589793};
    h.up = {std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
            -std::numeric_limits<double>::min()};
    h.flags = 0xBEEF0000u;  // application bits
    for (int64_t index : {int64_t(0), int64_t(-1), std::numeric_limits<int64_t>::max(),
                          std::numeric_limits<int64_t>::min(), int64_t(123456789012345)}) {
        h.frameIndex = index;
        expectSame(decodeVismap(encodeVismap(map), "mem"), map);
    }
}

TEST(VismapTest, BytesAreLittleEndianAtTheDocumentedOffsets) {
    Vismap map = makeVismap(VismapFrameType::Image, 0x0102, 3, 1);
    map.header.frameIndex = 0x0A0B0C0D0E0F1011;
    map.header.flags = 0x12340000u;
    map.header.position = {1.0, 0, 0};
    std::string b = encodeVismap(map);
    const std::string magic("\x89VISMAP\n", 8);
    EXPECT_EQ(b.substr(0, 8), magic);
    EXPECT_EQ(b.substr(kVersionAt, 4), std::string("\x01\x00\x00\x00", 4));
    EXPECT_EQ(b.substr(kFlagsAt, 4), std::string("\x00\x00\x34\x12", 4));
    EXPECT_EQ(readU32(b, kFileSizeAt), b.size());
    EXPECT_EQ(b.substr(kFileSizeAt + 4, 4), std::string(4, '\0'));
    EXPECT_EQ(b[kFrameTypeAt], 0);
    EXPECT_EQ(b[kLayoutAt], 0);
    EXPECT_EQ(b[kFaceOrderAt], 0);
    EXPECT_EQ(b[kEncodingAt], 0);
    EXPECT_EQ(b.substr(kWidthAt, 4), std::string("\x02\x01\x00\x00", 4));
    EXPECT_EQ(readU32(b, kHeightAt), 3u);
    EXPECT_EQ(readU32(b, kFaceCountAt), 1u);
    EXPECT_EQ(b.substr(kFrameIndexAt, 8), std::string("\x11\x10\x0F\x0E\x0D\x0C\x0B\x0A", 8));
    EXPECT_EQ(b.substr(kPositionAt, 8), std::string("\x00\x00\x00\x00\x00\x00\xF0\x3F", 8));
    // One face: length 2 (one varint: 774 ones), then the CRC.
    EXPECT_EQ(readU32(b, kHeaderBytes), 2u);
    EXPECT_EQ(b.substr(kHeaderBytes + 4, 2), std::string("\x86\x06", 2));  // 774 = 6*128 + 6
    EXPECT_EQ(b.size(), kHeaderBytes + 4 + 2 + 4);
    EXPECT_EQ(readU32(b, b.size() - 4), crc32Ieee(b.data(), b.size() - 4));

    Vismap cube = makeVismap(VismapFrameType::Global, 2, 2, 1);
    std::string c = encodeVismap(cube);
    EXPECT_EQ(c[kFrameTypeAt], 2);
    EXPECT_EQ(c[kLayoutAt], 1);
    EXPECT_EQ(c[kFaceOrderAt], 1);
    EXPECT_EQ(readU32(c, kFaceCountAt), 6u);
    EXPECT_EQ(c.size(), kHeaderBytes + 6 * (4 + 1) + 4);
}

TEST(VismapTest, EncodingIsDeterministic) {
    Vismap map = sampleLocal(8);
    EXPECT_EQ(encodeVismap(map), encodeVismap(map));
    EXPECT_EQ(encodeVismap(decodeVismap(encodeVismap(map), "mem")), encodeVismap(map));
}

// ---- The local hemicube ------------------------------------------------------------------------

TEST(VismapTest, HorizonRangesAreTheDocumentedOnes) {
    // The format's contract (docs/formats.md), checked against core/hemicube/hemicube.h's
    // definition.
    const int R = 8;
    for (int k = 0; k < R; ++k) {
        for (int other = 0; other < R; ++other) {
            EXPECT_EQ(aboveHorizon(CubeFace::PosX, k, other, R), k < R / 2);   // columns
            EXPECT_EQ(aboveHorizon(CubeFace::NegX, k, other, R), k >= R / 2);  // columns
            EXPECT_EQ(aboveHorizon(CubeFace::PosY, other, k, R), k >= R / 2);  // rows
            EXPECT_EQ(aboveHorizon(CubeFace::NegY, other, k, R), k < R / 2);   // rows
            EXPECT_TRUE(aboveHorizon(CubeFace::PosZ, k, other, R));
            EXPECT_FALSE(aboveHorizon(CubeFace::NegZ, k, other, R));
        }
    }
    for (int f = 0; f < 6; ++f)
        EXPECT_STREQ(vismapFaceName(VismapFrameType::Global, f),
                     cubeFaceName(static_cast<CubeFace>(f)));
}

TEST(VismapTest, WriterForcesBelowHorizonTexelsToZero) {
    for (uint32_t R : {2u, 4u, 32u}) {
        Vismap map = makeVismap(VismapFrameType::Local, R, R, 1);  // all ones, below too
        Vismap back = decodeVismap(encodeVismap(map), "mem");
        for (int f = 0; f < 5; ++f) {
            size_t ones = 0;
            for (uint32_t j = 0; j < R; ++j)
                for (uint32_t i = 0; i < R; ++i) {
                    EXPECT_EQ(
                        back.at(f, i, j),
                        aboveHorizon(static_cast<CubeFace>(f), int(i), int(j), int(R)) ? 1 : 0);
                    ones += back.at(f, i, j);
                }
            EXPECT_EQ(ones, f == 4 ? R * R : R * R / 2) << "face " << f;
        }
        // The input is left alone.
        for (const auto& face : map.faces)
            for (uint8_t t : face) ASSERT_EQ(t, 1);
    }
    // Global frames keep every texel.
    Vismap global = makeVismap(VismapFrameType::Global, 4, 4, 1);
    expectSame(decodeVismap(encodeVismap(global), "mem"), global);
}

TEST(VismapTest, ReaderRejectsAVisibleTexelBelowTheHorizon) {
    std::string file = encodeVismap(makeVismap(VismapFrameType::Local, 4, 4, 1));
    std::vector<uint8_t> allOnes = rleEncode(std::vector<uint8_t>(16, 1).data(), 16);
    VismapError e = decodeError(withFaceStream(file, 2, allOnes));
    expectContains(e, "face +Y");
    expectContains(e, "below the horizon");
}

// ---- Files -------------------------------------------------------------------------------------

TEST(VismapTest, FilesRoundTripAndAreWrittenAtomically) {
    TempDir dir;
    Vismap map = sampleLocal(16);
    const std::string path = dir.file("frame.3.vismap");
    writeVismapFile(path, map);
    expectSame(readVismapFile(path), map);
    // Overwrite in place; no temporary is left behind.
    map.header.frameIndex = 4;
    writeVismapFile(path, map);
    expectSame(readVismapFile(path), map);
    size_t entries = 0;
    for (const auto& entry : fs::directory_iterator(dir.path())) {
        ++entries;
        EXPECT_EQ(entry.path().filename(), "frame.3.vismap");
    }
    EXPECT_EQ(entries, 1u);
}

TEST(VismapTest, FileErrorsNameTheFile) {
    TempDir dir;
    const std::string missing = dir.file("missing.vismap");
    try {
        readVismapFile(missing);
        ADD_FAILURE() << "no error";
    } catch (const VismapError& e) {
        EXPECT_EQ(e.name(), missing);
        expectContains(e, missing);
        expectContains(e, "cannot open");
    }
    try {
        readVismapFile(dir.path().string());
        ADD_FAILURE() << "no error";
    } catch (const VismapError& e) {
        expectContains(e, "directory");
    }
    const std::string unwritable = dir.file("no/such/dir/x.vismap");
    try {
        writeVismapFile(unwritable, sampleLocal());
        ADD_FAILURE() << "no error";
    } catch (const VismapError& e) {
        expectContains(e, unwritable);
    }
    // A damaged file names itself and the offset.
    const std::string damaged = dir.file("damaged.vismap");
    {
        std::string bytes = encodeVismap(sampleLocal());
        bytes.resize(bytes.size() - 1);
        std::ofstream(damaged, std::ios::binary) << bytes;
    }
    try {
        readVismapFile(damaged);
        ADD_FAILURE() << "no error";
    } catch (const VismapError& e) {
        EXPECT_EQ(e.name(), damaged);
        expectContains(e, "truncated");
        EXPECT_NE(e.offset(), VismapError::kNoOffset);
    }
}

// ---- Adversarial input ------------------------------------------------------------------------

TEST(VismapAdversarialTest, EveryTruncationIsRejected) {
    for (VismapFrameType type : {VismapFrameType::Image, VismapFrameType::Local}) {
        Vismap map = type == VismapFrameType::Local ? sampleLocal(4)
                                                    : makeVismap(VismapFrameType::Image, 5, 3, 1);
        const std::string file = encodeVismap(map);
        for (size_t n = 0; n < file.size(); ++n) {
            SCOPED_TRACE("prefix of " + std::to_string(n) + " bytes");
            VismapError e = decodeError(file.substr(0, n));
            expectContains(e, "truncated");
        }
        expectSame(decodeVismap(file, "ok"), map);
    }
}

TEST(VismapAdversarialTest, EverySingleByteCorruptionIsRejected) {
    const Vismap map = sampleLocal(4);
    const std::string file = encodeVismap(map);
    for (size_t at = 0; at < file.size(); ++at) {
        for (int x = 1; x < 256; ++x) {
            std::string bad = file;
            bad[at] = char(uint8_t(bad[at]) ^ x);
            try {
                Vismap back = decodeVismap(bad, "corrupt");
                ADD_FAILURE() << "corrupting byte " << at << " with ^" << x << " went unnoticed";
                expectSame(back, map);
            } catch (const VismapError&) {
            }
        }
    }
}

// Every byte of `file` changed in every way with the CRC recomputed, as if the writer were
// broken: the reader throws VismapError or returns a map, which `check` examines and which must
// re-encode to the very same bytes (the encoding is canonical). Returns how many decoded.
int decodeEveryResealedByteChange(const std::string& file,
                                  const std::function<void(const Vismap&)>& check) {
    int decoded = 0;
    for (size_t at = 0; at + 4 < file.size(); ++at) {
        for (int x = 1; x < 256; ++x) {
            std::string bad = file;
            bad[at] = char(uint8_t(bad[at]) ^ x);
            fixCrc(bad);
            try {
                Vismap back = decodeVismap(bad, "fuzz");
                ++decoded;
                check(back);
                EXPECT_EQ(encodeVismap(back), bad);
            } catch (const VismapError&) {
            }
        }
    }
    return decoded;
}

TEST(VismapAdversarialTest, CorruptionBehindAValidChecksumFailsCleanly) {
    // The reader never crashes nor throws anything but VismapError.
    const int decoded =
        decodeEveryResealedByteChange(encodeVismap(sampleLocal(4)), [](const Vismap& back) {
            ASSERT_EQ(back.faces.size(), back.header.faceCount);
            for (const auto& face : back.faces) {
                ASSERT_EQ(face.size(), size_t(back.header.width) * back.header.height);
                for (uint8_t t : face) ASSERT_LE(t, 1);
            }
        });
    EXPECT_GT(decoded, 0);  // e.g. frame index, position and application flag bytes
}

TEST(VismapAdversarialTest, BadMagic) {
    std::string file = encodeVismap(sampleLocal());
    file[1] = 'W';
    VismapError e = decodeError(file);
    expectContains(e, "not a vismap file");
    EXPECT_EQ(e.offset(), 0u);
    expectContains(decodeError("P6\n2 2\n255\n"), "not a vismap file");
    expectContains(decodeError(std::string(200, '\0')), "not a vismap file");
}

TEST(VismapAdversarialTest, FutureVersionIsRejected) {
    std::string file = encodeVismap(sampleLocal());
    writeU32(file, kVersionAt, 3);
    fixCrc(file);
    VismapError e = decodeError(file);
    expectContains(e, "version 3 is newer");
    EXPECT_EQ(e.offset(), kVersionAt);
    writeU32(file, kVersionAt, 0);
    fixCrc(file);
    expectContains(decodeError(file), "version 0");
    // Version 2 is known, but holds coverage-float texels only.
    writeU32(file, kVersionAt, 2);
    fixCrc(file);
    VismapError binaryV2 = decodeError(file);
    expectContains(binaryV2, "stored as format version 1");
    EXPECT_EQ(binaryV2.offset(), kEncodingAt);
    // The writer sets the version from the encoding, whatever the header says.
    const std::string reference = encodeVismap(sampleLocal());
    for (uint32_t v : {0u, 2u, 3u, 0xFFFFFFFFu}) {
        Vismap map = sampleLocal();
        map.header.version = v;
        EXPECT_EQ(encodeVismap(map), reference) << "version " << v;
    }
}

TEST(VismapAdversarialTest, UnknownTexelEncodingIsRejected) {
    std::string file = encodeVismap(sampleLocal());
    file[kEncodingAt] = 1;
    fixCrc(file);
    VismapError reserved = decodeError(file);
    expectContains(reserved, "texel encoding 1");
    expectContains(reserved, "not supported");
    EXPECT_EQ(reserved.offset(), kEncodingAt);
    file[kEncodingAt] = 9;
    fixCrc(file);
    expectContains(decodeError(file), "unknown texel encoding 9");
    Vismap map = sampleLocal();
    map.header.texelEncoding = VismapTexelEncoding::Coverage16;
    EXPECT_THROW(encodeVismap(map), VismapError);
}

TEST(VismapAdversarialTest, OtherHeaderFieldsAreChecked) {
    const std::string file = encodeVismap(sampleLocal());
    auto patched = [&](size_t at, uint8_t value) {
        std::string s = file;
        s[at] = char(value);
        fixCrc(s);
        return s;
    };
    expectContains(decodeError(patched(kFrameTypeAt, 3)), "unknown frame type 3");
    expectContains(decodeError(patched(kFrameTypeAt, 2)), "6 face(s), not 5");
    expectContains(decodeError(patched(kLayoutAt, 0)), "layout 0");
    expectContains(decodeError(patched(kFaceOrderAt, 2)), "face order code 2");
    expectContains(decodeError(patched(kFlagsAt, 1)), "reserved flag bits 0x1");
    expectContains(decodeError(patched(kWidthAt, 5)), "square");
    expectContains(decodeError(patched(kFileSizeAt, 3)), "declared file size");
    expectContains(decodeError(patched(kFaceCountAt, 200)), "face(s), not 200");
    std::string nan = file;
    writeU64(nan, kPositionAt, 0x7FF8000000000000ull);
    fixCrc(nan);
    expectContains(decodeError(nan), "position is not finite");
}

TEST(VismapAdversarialTest, HugeDeclaredSizesAreRejectedBeforeAllocation) {
    const std::string file = encodeVismap(makeVismap(VismapFrameType::Global, 2, 2, 1));
    auto withSize = [&](uint32_t w, uint32_t h) {
        std::string s = file;
        writeU32(s, kWidthAt, w);
        writeU32(s, kHeightAt, h);
        fixCrc(s);
        return s;
    };
    // Six faces of 2^40 texels would be 6 TiB; the limit stops it before any allocation.
    expectContains(decodeError(withSize(1u << 20, 1u << 20)), "exceed the limit");
    expectContains(decodeError(withSize(0xFFFFFFFFu, 0xFFFFFFFFu)), "outside");
    expectContains(decodeError(withSize(16386, 16386)), "exceed the limit");
    expectContains(decodeError(withSize(0, 0)), "outside");
    // At the limit the header is fine, but the 1-byte streams do not cover 2^28 texels: the
    // streams are checked before the faces are allocated.
    expectContains(decodeError(withSize(16384, 16384)), "truncated");
    // An image may be long and thin within the limit.
    Vismap thin = makeVismap(VismapFrameType::Image, 1u << 20, 2, 1);
    expectSame(decodeVismap(encodeVismap(thin), "thin"), thin);
    EXPECT_THROW(makeVismap(VismapFrameType::Image, 1u << 20, 1u << 10), VismapError);
}

TEST(VismapAdversarialTest, RunLengthErrorsReportTheFaceAndFileOffset) {
    const std::string file = encodeVismap(makeVismap(VismapFrameType::Global, 4, 4, 1));
    const VismapFileInfo info = inspectVismap(file, "t");
    struct Case {
        std::vector<uint8_t> stream;
        std::string message;
        size_t offsetInStream;
    };
    const std::vector<Case> cases = {
        {{10}, "truncated", 1},           {{0x8A}, "truncated", 1},
        {{10, 7}, "overflows", 1},        {{16, 0}, "after the last run", 1},
        {{10, 0, 6}, "zero-length", 1},   {{0x80, 0x80, 0x80, 0x80, 0x80, 0x00}, "over-long", 0},
        {{0x90, 0x00}, "non-minimal", 0},
    };
    for (const Case& c : cases) {
        std::string bad = withFaceStream(file, 3, c.stream);
        VismapError e = decodeError(bad, "blobs.vismap");
        expectContains(e, "face -Y");
        expectContains(e, c.message);
        EXPECT_EQ(e.offset(), info.faceOffsets[3] + c.offsetInStream) << e.what();
    }
}

TEST(VismapAdversarialTest, TrailingBytesAndTableOverrunsAreRejected) {
    std::string file = encodeVismap(sampleLocal());
    expectContains(decodeError(file + '\0'), "unexpected byte");
    // A face length that runs past the data (file size and CRC kept consistent).
    std::string overrun = file;
    writeU32(overrun, kHeaderBytes, 1000);
    fixCrc(overrun);
    VismapError e = decodeError(overrun);
    expectContains(e, "face +X");
    expectContains(e, "runs past the end");
    EXPECT_EQ(e.offset(), kHeaderBytes);
}

// ---- The writer's checks
// -------------------------------------------------------------------------

TEST(VismapTest, WriterRejectsInconsistentMaps) {
    Vismap map = sampleLocal();
    map.faces[2][3] = 2;
    try {
        encodeVismap(map);
        ADD_FAILURE() << "no error";
    } catch (const VismapError& e) {
        expectContains(e, "face +Y texel (3, 0) is 2, not 0 or 1");
    }
    map = sampleLocal();
    map.faces.pop_back();
    EXPECT_THROW(encodeVismap(map), VismapError);
    map = sampleLocal();
    map.faces[1].push_back(0);
    EXPECT_THROW(encodeVismap(map), VismapError);
    map = sampleLocal();
    map.header.view.x = std::numeric_limits<double>::infinity();
    EXPECT_THROW(encodeVismap(map), VismapError);
    map = sampleLocal();
    map.header.flags = 0x10000u | 0x4u;
    EXPECT_THROW(encodeVismap(map), VismapError);
    EXPECT_THROW(makeVismap(VismapFrameType::Local, 5, 5), VismapError);   // odd R
    EXPECT_THROW(makeVismap(VismapFrameType::Global, 4, 8), VismapError);  // not square
    EXPECT_THROW(makeVismap(VismapFrameType::Image, 0, 8), VismapError);   // empty
    EXPECT_NO_THROW(makeVismap(VismapFrameType::Global, 5, 5));            // odd is fine here
}

// ---- Size
// ----------------------------------------------------------------------------------------

TEST(VismapTest, TypicalCubeMapIsFarSmallerThanOneBitPerTexel) {
    std::mt19937 rng(42);
    Vismap global = makeVismap(VismapFrameType::Global, 32, 32, 1);
    addBlobs(global, rng, 5);
    Vismap local = makeVismap(VismapFrameType::Local, 32, 32, 1);
    addBlobs(local, rng, 4);
    vismapClearBelowHorizon(local);
    const size_t globalBytes = encodeVismap(global).size();
    const size_t localBytes = encodeVismap(local).size();
    const size_t globalBitmap = 6 * 32 * 32 / 8, localBitmap = 5 * 32 * 32 / 8;
    std::cout << "[ sizes    ] global 6x32x32 with 5 blobs: " << globalBytes
              << " bytes (1 bit/texel: " << globalBitmap
              << "); local 5x32x32 with 4 blobs: " << localBytes
              << " bytes (1 bit/texel: " << localBitmap << ")\n";
    EXPECT_LT(globalBytes, globalBitmap / 2);
    EXPECT_LT(localBytes, localBitmap / 2);
    // An unoccluded vertex: the whole local hemicube in a few bytes past the header.
    Vismap open = makeVismap(VismapFrameType::Local, 32, 32, 1);
    EXPECT_LT(encodeVismap(open).size(), 120u + 5 * 4 + 4 + 5 * 70);
}

// ---- Coverage maps (texel encoding CoverageFloat, format version 2) ----------------------------

constexpr size_t kExactVisibleAt = 120, kExactCosineAt = 128, kHeaderBytesV2 = 136;

uint64_t readU64(const std::string& s, size_t at) {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= uint64_t(uint8_t(s[at + i])) << (8 * i);
    return v;
}
uint64_t doubleBits(double d) {
    uint64_t u;
    std::memcpy(&u, &d, 8);
    return u;
}
double doubleFromBits(uint64_t u) {
    double d;
    std::memcpy(&d, &u, 8);
    return d;
}

// A coverage face stream from (run length, value bits) pairs, as docs/formats.md spells it.
std::vector<uint8_t> coverageStream(const std::vector<std::pair<uint32_t, uint32_t>>& runs) {
    std::vector<uint8_t> out;
    for (const auto& [length, bits] : runs) {
        rleWriteVarint(length, out);
        for (int i = 0; i < 4; ++i) out.push_back(uint8_t(bits >> (8 * i)));
    }
    return out;
}
uint32_t floatBits(float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

// Random visible fractions: mostly fractional, with runs of 0 and 1 and awkward values.
void fillRandomCoverage(Vismap& map, std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::uniform_int_distribution<int> kind(0, 9);
    const float special[] = {0.0f,
                             1.0f,
                             std::nextafter(1.0f, 0.0f),
                             std::numeric_limits<float>::denorm_min(),
                             std::numeric_limits<float>::min(),
                             0.5f,
                             std::nextafter(0.5f, 0.0f)};
    for (auto& face : map.coverage) {
        for (size_t k = 0; k < face.size(); ++k) {
            const int c = kind(rng);
            if (c < 5)
                face[k] = u(rng);
            else if (c < 7 && k > 0)
                face[k] = face[k - 1];  // runs
            else
                face[k] = special[size_t(kind(rng)) % (sizeof special / sizeof *special)];
        }
    }
    vismapUpdateBinaryView(map);
}

Vismap sampleCoverageLocal(uint32_t R = 4, uint32_t seed = 11) {
    Vismap map = makeCoverageVismap(VismapFrameType::Local, R, R);
    map.header.position = {0.25, -1.5, 3.0};
    map.header.frameIndex = 23;
    map.header.exactVisible = 0.625;
    map.header.exactCosineWeighted = 0.71875;
    std::mt19937 rng(seed);
    fillRandomCoverage(map, rng);
    vismapClearBelowHorizon(map);
    return map;
}

TEST(VismapCoverageTest, MakeUpdateAndTexelValue) {
    Vismap map = makeCoverageVismap(VismapFrameType::Global, 4, 4, 0.75f);
    EXPECT_EQ(map.header.texelEncoding, VismapTexelEncoding::CoverageFloat);
    EXPECT_EQ(map.header.version, 2u);
    EXPECT_TRUE(std::isnan(map.header.exactVisible));
    EXPECT_TRUE(std::isnan(map.header.exactCosineWeighted));
    ASSERT_EQ(map.coverage.size(), 6u);
    ASSERT_EQ(map.faces.size(), 6u);
    for (int f = 0; f < 6; ++f) {
        ASSERT_EQ(map.coverage[f].size(), 16u);
        for (size_t k = 0; k < 16; ++k) {
            EXPECT_EQ(map.coverage[f][k], 0.75f);
            EXPECT_EQ(map.faces[f][k], 1);
            EXPECT_EQ(vismapTexelValue(map, f, k), 0.75);
        }
    }
    // The binary view: 1 where coverage >= 0.5.
    map.coverageAt(2, 1, 3) = 0.5f;
    map.coverageAt(2, 2, 3) = std::nextafter(0.5f, 0.0f);
    map.coverageAt(2, 3, 3) = 0.0f;
    vismapUpdateBinaryView(map);
    EXPECT_EQ(map.at(2, 1, 3), 1);
    EXPECT_EQ(map.at(2, 2, 3), 0);
    EXPECT_EQ(map.at(2, 3, 3), 0);
    EXPECT_EQ(vismapTexelValue(map, 2, 3 * 4 + 2), double(std::nextafter(0.5f, 0.0f)));
    EXPECT_EQ(makeCoverageVismap(VismapFrameType::Image, 3, 2, 0.25f).faces[0][5], 0);
    // Binary maps: the 0/1 texels, no coverage; the update is a no-op.
    Vismap binary = makeVismap(VismapFrameType::Image, 3, 2, 1);
    binary.at(0, 2, 1) = 0;
    EXPECT_EQ(vismapTexelValue(binary, 0, 0), 1.0);
    EXPECT_EQ(vismapTexelValue(binary, 0, 5), 0.0);
    vismapUpdateBinaryView(binary);
    EXPECT_TRUE(binary.coverage.empty());
    EXPECT_EQ(binary.faces[0], std::vector<uint8_t>({1, 1, 1, 1, 1, 0}));
    // Bad fills and sizes.
    EXPECT_THROW(makeCoverageVismap(VismapFrameType::Image, 2, 2, 1.5f), VismapError);
    EXPECT_THROW(makeCoverageVismap(VismapFrameType::Image, 2, 2, -0.25f), VismapError);
    EXPECT_THROW(makeCoverageVismap(VismapFrameType::Image, 2, 2, std::nanf("")), VismapError);
    EXPECT_THROW(makeCoverageVismap(VismapFrameType::Local, 3, 3), VismapError);
    EXPECT_EQ(vismapVersionFor(VismapTexelEncoding::BinaryRle), 1u);
    EXPECT_EQ(vismapVersionFor(VismapTexelEncoding::CoverageFloat), 2u);
    EXPECT_EQ(kVismapVersion, 2u);
    EXPECT_EQ(vismapTexelEncodingName(VismapTexelEncoding::BinaryRle), "binary-rle");
    EXPECT_EQ(vismapTexelEncodingName(VismapTexelEncoding::CoverageFloat), "coverage-float");
}

TEST(VismapCoverageTest, ClearBelowHorizonZeroesCoverage) {
    const uint32_t R = 8;
    Vismap map = makeCoverageVismap(VismapFrameType::Local, R, R, 0.75f);
    vismapClearBelowHorizon(map);
    for (int f = 0; f < 5; ++f)
        for (uint32_t j = 0; j < R; ++j)
            for (uint32_t i = 0; i < R; ++i) {
                const bool above = aboveHorizon(static_cast<CubeFace>(f), int(i), int(j), int(R));
                EXPECT_EQ(map.coverageAt(f, i, j), above ? 0.75f : 0.0f);
                EXPECT_EQ(map.at(f, i, j), above ? 1 : 0);
            }
}

TEST(VismapCoverageTest, LocalGlobalAndImageMapsRoundTripBitExactly) {
    std::mt19937 rng(77);
    for (uint32_t R : {2u, 4u, 6u, 16u, 64u, 128u}) {
        SCOPED_TRACE("R = " + std::to_string(R));
        Vismap global = makeCoverageVismap(VismapFrameType::Global, R, R);
        global.header.frameIndex = R;
        global.header.view = {0.0, -0.0, 1.0};
        fillRandomCoverage(global, rng);
        Vismap back = decodeVismap(encodeVismap(global), "mem");
        expectSame(back, global);
        EXPECT_EQ(back.header.version, 2u);

        Vismap local = makeCoverageVismap(VismapFrameType::Local, R, R);
        fillRandomCoverage(local, rng);
        vismapClearBelowHorizon(local);
        expectSame(decodeVismap(encodeVismap(local), "mem"), local);
    }
    for (const auto& [w, h] :
         std::vector<std::pair<uint32_t, uint32_t>>{{1, 1}, {7, 3}, {64, 16}}) {
        Vismap image = makeCoverageVismap(VismapFrameType::Image, w, h);
        fillRandomCoverage(image, rng);
        expectSame(decodeVismap(encodeVismap(image), "mem"), image);
    }
    // Re-encoding what was read gives the same bytes.
    const std::string bytes = encodeVismap(sampleCoverageLocal(8));
    EXPECT_EQ(encodeVismap(decodeVismap(bytes, "mem")), bytes);
    // Files too.
    TempDir dir;
    const Vismap map = sampleCoverageLocal(16);
    writeVismapFile(dir.file("c.vismap"), map);
    expectSame(readVismapFile(dir.file("c.vismap")), map);
}

TEST(VismapCoverageTest, WriterIgnoresTheBinaryViewAndMasksBelowTheHorizon) {
    const uint32_t R = 4;
    Vismap map = makeCoverageVismap(VismapFrameType::Local, R, R, 0.875f);  // below too
    const std::string reference = encodeVismap(map);
    map.faces.clear();  // the writer reads coverage only
    EXPECT_EQ(encodeVismap(map), reference);
    map.faces.assign(5, std::vector<uint8_t>(R * R, 0));
    EXPECT_EQ(encodeVismap(map), reference);
    Vismap back = decodeVismap(reference, "mem");
    for (int f = 0; f < 5; ++f)
        for (uint32_t j = 0; j < R; ++j)
            for (uint32_t i = 0; i < R; ++i) {
                const bool above = aboveHorizon(static_cast<CubeFace>(f), int(i), int(j), int(R));
                EXPECT_EQ(back.coverageAt(f, i, j), above ? 0.875f : 0.0f);
                EXPECT_EQ(back.at(f, i, j), above ? 1 : 0);  // the binary view is filled
            }
    // The input is left alone.
    for (const auto& face : map.coverage)
        for (float c : face) ASSERT_EQ(c, 0.875f);
    // -0.0 is written as +0 (and merges with +0 into one run).
    Vismap zeros = makeCoverageVismap(VismapFrameType::Image, 4, 1, 0.0f);
    zeros.coverage[0][1] = -0.0f;
    Vismap plain = makeCoverageVismap(VismapFrameType::Image, 4, 1, 0.0f);
    EXPECT_EQ(encodeVismap(zeros), encodeVismap(plain));
    EXPECT_EQ(inspectVismap(encodeVismap(zeros), "z").faceBytes[0], 1u + 4u);
}

TEST(VismapCoverageTest, ExactFractionsRoundTripIncludingNaN) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<double> values = {nan,
                                        0.0,
                                        1.0,
                                        0.5,
                                        0.1,
                                        -0.0,
                                        std::nextafter(1.0, 0.0),
                                        std::numeric_limits<double>::denorm_min()};
    for (double a : values)
        for (double b : values) {
            Vismap map = sampleCoverageLocal(4);
            map.header.exactVisible = a;
            map.header.exactCosineWeighted = b;
            const std::string bytes = encodeVismap(map);
            Vismap back = decodeVismap(bytes, "mem");
            expectSame(back, map);
            EXPECT_EQ(readU64(bytes, kExactVisibleAt),
                      std::isnan(a) ? 0x7FF8000000000000ull : doubleBits(a));
            EXPECT_EQ(readU64(bytes, kExactCosineAt),
                      std::isnan(b) ? 0x7FF8000000000000ull : doubleBits(b));
        }
    // Any NaN the caller holds is stored as the canonical one.
    Vismap map = sampleCoverageLocal(4);
    map.header.exactVisible = doubleFromBits(0xFFF8000000000001ull);  // negative, with payload
    map.header.exactCosineWeighted = doubleFromBits(0x7FF0000000000001ull);  // signalling
    const std::string bytes = encodeVismap(map);
    EXPECT_EQ(readU64(bytes, kExactVisibleAt), 0x7FF8000000000000ull);
    EXPECT_EQ(readU64(bytes, kExactCosineAt), 0x7FF8000000000000ull);
    // The writer refuses anything else.
    for (double bad :
         {1.5, -0.25, std::nextafter(1.0, 2.0), -std::numeric_limits<double>::min(),
          std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
        Vismap m = sampleCoverageLocal(4);
        m.header.exactVisible = bad;
        EXPECT_THROW(encodeVismap(m), VismapError) << bad;
        m = sampleCoverageLocal(4);
        m.header.exactCosineWeighted = bad;
        EXPECT_THROW(encodeVismap(m), VismapError) << bad;
    }
    // A binary map has nowhere to store them.
    Vismap binary = sampleLocal();
    binary.header.exactVisible = 0.5;
    try {
        encodeVismap(binary);
        ADD_FAILURE() << "no error";
    } catch (const VismapError& e) {
        expectContains(e, "only a coverage-float map stores exact fractions");
    }
    // Read back from a binary file: not given.
    Vismap back = decodeVismap(encodeVismap(sampleLocal()), "mem");
    EXPECT_TRUE(std::isnan(back.header.exactVisible));
    EXPECT_TRUE(std::isnan(back.header.exactCosineWeighted));
}

TEST(VismapCoverageTest, BinaryFilesStayVersion1ByteForByteAndCoverageFilesAreVersion2) {
    // The example of docs/formats.md, as written before version 2 existed.
    const std::string documented(
        "\x89\x56\x49\x53\x4d\x41\x50\x0a\x01\x00\x00\x00\x00\x00\x00\x00"
        "\xa1\x00\x00\x00\x00\x00\x00\x00\x01\x01\x01\x00\x02\x00\x00\x00"
        "\x02\x00\x00\x00\x05\x00\x00\x00\x07\x00\x00\x00\x00\x00\x00\x00"
        "\x00\x00\x00\x00\x00\x00\xf0\x3f\x00\x00\x00\x00\x00\x00\x00\x40"
        "\x00\x00\x00\x00\x00\x00\x08\x40\x00\x00\x00\x00\x00\x00\x00\x00"
        "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\xf0\x3f"
        "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\xf0\x3f"
        "\x00\x00\x00\x00\x00\x00\x00\x00\x04\x00\x00\x00\x01\x01\x01\x01"
        "\x05\x00\x00\x00\x00\x01\x01\x01\x01\x03\x00\x00\x00\x00\x02\x02"
        "\x02\x00\x00\x00\x02\x02\x03\x00\x00\x00\x00\x01\x03\x12\x1f\x90"
        "\x38",
        161);
    Vismap example = makeVismap(VismapFrameType::Local, 2, 2, 1);
    example.header.position = {1, 2, 3};
    example.header.frameIndex = 7;
    example.at(4, 0, 0) = 0;
    EXPECT_EQ(example.header.version, 1u);
    EXPECT_EQ(encodeVismap(example), documented);
    Vismap read = decodeVismap(documented, "doc");
    EXPECT_EQ(read.header.version, 1u);
    EXPECT_EQ(read.header.texelEncoding, VismapTexelEncoding::BinaryRle);
    EXPECT_TRUE(read.coverage.empty());
    EXPECT_EQ(inspectVismap(documented, "doc").headerBytes, 120u);

    // The same frame as coverage: version 2, encoding 2, the 16-byte extension, then the faces.
    Vismap coverage = makeCoverageVismap(VismapFrameType::Local, 2, 2, 1.0f);
    coverage.header.position = {1, 2, 3};
    coverage.header.frameIndex = 7;
    coverage.header.exactVisible = 0.9375;
    coverage.coverageAt(4, 0, 0) = 0.25f;
    const std::string c = encodeVismap(coverage);
    EXPECT_EQ(readU32(c, kVersionAt), 2u);
    EXPECT_EQ(uint8_t(c[kEncodingAt]), 2);
    EXPECT_EQ(c.substr(kFlagsAt, 4), documented.substr(kFlagsAt, 4));
    EXPECT_EQ(c.substr(kFrameTypeAt, 3), documented.substr(kFrameTypeAt, 3));
    EXPECT_EQ(c.substr(kWidthAt, kHeaderBytes - kWidthAt),
              documented.substr(kWidthAt, kHeaderBytes - kWidthAt));
    EXPECT_EQ(readU64(c, kExactVisibleAt), doubleBits(0.9375));
    EXPECT_EQ(readU64(c, kExactCosineAt), 0x7FF8000000000000ull);
    const VismapFileInfo info = inspectVismap(c, "c");
    EXPECT_EQ(info.headerBytes, kHeaderBytesV2);
    EXPECT_EQ(info.faceOffsets[0], kHeaderBytesV2 + 4);
    // +X: 1.0, 0, 1.0, 0 (column 0 above the horizon): four runs of one texel.
    EXPECT_EQ(readU32(c, kHeaderBytesV2), 4u * 5u);
    const std::vector<uint8_t> plusX =
        coverageStream({{1, floatBits(1)}, {1, 0}, {1, floatBits(1)}, {1, 0}});
    EXPECT_EQ(c.substr(kHeaderBytesV2 + 4, 20),
              std::string(reinterpret_cast<const char*>(plusX.data()), plusX.size()));
    // +Z: 0.25, then three texels of 1.0.
    const std::vector<uint8_t> plusZ = coverageStream({{1, floatBits(0.25f)}, {3, floatBits(1)}});
    EXPECT_EQ(c.substr(info.faceOffsets[4], info.faceBytes[4]),
              std::string(reinterpret_cast<const char*>(plusZ.data()), plusZ.size()));
    EXPECT_EQ(readU64(c, kFileSizeAt), c.size());
    EXPECT_EQ(readU32(c, c.size() - 4), crc32Ieee(c.data(), c.size() - 4));
    // The whole file: the coverage example of docs/formats.md.
    const std::string documentedCoverage(
        "\x89\x56\x49\x53\x4d\x41\x50\x0a\x02\x00\x00\x00\x00\x00\x00\x00"
        "\xe6\x00\x00\x00\x00\x00\x00\x00\x01\x01\x01\x02\x02\x00\x00\x00"
        "\x02\x00\x00\x00\x05\x00\x00\x00\x07\x00\x00\x00\x00\x00\x00\x00"
        "\x00\x00\x00\x00\x00\x00\xf0\x3f\x00\x00\x00\x00\x00\x00\x00\x40"
        "\x00\x00\x00\x00\x00\x00\x08\x40\x00\x00\x00\x00\x00\x00\x00\x00"
        "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\xf0\x3f"
        "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\xf0\x3f"
        "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\xee\x3f"
        "\x00\x00\x00\x00\x00\x00\xf8\x7f\x14\x00\x00\x00\x01\x00\x00\x80"
        "\x3f\x01\x00\x00\x00\x00\x01\x00\x00\x80\x3f\x01\x00\x00\x00\x00"
        "\x14\x00\x00\x00\x01\x00\x00\x00\x00\x01\x00\x00\x80\x3f\x01\x00"
        "\x00\x00\x00\x01\x00\x00\x80\x3f\x0a\x00\x00\x00\x02\x00\x00\x00"
        "\x00\x02\x00\x00\x80\x3f\x0a\x00\x00\x00\x02\x00\x00\x80\x3f\x02"
        "\x00\x00\x00\x00\x0a\x00\x00\x00\x01\x00\x00\x80\x3e\x03\x00\x00"
        "\x80\x3f\x25\xb7\xa4\xef",
        230);
    EXPECT_EQ(c, documentedCoverage);
    // A coverage map whose header.version says 1 is written as version 2 all the same.
    coverage.header.version = 1;
    EXPECT_EQ(encodeVismap(coverage), c);
}

TEST(VismapCoverageTest, RunMergingMakesAConstantFaceTiny) {
    const uint32_t R = 512;
    const std::string g = encodeVismap(makeCoverageVismap(VismapFrameType::Global, R, R, 0.25f));
    // Each face: one run of 2^18 texels (a 3-byte varint) and its value.
    EXPECT_EQ(g.size(), kHeaderBytesV2 + 6 * (4 + 3 + 4) + 4);
    const VismapFileInfo info = inspectVismap(
        encodeVismap(makeCoverageVismap(VismapFrameType::Local, R, R, 0.25f)), "local");
    EXPECT_EQ(info.faceBytes[4], 3u + 4u);             // +Z: one run
    EXPECT_EQ(info.faceBytes[2], 2u * (3u + 4u));      // +Y: 0 below, 0.25 above
    EXPECT_EQ(info.faceBytes[3], 2u * (3u + 4u));      // -Y: 0.25 above, 0 below
    EXPECT_EQ(info.faceBytes[0], 2u * R * (2u + 4u));  // +X: two runs a row
    // Equal neighbours merge whatever produced them.
    Vismap image = makeCoverageVismap(VismapFrameType::Image, 6, 1, 0.0f);
    image.coverage[0] = {0.5f, 0.5f, 0.5f, 0.125f, 0.125f, 0.5f};
    EXPECT_EQ(inspectVismap(encodeVismap(image), "i").faceBytes[0], 3u * (1u + 4u));
}

TEST(VismapCoverageTest, WriterRejectsBadCoverage) {
    auto expectRejected = [](const Vismap& map, const std::string& text) {
        try {
            encodeVismap(map);
            ADD_FAILURE() << "no error for " << text;
        } catch (const VismapError& e) {
            expectContains(e, text);
        }
    };
    for (float bad : {1.0000001f, -0.25f, std::nanf(""), std::numeric_limits<float>::infinity(),
                      -std::numeric_limits<float>::denorm_min()}) {
        Vismap map = sampleCoverageLocal(4);
        map.coverage[4][5] = bad;
        expectRejected(map, "face +Z texel (1, 1) has coverage");
    }
    Vismap map = sampleCoverageLocal(4);
    map.coverage.pop_back();
    expectRejected(map, "coverage array");
    map = sampleCoverageLocal(4);
    map.coverage[2].push_back(0);
    expectRejected(map, "face +Y holds 17 texels");
    Vismap binary = sampleLocal();
    binary.coverage = sampleCoverageLocal(4).coverage;
    expectRejected(binary, "holds coverage arrays");
    Vismap reserved = sampleCoverageLocal(4);
    reserved.header.texelEncoding = VismapTexelEncoding::Coverage16;
    expectRejected(reserved, "reserved");
}

TEST(VismapCoverageTest, EveryTruncationAndEveryFlippedByteIsRejected) {
    const Vismap map = sampleCoverageLocal(4);
    const std::string file = encodeVismap(map);
    for (size_t n = 0; n < file.size(); ++n) {
        SCOPED_TRACE("prefix of " + std::to_string(n) + " bytes");
        expectContains(decodeError(file.substr(0, n)), "truncated");
    }
    for (size_t at = 0; at < file.size(); ++at)
        for (int x = 1; x < 256; ++x) {
            std::string bad = file;
            bad[at] = char(uint8_t(bad[at]) ^ x);
            try {
                decodeVismap(bad, "corrupt");
                ADD_FAILURE() << "corrupting byte " << at << " with ^" << x << " went unnoticed";
            } catch (const VismapError&) {
            }
        }
}

TEST(VismapCoverageTest, CorruptionBehindAValidChecksumFailsCleanly) {
    const int decoded =
        decodeEveryResealedByteChange(encodeVismap(sampleCoverageLocal(4)), [](const Vismap& back) {
            ASSERT_EQ(back.coverage.size(), back.header.faceCount);
            for (const auto& face : back.coverage)
                for (float c : face) ASSERT_TRUE(c >= 0 && c <= 1);
        });
    EXPECT_GT(decoded, 0);  // e.g. a coverage value's low mantissa bits
}

TEST(VismapCoverageTest, BadStreamsAreRejectedWithTheFaceAndFileOffset) {
    const std::string file = encodeVismap(makeCoverageVismap(VismapFrameType::Global, 4, 4, 1));
    const VismapFileInfo info = inspectVismap(file, "t");
    const uint32_t half = floatBits(0.5f), quarter = floatBits(0.25f);
    struct Case {
        std::vector<uint8_t> stream;
        std::string message;
        size_t offsetInStream;
    };
    auto cut = [](std::vector<uint8_t> s, size_t n) {
        s.resize(s.size() - n);
        return s;
    };
    auto plus = [](std::vector<uint8_t> s, uint8_t b) {
        s.push_back(b);
        return s;
    };
    const std::vector<Case> cases = {
        {coverageStream({{10, half}}), "ends after 10 of 16 texels", 5},
        {coverageStream({{10, half}, {7, quarter}}), "run of 7 texels overflows", 5},
        {coverageStream({{17, half}}), "run of 17 texels overflows", 0},
        {coverageStream({{0, half}, {16, quarter}}), "zero-length run", 0},
        {plus(coverageStream({{16, half}}), 0), "1 unexpected byte(s) after the last run", 5},
        {cut(coverageStream({{16, half}}), 2), "inside the coverage value", 1},
        {coverageStream({{8, half}, {8, half}}), "repeats the value", 5},
        {coverageStream({{16, floatBits(1.5f)}}), "outside [0, 1]", 1},
        {coverageStream({{16, floatBits(std::nextafter(1.0f, 2.0f))}}), "outside [0, 1]", 1},
        {coverageStream({{4, half}, {12, floatBits(-0.25f)}}), "outside [0, 1]", 6},
        {coverageStream({{16, 0x80000001u}}), "outside [0, 1]", 1},  // -denorm_min
        {coverageStream({{16, 0x80000000u}}), "-0", 1},
        {coverageStream({{16, 0x7FC00000u}}), "not finite", 1},
        {coverageStream({{16, 0xFFC00001u}}), "not finite", 1},
        {coverageStream({{16, 0x7F800000u}}), "not finite", 1},
        {{0x90, 0x00, 0, 0, 0, 0}, "non-minimal", 0},
        {{}, "ends after 0 of 16 texels", 0},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.message);
        VismapError e = decodeError(withFaceStream(file, 3, c.stream), "cov.vismap");
        expectContains(e, "face -Y");
        expectContains(e, c.message);
        EXPECT_EQ(e.offset(), info.faceOffsets[3] + c.offsetInStream) << e.what();
        // inspectVismap reads no texels: the stream's damage is decodeVismap's to find.
        EXPECT_NO_THROW(inspectVismap(withFaceStream(file, 3, c.stream), "cov.vismap"));
    }
    // And the same streams, made right, decode.
    Vismap good = decodeVismap(
        withFaceStream(file, 3, coverageStream({{4, half}, {12, floatBits(0.0f)}})), "ok");
    EXPECT_EQ(good.coverageAt(3, 3, 0), 0.5f);
    EXPECT_EQ(good.coverageAt(3, 0, 1), 0.0f);
    EXPECT_EQ(good.at(3, 3, 0), 1);
    EXPECT_EQ(good.at(3, 0, 1), 0);
}

TEST(VismapCoverageTest, ReaderRejectsNonzeroCoverageBelowTheHorizon) {
    const std::string file = encodeVismap(makeCoverageVismap(VismapFrameType::Local, 4, 4, 1));
    // +Y: rows j >= 2 are above; a tiny nonzero value in row 0 is refused.
    const std::vector<uint8_t> stream = coverageStream(
        {{1, floatBits(std::numeric_limits<float>::denorm_min())}, {7, 0}, {8, floatBits(1)}});
    VismapError e = decodeError(withFaceStream(file, 2, stream));
    expectContains(e, "face +Y");
    expectContains(e, "texel (0, 0) lies below the horizon but is stored as coverage");
    // Zero there is fine.
    EXPECT_NO_THROW(
        decodeVismap(withFaceStream(file, 2, coverageStream({{8, 0}, {8, floatBits(1)}})), "ok"));
}

TEST(VismapCoverageTest, HeaderChecksOfVersion2) {
    const std::string coverage = encodeVismap(sampleCoverageLocal(4));
    // A version-1 file claiming float coverage.
    std::string v1 = encodeVismap(sampleLocal());
    v1[kEncodingAt] = 2;
    fixCrc(v1);
    VismapError e = decodeError(v1);
    expectContains(e, "texel encoding 2 (float coverage) needs format version 2");
    EXPECT_EQ(e.offset(), kEncodingAt);
    // A coverage file relabelled version 1.
    std::string relabelled = coverage;
    writeU32(relabelled, kVersionAt, 1);
    fixCrc(relabelled);
    expectContains(decodeError(relabelled), "needs format version 2");
    // Coverage16 stays reserved in version 2.
    std::string reserved = coverage;
    reserved[kEncodingAt] = 1;
    fixCrc(reserved);
    expectContains(decodeError(reserved), "is reserved");
    // Newer versions are refused before anything else, coverage or not.
    std::string v3 = coverage;
    writeU32(v3, kVersionAt, 3);
    fixCrc(v3);
    expectContains(decodeError(v3), "format version 3 is newer");
    // The exact fractions: finite in [0, 1] or the canonical NaN.
    auto withExact = [&](size_t at, uint64_t bits) {
        std::string s = coverage;
        writeU64(s, at, bits);
        fixCrc(s);
        return s;
    };
    for (size_t at : {kExactVisibleAt, kExactCosineAt}) {
        SCOPED_TRACE(at);
        for (uint64_t bad : {doubleBits(1.5), doubleBits(-0.5), doubleBits(2.0),
                             uint64_t(0x7FF0000000000000ull), uint64_t(0xFFF0000000000000ull)}) {
            VismapError x = decodeError(withExact(at, bad));
            expectContains(x, "is neither NaN (not given) nor in [0, 1]");
            EXPECT_EQ(x.offset(), at);
        }
        for (uint64_t nan : {uint64_t(0xFFF8000000000000ull), uint64_t(0x7FF8000000000001ull),
                             uint64_t(0x7FF0000000000001ull)}) {
            VismapError x = decodeError(withExact(at, nan));
            expectContains(x, "NaN other than");
            EXPECT_EQ(x.offset(), at);
        }
        EXPECT_TRUE(std::isnan(
            at == kExactVisibleAt
                ? decodeVismap(withExact(at, 0x7FF8000000000000ull), "n").header.exactVisible
                : decodeVismap(withExact(at, 0x7FF8000000000000ull), "n")
                      .header.exactCosineWeighted));
        EXPECT_EQ(decodeVismap(withExact(at, doubleBits(1.0)), "one").faces.size(), 5u);
    }
    // A declared size too small for the version-2 header.
    std::string small = coverage;
    writeU64(small, kFileSizeAt, 130);
    fixCrc(small);
    expectContains(decodeError(small), "smaller than the smallest vismap file of version 2");
    // Huge declared sizes are refused before allocation, as in version 1.
    std::string huge = coverage;
    writeU32(huge, kWidthAt, 16384);
    writeU32(huge, kHeightAt, 16384);
    fixCrc(huge);
    expectContains(decodeError(huge), "truncated");
    writeU32(huge, kWidthAt, 1u << 20);
    writeU32(huge, kHeightAt, 1u << 20);
    fixCrc(huge);
    expectContains(decodeError(huge), "exceed the limit");
}

TEST(VismapCoverageTest, VisibleFractionsAreTheWeightedSumsOfTheCoverage) {
    const int R = 8;
    std::shared_ptr<const HemicubeWeights> w = sharedHemicubeWeights(R);
    std::mt19937 rng(9);
    // Local: by hand from the exact texel weights.
    Vismap local = makeCoverageVismap(VismapFrameType::Local, R, R);
    fillRandomCoverage(local, rng);
    vismapClearBelowHorizon(local);
    double solid = 0, cosine = 0;
    for (int f = 0; f < 5; ++f)
        for (int j = 0; j < R; ++j)
            for (int i = 0; i < R; ++i) {
                const double c = local.coverageAt(f, uint32_t(i), uint32_t(j));
                solid += c * w->localSolidAngle(static_cast<CubeFace>(f), i, j);
                cosine += c * w->cosineWeight(static_cast<CubeFace>(f), i, j);
            }
    VisibleFractions v = visibleFractions(local);
    EXPECT_NEAR(v.visible, solid / (2 * M_PI), 1e-14);
    EXPECT_NEAR(v.cosineWeighted, cosine, 1e-14);
    EXPECT_GT(v.visible, 0.05);
    EXPECT_LT(v.visible, 0.95);

    // Global solid angle by hand; the cosine-weighted fraction by linearity: coverage 0.375 on
    // a set of texels gives 0.375 times what the binary map of that set gives.
    Vismap global = makeCoverageVismap(VismapFrameType::Global, R, R);
    fillRandomCoverage(global, rng);
    solid = 0;
    for (int f = 0; f < 6; ++f)
        for (int j = 0; j < R; ++j)
            for (int i = 0; i < R; ++i)
                solid += global.coverageAt(f, uint32_t(i), uint32_t(j)) *
                         w->solidAngle(static_cast<CubeFace>(f), i, j);
    EXPECT_NEAR(visibleFractions(global).visible, solid / (4 * M_PI), 1e-14);
    Vismap set = makeVismap(VismapFrameType::Global, R, R);
    Vismap scaled = makeCoverageVismap(VismapFrameType::Global, R, R);
    set.header.view = scaled.header.view = glm::normalize(glm::dvec3(0.3, -0.2, 0.9));
    std::bernoulli_distribution in(0.4);
    for (int f = 0; f < 6; ++f)
        for (size_t k = 0; k < size_t(R * R); ++k)
            if (in(rng)) {
                set.faces[f][k] = 1;
                scaled.coverage[f][k] = 0.375f;
            }
    const VisibleFractions vs = visibleFractions(set), vc = visibleFractions(scaled);
    EXPECT_NEAR(vc.visible, 0.375 * vs.visible, 1e-15);
    EXPECT_NEAR(vc.cosineWeighted, 0.375 * vs.cosineWeighted, 1e-15);
    EXPECT_GT(vs.cosineWeighted, 0.1);

    // A coverage map of 0s and 1s gives exactly the binary map's fractions.
    for (VismapFrameType type :
         {VismapFrameType::Local, VismapFrameType::Global, VismapFrameType::Image}) {
        Vismap binary = type == VismapFrameType::Local ? sampleLocal(R) : makeVismap(type, R, R);
        if (type != VismapFrameType::Local) fillRandom(binary, rng, 0.5);
        Vismap asCoverage = makeCoverageVismap(type, R, R);
        asCoverage.header.view = binary.header.view;
        for (size_t f = 0; f < binary.faces.size(); ++f)
            for (size_t k = 0; k < binary.faces[f].size(); ++k)
                asCoverage.coverage[f][k] = binary.faces[f][k];
        const VisibleFractions a = visibleFractions(binary), b = visibleFractions(asCoverage);
        EXPECT_EQ(a.visible, b.visible);
        EXPECT_EQ(a.cosineWeighted, b.cosineWeighted);
    }

    // Image (hemisphere parameterization): uniform coverage c gives c, exactly in both.
    Vismap image = makeCoverageVismap(VismapFrameType::Image, 16, 8, 0.25f);
    v = visibleFractions(image);
    EXPECT_NEAR(v.visible, 0.25, 1e-15);
    EXPECT_NEAR(v.cosineWeighted, 0.25, 1e-15);
    // One row by hand: row y spans theta in [pi/2 y/H, pi/2 (y+1)/H].
    Vismap row = makeCoverageVismap(VismapFrameType::Image, 16, 8, 0.0f);
    for (uint32_t x = 0; x < 16; ++x) row.coverageAt(0, x, 3) = x < 4 ? 0.5f : 0.125f;
    const double t0 = M_PI / 2 * 3 / 8, t1 = M_PI / 2 * 4 / 8, dphi = 2 * M_PI / 16;
    const double sum = 4 * 0.5 + 12 * 0.125;
    v = visibleFractions(row);
    EXPECT_NEAR(v.visible, sum * (std::cos(t0) - std::cos(t1)) * dphi / (2 * M_PI), 1e-15);
    EXPECT_NEAR(
        v.cosineWeighted,
        sum * 0.5 * (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0)) * dphi / M_PI,
        1e-15);
}

// summarizeVismap sums a binary local file's runs without expanding its texels: the same bits as
// visibleFractions of the decoded map, within rounding of the texel-by-texel sum, at resolutions
// summed by runs and above them, with runs that cross rows and cover whole faces.
TEST(VismapFractionsTest, SummaryOfTheFileEqualsTheDecodedMapsFractions) {
    std::mt19937 rng(11);
    for (uint32_t R : {2u, 4u, 8u, 32u, 64u, 1026u}) {
        for (double density : {0.0, 0.3, 0.9, 1.0}) {
            if (R > 1024 && (density == 0.0 || density == 0.9)) continue;  // time under ASan
            Vismap map = makeVismap(VismapFrameType::Local, R, R, 1);
            if (density < 1) fillRandom(map, rng, density);
            if (density > 0 && density < 1) addBlobs(map, rng, 3);
            vismapClearBelowHorizon(map);
            const std::string bytes = encodeVismap(map);
            const VismapSummary s = summarizeVismap(bytes, "mem");
            const VisibleFractions v = visibleFractions(decodeVismap(bytes, "mem"));
            EXPECT_EQ(s.fractions.visible, v.visible) << R << " " << density;
            EXPECT_EQ(s.fractions.cosineWeighted, v.cosineWeighted) << R << " " << density;
            EXPECT_EQ(s.header.width, R);
            EXPECT_EQ(s.fractionalTexels, 0);
            // Against the texel-by-texel sum of the exact weights.
            std::shared_ptr<const HemicubeWeights> w = sharedHemicubeWeights(int(R));
            double solid = 0, cosine = 0;
            for (int f = 0; f < 5; ++f)
                for (uint32_t j = 0; j < R; ++j)
                    for (uint32_t i = 0; i < R; ++i)
                        if (map.at(f, i, j)) {
                            solid += w->localSolidAngle(CubeFace(f), int(i), int(j));
                            cosine += w->cosineWeight(CubeFace(f), int(i), int(j));
                        }
            EXPECT_NEAR(s.fractions.visible, solid / (2 * M_PI), 1e-13) << R << " " << density;
            EXPECT_NEAR(s.fractions.cosineWeighted, cosine, 1e-13) << R << " " << density;
            if (density == 0) {
                EXPECT_EQ(s.fractions.visible, 0.0);
            }
            if (density == 1) {
                // Above R = 1024 a texel-by-texel sum of 5 R^2 terms: its rounding grows with R.
                EXPECT_NEAR(s.fractions.visible, 1.0, R > 1024 ? 1e-12 : 1e-14) << R;
            }
        }
    }
    // Other maps are decoded: a coverage map's fractional texels are counted.
    Vismap coverage = makeCoverageVismap(VismapFrameType::Local, 8, 8);
    fillRandomCoverage(coverage, rng);
    vismapClearBelowHorizon(coverage);
    const VismapSummary c = summarizeVismap(encodeVismap(coverage), "mem");
    const Vismap decoded = decodeVismap(encodeVismap(coverage), "mem");
    EXPECT_EQ(c.fractions.visible, visibleFractions(decoded).visible);
    EXPECT_EQ(c.fractionalTexels, fractionalTexels(decoded));
    EXPECT_GT(c.fractionalTexels, 0);
}

// A damaged file gets the decoder's message from the summary too.
TEST(VismapFractionsTest, SummaryRejectsWhatTheDecoderRejects) {
    std::string file = encodeVismap(makeVismap(VismapFrameType::Local, 4, 4, 1));
    std::vector<uint8_t> allOnes = rleEncode(std::vector<uint8_t>(16, 1).data(), 16);
    const std::string belowHorizon = withFaceStream(file, 2, allOnes);
    std::string truncatedRun = withFaceStream(file, 4, {0x05});  // 5 of 16 texels
    for (const std::string& bad : {belowHorizon, truncatedRun}) {
        const std::string expected = decodeError(bad).what();
        try {
            summarizeVismap(bad, "test.vismap");
            ADD_FAILURE() << "no error for: " << expected;
        } catch (const VismapError& e) {
            EXPECT_EQ(std::string(e.what()), expected);
        }
    }
}

TEST(VismapCoverageTest, FileHoldsFrameRespectsTheEncoding) {
    TempDir dir;
    Mat4 cameraToWorld(1.0);
    cameraToWorld[3] = glm::dvec4(0.25, -1.5, 3.0, 1.0);
    Vismap coverage = sampleCoverageLocal(4);
    coverage.header.frameIndex = 5;
    Vismap binary = sampleLocal(4);
    binary.header.frameIndex = 5;
    const std::string c = dir.file("c.vismap"), b = dir.file("b.vismap");
    writeVismapFile(c, coverage);
    writeVismapFile(b, binary);
    const auto Local = VismapFrameType::Local;
    EXPECT_TRUE(
        vismapFileHoldsFrame(c, Local, 4, 4, 5, cameraToWorld, VismapTexelEncoding::CoverageFloat));
    EXPECT_FALSE(vismapFileHoldsFrame(c, Local, 4, 4, 5, cameraToWorld));
    EXPECT_FALSE(
        vismapFileHoldsFrame(c, Local, 4, 4, 5, cameraToWorld, VismapTexelEncoding::BinaryRle));
    EXPECT_TRUE(vismapFileHoldsFrame(b, Local, 4, 4, 5, cameraToWorld));
    EXPECT_FALSE(
        vismapFileHoldsFrame(b, Local, 4, 4, 5, cameraToWorld, VismapTexelEncoding::CoverageFloat));
    // The other fields still count.
    EXPECT_FALSE(
        vismapFileHoldsFrame(c, Local, 4, 4, 6, cameraToWorld, VismapTexelEncoding::CoverageFloat));
    EXPECT_FALSE(
        vismapFileHoldsFrame(c, Local, 8, 8, 5, cameraToWorld, VismapTexelEncoding::CoverageFloat));
    // A damaged coverage file holds nothing.
    std::string bytes = encodeVismap(coverage);
    bytes[bytes.size() / 2] ^= 1;
    std::ofstream(dir.file("d.vismap"), std::ios::binary) << bytes;
    EXPECT_FALSE(vismapFileHoldsFrame(dir.file("d.vismap"), Local, 4, 4, 5, cameraToWorld,
                                      VismapTexelEncoding::CoverageFloat));
}

// One place fills a frame's header from its camera matrix: unit axes keep their bits, others
// are normalized (a LookAt camera with a Scale), the position and index are copied.
TEST(VismapFrame, HeaderFromTheCameraMatrix) {
    Mat4 c(1.0);
    c[1] = glm::dvec4(0.6, 0.8, 0.0, 0.0);
    c[2] = glm::dvec4(0.0, 0.0, 1.0000000000000002, 0.0);
    c[3] = glm::dvec4(1.5, -2.0, 3.25, 1.0);
    VismapHeader h;
    setVismapFrame(h, c, 17);
    EXPECT_EQ(h.position, glm::dvec3(1.5, -2.0, 3.25));
    EXPECT_EQ(h.up, glm::dvec3(0.6, 0.8, 0.0));
    EXPECT_EQ(h.view, glm::dvec3(0.0, 0.0, 1.0000000000000002));
    EXPECT_EQ(h.frameIndex, 17);
    c[1] = glm::dvec4(0.0, 2.0, 0.0, 0.0);
    c[2] = glm::dvec4(0.0, 0.0, -0.5, 0.0);
    setVismapFrame(h, c, 3);
    EXPECT_EQ(h.up, glm::dvec3(0.0, 1.0, 0.0));
    EXPECT_EQ(h.view, glm::dvec3(0.0, 0.0, -1.0));
}

}  // namespace
}  // namespace pbrt
