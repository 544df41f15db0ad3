// libFuzzer target: the vismap file decoder (inspectVismap, decodeVismap; core/vismap/vismap.h) and
// the run-length decoder under it (rleValidate, rleDecode; core/vismap/rle.h).
//
// An input is one of
//   - a vismap file ("\x89VISMAP\n..."): decoded as it is, and then again with its declared size
//     and CRC-32 patched to match (so that mutations get past the checksum to the header and
//     face checks). Every decoded file must re-encode to exactly its own bytes (the format is
//     canonical), and inspectVismap must accept exactly the files whose structure
//     decodeVismap accepts;
//   - 'R', a little-endian u32 texel count (capped) and a run-length stream: rleValidate and
//     rleDecode must agree, decode only 0/1 texels, and the stream must be the canonical
//     encoding of what it decodes to (rleEncode gives it back byte for byte).
// The only failures allowed are VismapError and RleError; a crash, a sanitizer report, any
// other exception, a broken property (abort), a hang or runaway memory is a bug.
//
// PBRT_FUZZ_WRITE_SEEDS=DIR build-fuzz/bin/fuzz_vismap_decoder writes a seed corpus to DIR (valid
// files of every frame type, from the encoder) and exits; scripts/fuzz.sh does this.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "core/vismap/rle.h"
#include "core/vismap/vismap.h"

