#include "core/vismap.h"

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/hemicube.h"
#include "core/rle.h"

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
    ASSERT_EQ(a.faces.size(), b.faces.size());
    for (size_t f = 0; f < a.faces.size(); ++f)
        EXPECT_TRUE(a.faces[f] == b.faces[f]) << "face " << f;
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
    // The format's contract (docs/formats.md), checked against core/hemicube.h's definition.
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

TEST(VismapAdversarialTest, CorruptionBehindAValidChecksumFailsCleanly) {
    // As if the writer were broken: each byte changed and the CRC recomputed. The reader throws
    // VismapError or returns a consistent map; it never crashes nor throws anything else.
    const std::string file = encodeVismap(sampleLocal(4));
    int decoded = 0;
    for (size_t at = 0; at + 4 < file.size(); ++at) {
        for (int x = 1; x < 256; ++x) {
            std::string bad = file;
            bad[at] = char(uint8_t(bad[at]) ^ x);
            fixCrc(bad);
            try {
                Vismap back = decodeVismap(bad, "fuzz");
                ++decoded;
                ASSERT_EQ(back.faces.size(), back.header.faceCount);
                for (const auto& face : back.faces) {
                    ASSERT_EQ(face.size(), size_t(back.header.width) * back.header.height);
                    for (uint8_t t : face) ASSERT_LE(t, 1);
                }
                EXPECT_EQ(encodeVismap(back), bad);  // what decodes re-encodes to the same bytes
            } catch (const VismapError&) {
            }
        }
    }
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
    writeU32(file, kVersionAt, 2);
    fixCrc(file);
    VismapError e = decodeError(file);
    expectContains(e, "version 2 is newer");
    EXPECT_EQ(e.offset(), kVersionAt);
    writeU32(file, kVersionAt, 0);
    fixCrc(file);
    expectContains(decodeError(file), "version 0");
    // The writer writes only the current version.
    Vismap map = sampleLocal();
    map.header.version = 2;
    EXPECT_THROW(encodeVismap(map), VismapError);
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

}  // namespace
}  // namespace pbrt
