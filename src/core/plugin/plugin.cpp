#include "core/plugin/plugin.h"

#include "core/image/image_io.h"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace pbrt {

Plugin::~Plugin() = default;
FilmFrame::~FilmFrame() = default;

bool Film::frameFileComplete(const std::string& path, const FrameContext&) const {
    std::error_code error;
    return std::filesystem::is_regular_file(path, error);
}

void FilmFrame::addBeam(const BeamSample&) {
    throw std::logic_error(
        "this film takes no beam samples (it does not provide 'beam-samples'); the loader "
        "should not have paired it with a whole-face integrator");
}

const char* categoryName(PluginCategory category) {
    switch (category) {
        case PluginCategory::Sampler:
            return "sampler";
        case PluginCategory::Camera:
            return "camera";
        case PluginCategory::Integrator:
            return "integrator";
        case PluginCategory::Film:
            return "film";
        case PluginCategory::Renderer:
            return "renderer";
        case PluginCategory::Accelerator:
            return "accelerator";
    }
    return "?";
}

const char* categoryNoun(PluginCategory category) {
    return category == PluginCategory::Integrator ? "surface integrator" : categoryName(category);
}

std::string categoryNounWithArticle(PluginCategory category) {
    const std::string noun = categoryNoun(category);
    const bool vowel = std::string("aeiou").find(noun[0]) != std::string::npos;
    return (vowel ? "an " : "a ") + noun;
}

const char* categoryDirective(PluginCategory category) {
    switch (category) {
        case PluginCategory::Sampler:
            return "Sampler";
        case PluginCategory::Camera:
            return "Camera";
        case PluginCategory::Integrator:
            return "SurfaceIntegrator";
        case PluginCategory::Film:
            return "Film";
        case PluginCategory::Renderer:
            return "Renderer";
        case PluginCategory::Accelerator:
            return "Accelerator";
    }
    return "?";
}

std::optional<PluginCategory> parseCategory(std::string_view name) {
    for (PluginCategory c : kAllCategories)
        if (name == categoryName(c)) return c;
    return std::nullopt;
}

const ParamSpec* PluginInfo::findParam(std::string_view paramName) const {
    for (const ParamSpec& p : params)
        if (p.name == paramName) return &p;
    return nullptr;
}

const char* PluginInfo::nounText() const {
    return noun.empty() ? categoryNoun(category) : noun.c_str();
}

bool PluginInfo::providesCapability(Capability capability) const {
    for (Capability c : provides)
        if (c == capability) return true;
    return false;
}

PluginParams::PluginParams(const ParamSet& set, const PluginInfo& info,
                           const SourceLocation& directive)
    : set_(set), info_(info), directive_(directive) {}

const ParamSpec& PluginParams::spec(std::string_view name) const {
    const ParamSpec* s = info_.findParam(name);
    if (!s)
        throw std::logic_error("plugin '" + info_.name + "' reads parameter '" + std::string(name) +
                               "' that its table does not declare");
    return *s;
}

namespace {
std::vector<double> parseNumbers(const std::string& text) {
    std::vector<double> out;
    std::istringstream in(text);
    double v;
    while (in >> v) out.push_back(v);
    return out;
}
}  // namespace

int PluginParams::getInt(std::string_view name) const {
    const ParamSpec& s = spec(name);
    std::vector<double> d = parseNumbers(s.defaultValue);
    return set_.getInt(name, d.empty() ? 0 : static_cast<int>(d[0]));
}

double PluginParams::getFloat(std::string_view name) const {
    const ParamSpec& s = spec(name);
    std::vector<double> d = parseNumbers(s.defaultValue);
    return set_.getFloat(name, d.empty() ? 0.0 : d[0]);
}

bool PluginParams::getBool(std::string_view name) const {
    const ParamSpec& s = spec(name);
    return set_.getBool(name, s.defaultValue == "true");
}

std::string PluginParams::getString(std::string_view name) const {
    return set_.getString(name, spec(name).defaultValue);
}

std::string PluginParams::getOutputPath(std::string_view name) const {
    std::string path = getString(name);
    const std::string declaration = "'string " + std::string(name) + "'";
    if (path.empty()) fail(name, declaration + " must not be empty");
    const std::string problem = outputPathProblem(path);
    if (!problem.empty()) fail(name, "cannot write '" + path + "': " + problem);
    return path;
}

std::string PluginParams::getVismapOutputPath(std::string_view name) const {
    // A bundle (a name ending in .vismaps) is a directory of chunk files: one that exists is
    // written into, if it can be.
    std::string written = getString(name);
    std::error_code error;
    if (isBundlePath(written) && std::filesystem::exists(written, error)) {
        if (!std::filesystem::is_directory(written, error))
            fail(name, "cannot write the bundle '" + written +
                           "': it exists and is not a directory (a bundle is a directory of "
                           "chunk files)");
        if (access(written.c_str(), W_OK | X_OK) != 0)
            fail(name, "cannot write the bundle '" + written + "': " + std::strerror(errno));
        return written;
    }
    std::string path = getOutputPath(name);
    const std::string problem = vismapExtensionProblem(path);
    if (!problem.empty()) fail(name, "cannot write '" + path + "': " + problem);
    return path;
}

std::vector<int> PluginParams::getInts(std::string_view name) const {
    const ParamSpec& s = spec(name);
    if (set_.has(name)) return set_.getInts(name);
    std::vector<int> out;
    for (double v : parseNumbers(s.defaultValue)) out.push_back(static_cast<int>(v));
    return out;
}

std::vector<double> PluginParams::getFloats(std::string_view name) const {
    const ParamSpec& s = spec(name);
    if (set_.has(name)) return set_.getFloats(name);
    return parseNumbers(s.defaultValue);
}

namespace {
std::vector<glm::dvec3> triples(const std::vector<double>& v) {
    std::vector<glm::dvec3> out;
    for (size_t i = 0; i + 2 < v.size(); i += 3) out.emplace_back(v[i], v[i + 1], v[i + 2]);
    return out;
}
}  // namespace

std::vector<glm::dvec3> PluginParams::getPoint3s(std::string_view name) const {
    const ParamSpec& s = spec(name);
    if (set_.has(name)) return set_.getPoint3s(name);
    return triples(parseNumbers(s.defaultValue));
}

std::vector<glm::dvec3> PluginParams::getVector3s(std::string_view name) const {
    const ParamSpec& s = spec(name);
    if (set_.has(name)) return set_.getVector3s(name);
    return triples(parseNumbers(s.defaultValue));
}

bool PluginParams::has(std::string_view name) const {
    spec(name);
    return set_.has(name);
}

SourceLocation PluginParams::locationOf(std::string_view name) const {
    if (const Param* p = set_.find(name)) return p->location;
    return directive_;
}

void PluginParams::fail(std::string_view name, const std::string& message) const {
    throwSceneError(locationOf(name), message);
}

}  // namespace pbrt
