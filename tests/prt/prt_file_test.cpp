// The .prt transfer file: round trips of both bases, and every kind of damage is a
// std::runtime_error naming the file.
#include "prt/prt_file.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "core/vismap/vismap.h"

namespace pbrt::prt {
namespace {

PrtTransfer shExample() {
    PrtTransfer t;
    t.basis = PrtTransfer::Basis::Sh;
    t.order = 3;
    t.vertices = {4, 0, 17};
    for (int v = 0; v < 3; ++v) {
        std::vector<float> d(9);
        for (int k = 0; k < 9; ++k) d[k] = 0.1f * k - v + 1e-7f * k * v;
        t.dense.push_back(d);
    }
    return t;
}

PrtTransfer haarExample() {
    PrtTransfer t;
    t.basis = PrtTransfer::Basis::Haar;
    t.resolution = 4;
    t.vertices = {2, 9};
    t.sparse = {{{0, 0.5f}, {7, -1.25f}, {95, 3e-8f}}, {}};
    return t;
}

std::string tempPath(const std::string& name) {
    const std::string dir = std::filesystem::temp_directory_path().string() + "/prt_file_test_" +
                            std::to_string(::getpid());
    std::filesystem::create_directories(dir);
    return dir + "/" + name;
}

void writeBytes(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void putU32(std::string& bytes, size_t offset, uint32_t v) {
    for (int b = 0; b < 4; ++b) bytes[offset + b] = static_cast<char>((v >> (8 * b)) & 0xFF);
}

// Recomputes the trailing CRC, so that a damaged field is reached by the reader.
void fixCrc(std::string& bytes) {
    putU32(bytes, bytes.size() - 4, crc32Ieee(bytes.data(), bytes.size() - 4));
}

// readPrtFile on these bytes throws a runtime_error naming the file and containing `what`.
void expectRejected(const std::string& bytes, const std::string& what, const std::string& name) {
    const std::string path = tempPath(name + ".prt");
    writeBytes(path, bytes);
    try {
        readPrtFile(path);
        ADD_FAILURE() << name << ": accepted";
    } catch (const std::runtime_error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(path), std::string::npos) << name << ": " << message;
        EXPECT_NE(message.find(what), std::string::npos) << name << ": " << message;
    }
}

TEST(PrtFileTest, RoundTripSh) {
    const PrtTransfer t = shExample();
    const std::string path = tempPath("sh.prt");
    writePrtFile(path, t);
    const PrtTransfer back = readPrtFile(path);
    EXPECT_EQ(back.basis, PrtTransfer::Basis::Sh);
    EXPECT_EQ(back.order, 3);
    EXPECT_EQ(back.vertices, t.vertices);
    EXPECT_EQ(back.dense, t.dense);  // float32 bit for bit
    EXPECT_TRUE(back.sparse.empty());
    // 24 header + 3 * (8 + 36) + 4 CRC.
    EXPECT_EQ(std::filesystem::file_size(path), 24u + 3 * 44 + 4);
}

TEST(PrtFileTest, RoundTripHaarSortsPairs) {
    PrtTransfer t = haarExample();
    std::swap(t.sparse[0][0], t.sparse[0][2]);  // unsorted input is sorted on writing
    const std::string path = tempPath("haar.prt");
    writePrtFile(path, t);
    const PrtTransfer back = readPrtFile(path);
    EXPECT_EQ(back.basis, PrtTransfer::Basis::Haar);
    EXPECT_EQ(back.resolution, 4);
    EXPECT_EQ(back.vertices, t.vertices);
    EXPECT_EQ(back.sparse, haarExample().sparse);
    EXPECT_TRUE(back.dense.empty());
    EXPECT_EQ(std::filesystem::file_size(path), 24u + (8 + 24) + 8 + 4);
}

TEST(PrtFileTest, WriterRejectsInconsistentInput) {
    PrtTransfer t = shExample();
    t.dense[1].pop_back();
    EXPECT_THROW(encodePrt(t), std::invalid_argument);
    t = shExample();
    t.order = 13;
    EXPECT_THROW(encodePrt(t), std::invalid_argument);
    t = shExample();
    t.vertices.push_back(3);
    EXPECT_THROW(encodePrt(t), std::invalid_argument);
    t = shExample();
    t.dense[0][0] = NAN;
    EXPECT_THROW(encodePrt(t), std::invalid_argument);
    PrtTransfer h = haarExample();
    h.sparse[0].push_back({96, 1.0f});  // 6 R^2 = 96
    EXPECT_THROW(encodePrt(h), std::invalid_argument);
    h = haarExample();
    h.sparse[0].push_back({7, 1.0f});
    EXPECT_THROW(encodePrt(h), std::invalid_argument);
    h = haarExample();
    h.resolution = 6;
    EXPECT_THROW(encodePrt(h), std::invalid_argument);
}

TEST(PrtFileTest, DamageIsAnErrorNamingTheFile) {
    const std::string sh = encodePrt(shExample());
    const std::string haar = encodePrt(haarExample());

    // Truncated anywhere: too short, or the CRC no longer matches.
    for (size_t size : {size_t(0), size_t(7), size_t(27), sh.size() / 2, sh.size() - 1}) {
        const std::string what = size < 28 ? "too short" : "CRC";
        expectRejected(sh.substr(0, size), what, "truncated" + std::to_string(size));
    }
    std::string bytes = sh;
    bytes[2] = 'X';
    expectRejected(bytes, "magic", "magic");
    bytes = sh;
    putU32(bytes, 8, 2);
    expectRejected(bytes, "version 2", "version");
    bytes = sh;
    bytes[40] ^= 0x10;
    expectRejected(bytes, "CRC", "crc");
    bytes = sh;
    bytes[bytes.size() - 1] ^= 0x01;
    expectRejected(bytes, "CRC", "crc_field");

    bytes = sh;
    putU32(bytes, 12, 7);
    fixCrc(bytes);
    expectRejected(bytes, "basis 7", "basis");
    bytes = sh;
    putU32(bytes, 16, 0);
    fixCrc(bytes);
    expectRejected(bytes, "order 0", "order");
    bytes = haar;
    putU32(bytes, 16, 12);
    fixCrc(bytes);
    expectRejected(bytes, "resolution 12", "resolution");

    // Counts larger than the file, caught before allocating.
    bytes = sh;
    putU32(bytes, 20, 0xFFFFFFFFu);
    fixCrc(bytes);
    expectRejected(bytes, "vertex count 4294967295", "vertex_count");
    bytes = sh;
    putU32(bytes, 20, 4);
    fixCrc(bytes);
    expectRejected(bytes, "cut off", "vertex_count_plus_one");
    bytes = sh;
    putU32(bytes, 28, 10);  // the first record's coefficient count
    fixCrc(bytes);
    expectRejected(bytes, "not order^2", "sh_count");
    bytes = haar;
    putU32(bytes, 28, 96);  // <= 6 R^2 but far more than the bytes left
    fixCrc(bytes);
    expectRejected(bytes, "remain", "haar_count");
    bytes = haar;
    putU32(bytes, 28, 0xFFFFFFF0u);
    fixCrc(bytes);
    expectRejected(bytes, "more than 6 R^2", "haar_count_huge");

    // Values: Haar index out of range or not increasing, a non-finite value.
    bytes = haar;
    putU32(bytes, 32 + 8, 96);  // the second pair's index
    fixCrc(bytes);
    expectRejected(bytes, "index 96", "haar_index");
    bytes = haar;
    putU32(bytes, 32 + 8, 0);
    fixCrc(bytes);
    expectRejected(bytes, "does not increase", "haar_order");
    bytes = sh;
    putU32(bytes, 32, 0x7FC00000u);  // NaN
    fixCrc(bytes);
    expectRejected(bytes, "not finite", "nan");

    // Bytes after the last record.
    bytes = sh;
    bytes.insert(bytes.size() - 4, "abcd");
    fixCrc(bytes);
    expectRejected(bytes, "after the last record", "trailing");

    // A missing file.
    try {
        readPrtFile(tempPath("does_not_exist.prt"));
        ADD_FAILURE() << "missing file accepted";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("does_not_exist.prt"), std::string::npos);
    }
}

// Every single-byte corruption and every truncation of a small file is rejected, never a crash.
TEST(PrtFileTest, EveryByteFlipAndTruncationIsRejected) {
    for (const std::string& good : {encodePrt(shExample()), encodePrt(haarExample())}) {
        for (size_t k = 0; k < good.size(); ++k) {
            std::string bytes = good;
            bytes[k] ^= 0x5A;
            EXPECT_THROW(decodePrt(bytes, "flip"), std::runtime_error) << k;
            EXPECT_THROW(decodePrt(good.substr(0, k), "cut"), std::runtime_error) << k;
        }
    }
}

}  // namespace
}  // namespace pbrt::prt
