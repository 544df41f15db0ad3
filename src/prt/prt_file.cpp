#include "prt/prt_file.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/image/image_io.h"
#include "core/vismap/vismap.h"
#include "prt/haar.h"
#include "prt/sh.h"

namespace pbrt::prt {

namespace {

void putU32(std::string& out, uint32_t v) {
    for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xFF));
}
void putF32(std::string& out, float f) {
    uint32_t v;
    std::memcpy(&v, &f, 4);
    putU32(out, v);
}
uint32_t getU32(const std::string& bytes, size_t offset) {
    uint32_t v = 0;
    for (int b = 0; b < 4; ++b)
        v |= static_cast<uint32_t>(static_cast<unsigned char>(bytes[offset + b])) << (8 * b);
    return v;
}
float getF32(const std::string& bytes, size_t offset) {
    const uint32_t v = getU32(bytes, offset);
    float f;
    std::memcpy(&f, &v, 4);
    return f;
}

uint64_t haarCoefficientCount(int resolution) {
    return 6 * static_cast<uint64_t>(resolution) * static_cast<uint64_t>(resolution);
}

[[noreturn]] void fail(const std::string& name, const std::string& reason) {
    throw std::runtime_error(name + ": " + reason);
}

}  // namespace

const char* prtBasisName(PrtTransfer::Basis basis) {
    return basis == PrtTransfer::Basis::Sh ? "sh" : "haar";
}

std::string encodePrt(const PrtTransfer& t) {
    auto bad = [](const std::string& reason) {
        throw std::invalid_argument("prt writer: " + reason);
    };
    const size_t n = t.vertices.size();
    uint32_t parameter = 0;
    if (t.basis == PrtTransfer::Basis::Sh) {
        if (t.order < 1 || t.order > kMaxShOrder)
            bad("SH order " + std::to_string(t.order) + " is outside 1.." +
                std::to_string(kMaxShOrder));
        if (t.dense.size() != n)
            bad(std::to_string(t.dense.size()) + " dense vectors for " + std::to_string(n) +
                " vertices");
        parameter = static_cast<uint32_t>(t.order);
    } else if (t.basis == PrtTransfer::Basis::Haar) {
        if (!isPowerOfTwo(t.resolution) || t.resolution > kPrtMaxHaarResolution)
            bad("Haar resolution " + std::to_string(t.resolution) +
                " is not a power of two up to " + std::to_string(kPrtMaxHaarResolution));
        if (t.sparse.size() != n)
            bad(std::to_string(t.sparse.size()) + " sparse vectors for " + std::to_string(n) +
                " vertices");
        parameter = static_cast<uint32_t>(t.resolution);
    } else {
        bad("unknown basis");
    }
    if (n > 0xFFFFFFFFu) bad("too many vertices");

    std::string out(kPrtMagic, kPrtMagic + 8);
    putU32(out, kPrtVersion);
    putU32(out, static_cast<uint32_t>(t.basis));
    putU32(out, parameter);
    putU32(out, static_cast<uint32_t>(n));
    for (size_t v = 0; v < n; ++v) {
        putU32(out, t.vertices[v]);
        if (t.basis == PrtTransfer::Basis::Sh) {
            const std::vector<float>& d = t.dense[v];
            if (d.size() != static_cast<size_t>(t.order) * t.order)
                bad("vertex " + std::to_string(t.vertices[v]) + " has " + std::to_string(d.size()) +
                    " coefficients, not " + std::to_string(t.order * t.order));
            putU32(out, static_cast<uint32_t>(d.size()));
            for (float f : d) {
                if (!std::isfinite(f))
                    bad("vertex " + std::to_string(t.vertices[v]) + ": a value is not finite");
                putF32(out, f);
            }
        } else {
            std::vector<std::pair<uint32_t, float>> s = t.sparse[v];
            std::sort(s.begin(), s.end(),
                      [](const auto& a, const auto& b) { return a.first < b.first; });
            const uint64_t limit = haarCoefficientCount(t.resolution);
            for (size_t k = 0; k < s.size(); ++k) {
                if (s[k].first >= limit)
                    bad("vertex " + std::to_string(t.vertices[v]) + ": index " +
                        std::to_string(s[k].first) +
                        " is not below 6 R^2 = " + std::to_string(limit));
                if (k > 0 && s[k].first == s[k - 1].first)
                    bad("vertex " + std::to_string(t.vertices[v]) + ": index " +
                        std::to_string(s[k].first) + " appears twice");
                if (!std::isfinite(s[k].second))
                    bad("vertex " + std::to_string(t.vertices[v]) + ": a value is not finite");
            }
            putU32(out, static_cast<uint32_t>(s.size()));
            for (const auto& [index, value] : s) {
                putU32(out, index);
                putF32(out, value);
            }
        }
    }
    putU32(out, crc32Ieee(out.data(), out.size()));
    return out;
}

