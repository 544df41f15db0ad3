#include "core/vismap/vismap_source.h"

#include <cctype>
#include <filesystem>

#include "core/image/image_io.h"

namespace pbrt {

namespace fs = std::filesystem;

std::string VismapRef::bytes() const {
    if (bundle) return bundle->frameBytes(frame);
    return readVismapBytes(file);
}

Vismap VismapRef::read() const {
    return decodeVismap(bytes(), name);
}

bool isBundle(const std::string& path) {
    std::error_code error;
    if (fs::is_regular_file(path, error))
        return parseBundleChunkName(fs::path(path).filename().string()).has_value();
    if (!fs::is_directory(path, error)) return false;
    if (isBundlePath(path)) return true;
    for (const fs::directory_entry& e : fs::directory_iterator(path, error))
        if (parseBundleChunkName(e.path().filename().string())) return true;
    return false;
}

namespace {

// "BUNDLE:N" -> (BUNDLE, N) when BUNDLE is a bundle and N a frame index.
std::optional<std::pair<std::string, int64_t>> bundleFrameSpec(const std::string& path) {
    const size_t colon = path.rfind(':');
    if (colon == std::string::npos || colon + 1 == path.size()) return std::nullopt;
    for (size_t k = colon + 1; k < path.size(); ++k)
        if (!std::isdigit(static_cast<unsigned char>(path[k]))) return std::nullopt;
    const std::string bundle = path.substr(0, colon);
    if (!isBundle(bundle)) return std::nullopt;
    return std::make_pair(bundle, static_cast<int64_t>(std::stoll(path.substr(colon + 1))));
}

VismapRef bundleRef(const std::shared_ptr<const BundleReader>& reader, int64_t index) {
    VismapRef r;
    r.name = reader->frameName(index);
    r.frame = index;
    r.bundle = reader;
    return r;
}

}  // namespace

std::vector<VismapRef> vismapRefs(const std::string& path) {
    std::error_code error;
    if (!fs::exists(path, error)) {
        if (auto spec = bundleFrameSpec(path)) {
            auto reader = std::make_shared<const BundleReader>(spec->first);
            if (!reader->has(spec->second))
                throw VismapError(spec->first, VismapError::kNoOffset,
                                  "the bundle holds no frame " + std::to_string(spec->second));
            return {bundleRef(reader, spec->second)};
        }
    }
    if (isBundle(path)) {
        auto reader = std::make_shared<const BundleReader>(path);
        std::vector<VismapRef> refs;
        for (int64_t index : reader->frames()) refs.push_back(bundleRef(reader, index));
        return refs;
    }
    VismapRef r;
    r.name = r.file = path;
    return {r};
}

VismapSequence::VismapSequence(const std::string& base) : base_(base) {
    if (isBundle(base)) bundle_ = std::make_shared<const BundleReader>(base);
}

std::optional<VismapRef> VismapSequence::frame(int64_t index) const {
    if (bundle_) {
        if (!bundle_->has(index)) return std::nullopt;
        return bundleRef(bundle_, index);
    }
    VismapRef r;
    r.name = r.file = insertFileSuffix(base_, "." + std::to_string(index));
    std::error_code error;
    if (!fs::is_regular_file(r.file, error)) return std::nullopt;
    return r;
}

}  // namespace pbrt
