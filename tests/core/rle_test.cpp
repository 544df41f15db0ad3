#include "core/vismap/rle.h"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace pbrt {
namespace {

using Bytes = std::vector<uint8_t>;

Bytes decode(const Bytes& stream, size_t count) {
    Bytes out(count, 0xAA);
    rleDecode(stream.data(), stream.size(), count, out.data());
    return out;
}

// Runs rleDecode expecting an RleError; returns it (what(), offset) for inspection.
RleError decodeError(const Bytes& stream, size_t count) {
    Bytes out(count, 0xAA);
    try {
        rleDecode(stream.data(), stream.size(), count, out.data());
    } catch (const RleError& e) {
        EXPECT_THROW(rleValidate(stream.data(), stream.size(), count), RleError);
        return e;
    }
    ADD_FAILURE() << "no RleError for a stream of " << stream.size() << " bytes, count " << count;
    return RleError(0, "none");
}

void expectRoundTrip(const Bytes& bits) {
    Bytes stream = rleEncode(bits.data(), bits.size());
    ASSERT_NO_THROW(rleValidate(stream.data(), stream.size(), bits.size()));
    EXPECT_EQ(decode(stream, bits.size()), bits);
}

Bytes randomBits(std::mt19937& rng, size_t count, double density) {
    std::bernoulli_distribution one(density);
    Bytes bits(count);
    for (auto& b : bits) b = one(rng) ? 1 : 0;
    return bits;
}

TEST(RleTest, KnownEncodings) {
    EXPECT_EQ(rleEncode(nullptr, 0), Bytes{});
    Bytes a{1, 1, 0, 0, 0, 1};
    EXPECT_EQ(rleEncode(a.data(), a.size()), (Bytes{2, 3, 1}));
    Bytes b{0, 1};  // starts with an empty run of 1s
    EXPECT_EQ(rleEncode(b.data(), b.size()), (Bytes{0, 1, 1}));
    Bytes zeros(5, 0), ones(5, 1);
    EXPECT_EQ(rleEncode(zeros.data(), zeros.size()), (Bytes{0, 5}));
    EXPECT_EQ(rleEncode(ones.data(), ones.size()), (Bytes{5}));
    Bytes single0{0}, single1{1};
    EXPECT_EQ(rleEncode(single0.data(), 1), (Bytes{0, 1}));
    EXPECT_EQ(rleEncode(single1.data(), 1), (Bytes{1}));
}

TEST(RleTest, EmptySequenceIsTheEmptyStream) {
    EXPECT_NO_THROW(rleDecode(nullptr, 0, 0, nullptr));
    Bytes garbage{0};
    EXPECT_THROW(rleDecode(garbage.data(), garbage.size(), 0, nullptr), RleError);
}

TEST(RleTest, NonzeroBytesEncodeAsOne) {
    Bytes bits{7, 255, 0, 1, 2};
    EXPECT_EQ(decode(rleEncode(bits.data(), bits.size()), bits.size()), (Bytes{1, 1, 0, 1, 1}));
}

TEST(RleTest, AllZeroAllOneSingleTexelRoundTrip) {
    for (size_t n : {1u, 2u, 127u, 128u, 129u, 1000u, 16384u, 100000u}) {
        expectRoundTrip(Bytes(n, 0));
        expectRoundTrip(Bytes(n, 1));
    }
    expectRoundTrip(Bytes{0});
    expectRoundTrip(Bytes{1});
}

TEST(RleTest, AlternatingIsTheWorstCaseAtOneBytePerTexel) {
    for (size_t n : {1u, 2u, 3u, 64u, 1001u, 4096u}) {
        Bytes startOne(n), startZero(n);
        for (size_t i = 0; i < n; ++i) {
            startOne[i] = (i % 2 == 0) ? 1 : 0;
            startZero[i] = (i % 2 == 0) ? 0 : 1;
        }
        EXPECT_EQ(rleEncode(startOne.data(), n).size(), n);
        EXPECT_EQ(rleEncode(startZero.data(), n).size(), n + 1);  // plus the empty first run
        expectRoundTrip(startOne);
        expectRoundTrip(startZero);
    }
}

TEST(RleTest, RandomSequencesOfManySizesAndDensitiesRoundTrip) {
    std::mt19937 rng(12345);
    for (size_t n : {1u, 2u, 3u, 7u, 8u, 31u, 100u, 1023u, 4096u, 65537u}) {
        for (double density : {0.0, 0.001, 0.05, 0.3, 0.5, 0.7, 0.95, 0.999, 1.0}) {
            SCOPED_TRACE("n=" + std::to_string(n) + " density=" + std::to_string(density));
            expectRoundTrip(randomBits(rng, n, density));
        }
    }
}

TEST(RleTest, LongRunsUseMultiByteVarints) {
    // Runs longer than 2^21 take 4 varint bytes; 2^14 .. 2^21 - 1 take 3.
    const size_t longOnes = (size_t(1) << 21) + 5, longZeros = (size_t(1) << 22) + 3;
    Bytes bits;
    bits.insert(bits.end(), longOnes, 1);
    bits.insert(bits.end(), 3, 0);
    bits.insert(bits.end(), 20000, 1);
    bits.insert(bits.end(), longZeros, 0);
    bits.insert(bits.end(), 1, 1);
    Bytes stream = rleEncode(bits.data(), bits.size());
    EXPECT_EQ(stream.size(), 4u + 1u + 3u + 4u + 1u);
    EXPECT_EQ(decode(stream, bits.size()), bits);
}

TEST(RleTest, VarintBoundaries) {
    const std::vector<std::pair<uint32_t, size_t>> cases = {{0, 1},
                                                            {1, 1},
                                                            {127, 1},
                                                            {128, 2},
                                                            {16383, 2},
                                                            {16384, 3},
                                                            {(1u << 21) - 1, 3},
                                                            {1u << 21, 4},
                                                            {(1u << 28) - 1, 4},
                                                            {1u << 28, 5},
                                                            {0xFFFFFFFFu, 5}};
    for (const auto& [value, length] : cases) {
        Bytes out;
        rleWriteVarint(value, out);
        EXPECT_EQ(out.size(), length) << value;
        size_t pos = 0;
        EXPECT_EQ(rleReadVarint(out.data(), out.size(), pos), value);
        EXPECT_EQ(pos, out.size());
    }
    Bytes out;
    rleWriteVarint(300, out);
    EXPECT_EQ(out, (Bytes{0xAC, 0x02}));  // little-endian groups: 300 = 0b10'0101100
}

TEST(RleTest, EncodeRefusesMoreTexelsThanRunLengthsCanCount) {
    if (sizeof(size_t) <= 4) GTEST_SKIP();
    uint8_t bit = 1;
    EXPECT_THROW(rleEncode(&bit, kRleMaxCount + 1), std::length_error);
}

TEST(RleDecodeTest, TruncatedStreamIsRejected) {
    RleError e = decodeError({2, 3}, 6);  // 5 of 6 texels
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    EXPECT_EQ(e.offset(), 2u);
    // Truncated inside a varint.
    RleError v = decodeError({0x81}, 200);
    EXPECT_NE(std::string(v.what()).find("truncated"), std::string::npos) << v.what();
    decodeError({}, 1);
}

TEST(RleDecodeTest, EveryProperPrefixOfAStreamIsRejected) {
    std::mt19937 rng(7);
    Bytes bits = randomBits(rng, 5000, 0.02);  // long runs: multi-byte varints
    bits.insert(bits.end(), 20000, 0);
    Bytes stream = rleEncode(bits.data(), bits.size());
    for (size_t n = 0; n < stream.size(); ++n) {
        Bytes prefix(stream.begin(), stream.begin() + static_cast<std::ptrdiff_t>(n));
        decodeError(prefix, bits.size());
    }
}

TEST(RleDecodeTest, RunOverflowingTheCountIsRejected) {
    RleError e = decodeError({2, 5}, 6);
    EXPECT_NE(std::string(e.what()).find("overflows"), std::string::npos) << e.what();
    EXPECT_EQ(e.offset(), 1u);
    decodeError({7}, 6);
    decodeError({0xFF, 0xFF, 0xFF, 0xFF, 0x0F}, 1000);  // 2^32 - 1 texels
}

TEST(RleDecodeTest, TrailingGarbageIsRejected) {
    RleError e = decodeError({2, 3, 1, 0}, 6);
    EXPECT_NE(std::string(e.what()).find("after the last run"), std::string::npos) << e.what();
    EXPECT_EQ(e.offset(), 3u);
    decodeError({2, 3, 1, 9}, 6);
}

TEST(RleDecodeTest, OverLongAndOversizedVarintsAreRejected) {
    RleError sixBytes = decodeError({0x80, 0x80, 0x80, 0x80, 0x80, 0x01}, 10);
    EXPECT_NE(std::string(sixBytes.what()).find("over-long"), std::string::npos) << sixBytes.what();
    EXPECT_EQ(sixBytes.offset(), 0u);
    RleError big = decodeError({0xFF, 0xFF, 0xFF, 0xFF, 0x1F}, 10);  // 2^35 - 1
    EXPECT_NE(std::string(big.what()).find("32 bits"), std::string::npos) << big.what();
    RleError nonMinimal = decodeError({0x85, 0x00}, 5);  // 5 spelled with a redundant byte
    EXPECT_NE(std::string(nonMinimal.what()).find("non-minimal"), std::string::npos)
        << nonMinimal.what();
    decodeError({0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x01}, 10);
}

TEST(RleDecodeTest, ZeroLengthRunsAfterTheFirstAreRejected) {
    EXPECT_EQ(decode({0, 3}, 3), (Bytes{0, 0, 0}));  // the first run may be empty
    RleError e = decodeError({2, 0, 3}, 5);
    EXPECT_NE(std::string(e.what()).find("zero-length"), std::string::npos) << e.what();
    EXPECT_EQ(e.offset(), 1u);
    decodeError({0, 0, 3}, 3);
    decodeError({0, 3, 0}, 3);  // a zero run after the count is reached is trailing garbage
}

TEST(RleDecodeTest, RandomBytesDecodeCanonicallyOrFailCleanly) {
    // Any stream that decodes is the unique encoding of what it decodes to.
    std::mt19937 rng(99);
    std::uniform_int_distribution<int> byte(0, 255), length(0, 12), count(0, 300);
    std::uniform_int_distribution<int> small(0, 5);
    int decoded = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        Bytes stream(static_cast<size_t>(length(rng)));
        // Mostly small bytes so that some streams are valid.
        for (auto& b : stream) b = static_cast<uint8_t>(trial % 3 == 0 ? byte(rng) : small(rng));
        size_t n = static_cast<size_t>(trial % 2 == 0 ? count(rng) : small(rng) * 3);
        Bytes out(n);
        try {
            rleDecode(stream.data(), stream.size(), n, out.data());
        } catch (const RleError&) {
            continue;
        }
        ++decoded;
        for (uint8_t t : out) ASSERT_LE(t, 1);
        ASSERT_EQ(rleEncode(out.data(), out.size()), stream);
    }
    EXPECT_GT(decoded, 100);
}

TEST(RleDecodeTest, MessageCarriesTheOffset) {
    RleError e = decodeError({1, 1, 1, 0}, 3);
    EXPECT_EQ(std::string(e.what()).rfind("byte 3: ", 0), 0u) << e.what();
}

}  // namespace
}  // namespace pbrt