PrtTransfer decodePrt(const std::string& bytes, const std::string& name) {
    const uint64_t size = bytes.size();
    if (size < kPrtHeaderBytes + 4)
        fail(name, "file is " + std::to_string(size) + " bytes, too short for a transfer file (" +
                       std::to_string(kPrtHeaderBytes + 4) + " bytes at least)");
    if (std::memcmp(bytes.data(), kPrtMagic, 8) != 0)
        fail(name, "not a transfer file (bad magic; expected \"PBRTPRT\\0\")");
    const uint32_t version = getU32(bytes, 8);
    if (version != kPrtVersion)
        fail(name, "format version " + std::to_string(version) + " is not supported (this " +
                       "reader knows version " + std::to_string(kPrtVersion) + ")");
    const uint64_t body = size - 4;
    const uint32_t stored = getU32(bytes, body), computed = crc32Ieee(bytes.data(), body);
    if (stored != computed) {
        std::ostringstream m;
        m << std::hex << "CRC mismatch (stored 0x" << stored << ", computed 0x" << computed
          << "): the file is truncated or corrupt";
        fail(name, m.str());
    }
    PrtTransfer t;
    const uint32_t basis = getU32(bytes, 12), parameter = getU32(bytes, 16);
    if (basis == 0) {
        t.basis = PrtTransfer::Basis::Sh;
        if (parameter < 1 || parameter > static_cast<uint32_t>(kMaxShOrder))
            fail(name, "SH order " + std::to_string(parameter) + " is outside 1.." +
                           std::to_string(kMaxShOrder));
        t.order = static_cast<int>(parameter);
    } else if (basis == 1) {
        t.basis = PrtTransfer::Basis::Haar;
        if (!isPowerOfTwo(parameter) || parameter > static_cast<uint32_t>(kPrtMaxHaarResolution))
            fail(name, "Haar resolution " + std::to_string(parameter) +
                           " is not a power of two up to " + std::to_string(kPrtMaxHaarResolution));
        t.resolution = static_cast<int>(parameter);
    } else {
        fail(name, "unknown basis " + std::to_string(basis) + " (0 = sh, 1 = haar)");
    }
    const uint64_t count = getU32(bytes, 20);
    uint64_t offset = kPrtHeaderBytes;
    // Every record takes 8 bytes at least (its vertex index and value count).
    if (count * 8 > body - offset)
        fail(name, "vertex count " + std::to_string(count) + " needs " + std::to_string(count * 8) +
                       " bytes at least, but only " + std::to_string(body - offset) + " remain");
    t.vertices.reserve(count);
    if (t.basis == PrtTransfer::Basis::Sh)
        t.dense.reserve(count);
    else
        t.sparse.reserve(count);
    const uint64_t shCount = static_cast<uint64_t>(t.order) * t.order;
    const uint64_t haarLimit = haarCoefficientCount(t.resolution);
    for (uint64_t v = 0; v < count; ++v) {
        if (body - offset < 8)
            fail(name, "byte " + std::to_string(offset) + ": record " + std::to_string(v) +
                           " is cut off");
        const uint32_t vertex = getU32(bytes, offset);
        const uint64_t values = getU32(bytes, offset + 4);
        const std::string where = "byte " + std::to_string(offset) + ": vertex " +
                                  std::to_string(vertex) + " (record " + std::to_string(v) + ")";
        offset += 8;
        const uint64_t valueBytes = t.basis == PrtTransfer::Basis::Sh ? 4 : 8;
        if (t.basis == PrtTransfer::Basis::Sh && values != shCount)
            fail(name, where + ": " + std::to_string(values) +
                           " coefficients, not order^2 = " + std::to_string(shCount));
        if (t.basis == PrtTransfer::Basis::Haar && values > haarLimit)
            fail(name, where + ": " + std::to_string(values) +
                           " coefficients, more than 6 R^2 = " + std::to_string(haarLimit));
        if (values * valueBytes > body - offset)
            fail(name, where + ": " + std::to_string(values) + " values need " +
                           std::to_string(values * valueBytes) + " bytes, but only " +
                           std::to_string(body - offset) + " remain");
        t.vertices.push_back(vertex);
        if (t.basis == PrtTransfer::Basis::Sh) {
            std::vector<float> d(values);
            for (uint64_t k = 0; k < values; ++k) {
                d[k] = getF32(bytes, offset + 4 * k);
                if (!std::isfinite(d[k]))
                    fail(name, where + ": coefficient " + std::to_string(k) + " is not finite");
            }
            offset += 4 * values;
            t.dense.push_back(std::move(d));
        } else {
            std::vector<std::pair<uint32_t, float>> s(values);
            for (uint64_t k = 0; k < values; ++k) {
                const uint32_t index = getU32(bytes, offset + 8 * k);
                const float value = getF32(bytes, offset + 8 * k + 4);
                if (index >= haarLimit)
                    fail(name, where + ": index " + std::to_string(index) +
                                   " is not below 6 R^2 = " + std::to_string(haarLimit));
                if (k > 0 && index <= s[k - 1].first)
                    fail(name, where + ": index " + std::to_string(index) + " does not increase");
                if (!std::isfinite(value))
                    fail(name, where + ": the value of index " + std::to_string(index) +
                                   " is not finite");
                s[k] = {index, value};
            }
            offset += 8 * values;
            t.sparse.push_back(std::move(s));
        }
    }
    if (offset != body)
        fail(name, std::to_string(body - offset) + " bytes after the last record (byte " +
                       std::to_string(offset) + ")");
    return t;
}

void writePrtFile(const std::string& path, const PrtTransfer& transfer) {
    writeFileAtomically(path, encodePrt(transfer));
}

PrtTransfer readPrtFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, std::string("cannot open: ") + std::strerror(errno));
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) fail(path, "read error");
    return decodePrt(buffer.str(), path);
}

}  // namespace pbrt::prt