namespace {

constexpr uint8_t kMagic[8] = {0x89, 'V', 'I', 'S', 'M', 'A', 'P', '\n'};
constexpr size_t kOffFileSize = 16;
// Larger files are inspected and validated but not decoded into texels (keeps runs fast).
constexpr uint64_t kMaxDecodedTexels = uint64_t(1) << 24;
constexpr uint32_t kMaxRleCount = 1u << 20;

[[noreturn]] void broken(const char* what) {
    std::fprintf(stderr, "fuzz_vismap_decoder: property violated: %s\n", what);
    std::abort();
}

void decodeFile(const std::string& bytes) {
    bool inspected = false;
    pbrt::VismapFileInfo info;
    try {
        info = pbrt::inspectVismap(bytes, "fuzz.vismap");
        inspected = true;
    } catch (const pbrt::VismapError&) {
    }
    if (!inspected) {
        // decodeVismap checks the same structure first: it must refuse too.
        try {
            (void)pbrt::decodeVismap(bytes, "fuzz.vismap");
        } catch (const pbrt::VismapError&) {
            return;
        }
        broken("decodeVismap accepted a file inspectVismap rejects");
    }
    if (info.fileBytes != bytes.size() || info.faceOffsets.size() != info.header.faceCount ||
        info.faceBytes.size() != info.header.faceCount)
        broken("inspectVismap's face table does not match its header");
    const uint64_t texels = uint64_t(info.header.width) * info.header.height;
    if (texels * info.header.faceCount > kMaxDecodedTexels) {
        // Binary streams only: coverage streams are validated by decoding them.
        if (info.header.texelEncoding != pbrt::VismapTexelEncoding::BinaryRle) return;
        for (size_t f = 0; f < info.faceOffsets.size(); ++f) {
            try {
                pbrt::rleValidate(
                    reinterpret_cast<const uint8_t*>(bytes.data()) + info.faceOffsets[f],
                    info.faceBytes[f], texels);
            } catch (const pbrt::RleError&) {
                return;
            }
        }
        return;
    }
    pbrt::Vismap map;
    try {
        map = pbrt::decodeVismap(bytes, "fuzz.vismap");
    } catch (const pbrt::VismapError&) {
        return;
    }
    if (map.faces.size() != map.header.faceCount) broken("face count");
    for (const std::vector<uint8_t>& face : map.faces) {
        if (face.size() != texels) broken("face size");
        for (uint8_t t : face)
            if (t > 1) broken("a decoded texel is neither 0 nor 1");
    }
    const bool coverage = map.header.texelEncoding == pbrt::VismapTexelEncoding::CoverageFloat;
    if (coverage != !map.coverage.empty()) broken("coverage arrays without a coverage encoding");
    for (size_t f = 0; f < map.coverage.size(); ++f) {
        if (map.coverage[f].size() != texels) broken("coverage face size");
        for (size_t t = 0; t < texels; ++t) {
            const float c = map.coverage[f][t];
            if (!(c >= 0 && c <= 1)) broken("a decoded coverage is outside [0, 1]");
            if (map.faces[f][t] != (c >= 0.5f ? 1 : 0)) broken("the binary view disagrees");
        }
    }
    std::string again;
    try {
        again = pbrt::encodeVismap(map);
    } catch (const pbrt::VismapError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        broken("a decoded map does not encode");
    }
    if (again != bytes) broken("a decoded file does not re-encode to its own bytes");
}

// The same bytes with the declared size and the CRC-32 made to match.
std::string withValidFraming(std::string bytes) {
    if (bytes.size() < kOffFileSize + 8 + 4) return bytes;
    const uint64_t size = bytes.size();
    for (int i = 0; i < 8; ++i)
        bytes[kOffFileSize + i] = static_cast<char>((size >> (8 * i)) & 0xFF);
    const size_t crcAt = bytes.size() - 4;
    const uint32_t crc = pbrt::crc32Ieee(bytes.data(), crcAt);
    for (int i = 0; i < 4; ++i) bytes[crcAt + i] = static_cast<char>((crc >> (8 * i)) & 0xFF);
    return bytes;
}

void decodeRle(const uint8_t* data, size_t size) {
    if (size < 5) return;
    uint32_t count = 0;
    std::memcpy(&count, data + 1, 4);  // little-endian hosts only; fine for a fuzzer
    count %= kMaxRleCount + 1;
    const uint8_t* stream = data + 5;
    const size_t streamSize = size - 5;
    bool valid = true;
    try {
        pbrt::rleValidate(stream, streamSize, count);
    } catch (const pbrt::RleError& e) {
        if (e.offset() > streamSize) broken("RleError offset past the stream");
        valid = false;
    }
    std::vector<uint8_t> out(count, 0xAA);
    try {
        pbrt::rleDecode(stream, streamSize, count, out.data());
        if (!valid) broken("rleDecode accepted a stream rleValidate rejects");
    } catch (const pbrt::RleError&) {
        if (valid) broken("rleDecode rejected a stream rleValidate accepts");
        return;
    }
    for (uint8_t t : out)
        if (t > 1) broken("a decoded texel is neither 0 nor 1");
    const std::vector<uint8_t> again = pbrt::rleEncode(out.data(), out.size());
    if (again.size() != streamSize || !std::equal(again.begin(), again.end(), stream))
        broken("a valid run-length stream is not the canonical encoding of its texels");
}

void writeSeed(const std::string& dir, const std::string& name, const std::string& bytes) {
    std::ofstream out(dir + "/" + name, std::ios::binary);
    out << bytes;
    if (!out) {
        std::fprintf(stderr, "fuzz_vismap_decoder: cannot write %s/%s\n", dir.c_str(),
                     name.c_str());
        std::exit(1);
    }
}

// Valid files of each frame type, with varied texels, sizes and header fields.
void writeSeeds(const std::string& dir) {
    using pbrt::VismapFrameType;
    int n = 0;
    auto emit = [&](pbrt::Vismap map) {
        writeSeed(dir, "seed-" + std::to_string(n++) + ".vismap", pbrt::encodeVismap(map));
    };
    struct Kind {
        VismapFrameType type;
        uint32_t w, h;
    };
    const Kind kinds[] = {{VismapFrameType::Image, 1, 1},   {VismapFrameType::Image, 7, 3},
                          {VismapFrameType::Image, 64, 32}, {VismapFrameType::Local, 2, 2},
                          {VismapFrameType::Local, 8, 8},   {VismapFrameType::Local, 32, 32},
                          {VismapFrameType::Global, 1, 1},  {VismapFrameType::Global, 4, 4},
                          {VismapFrameType::Global, 16, 16}};
    uint32_t state = 12345;
    auto rnd = [&] { return state = state * 1664525u + 1013904223u; };
    for (const Kind& k : kinds) {
        for (int pattern = 0; pattern < 3; ++pattern) {
            pbrt::Vismap map = pbrt::makeVismap(k.type, k.w, k.h, pattern == 1 ? 1 : 0);
            if (pattern == 2)
                for (auto& face : map.faces)
                    for (size_t i = 0; i < face.size(); ++i) face[i] = (rnd() >> 7) & 1;
            pbrt::vismapClearBelowHorizon(map);
            map.header.frameIndex = pattern * 17 - 3;
            map.header.flags = pattern == 2 ? 0xABCD0000u : 0;
            map.header.position = {0.5 * pattern, -1.0, 2.0};
            emit(map);
        }
    }
    // Coverage maps (texel encoding 2): fractional texels, runs of equal values, exact fields.
    for (const Kind& k : kinds) {
        for (int pattern = 0; pattern < 2; ++pattern) {
            pbrt::Vismap map =
                pbrt::makeCoverageVismap(k.type, k.w, k.h, pattern == 0 ? 1.0f : 0.0f);
            if (pattern == 1)
                for (auto& face : map.coverage)
                    for (size_t i = 0; i < face.size(); ++i)
                        face[i] = (rnd() >> 9) % 3 == 0 ? float(rnd() >> 8) / float(1 << 24)
                                                        : float((rnd() >> 7) & 1);
            pbrt::vismapClearBelowHorizon(map);
            pbrt::vismapUpdateBinaryView(map);
            map.header.frameIndex = 40 + pattern;
            map.header.exactVisible = pattern == 1 ? 0.375 : map.header.exactVisible;
            map.header.exactCosineWeighted = pattern == 1 ? 0.5 : map.header.exactCosineWeighted;
            emit(map);
        }
    }
    // Run-length streams for the 'R' inputs.
    const uint8_t texels[] = {1, 1, 0, 0, 0, 1, 0, 1, 1, 1};
    for (size_t count : {size_t(0), size_t(1), size_t(5), sizeof texels}) {
        std::string bytes = "R";
        const uint32_t c = static_cast<uint32_t>(count);
        bytes.append(reinterpret_cast<const char*>(&c), 4);
        const std::vector<uint8_t> stream = pbrt::rleEncode(texels, count);
        bytes.append(stream.begin(), stream.end());
        writeSeed(dir, "seed-rle-" + std::to_string(count), bytes);
    }
    std::string longRun = "R";
    const uint32_t c = 300;
    longRun.append(reinterpret_cast<const char*>(&c), 4);
    longRun += "\x80\x01\xac\x01";  // 128 ones, 172 zeros
    writeSeed(dir, "seed-rle-long", longRun);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    if (const char* dir = std::getenv("PBRT_FUZZ_WRITE_SEEDS")) {
        writeSeeds(dir);
        std::exit(0);
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size > 0 && data[0] == 'R') {
        decodeRle(data, size);
        return 0;
    }
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    decodeFile(bytes);
    if (size >= sizeof kMagic && std::memcmp(data, kMagic, sizeof kMagic) == 0) {
        const std::string framed = withValidFraming(bytes);
        if (framed != bytes) decodeFile(framed);
    }
    return 0;
}
