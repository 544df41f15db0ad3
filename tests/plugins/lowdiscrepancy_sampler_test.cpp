// The low-discrepancy sampler modules (lowdiscrepancy, halton, sobol, zsobol), loaded through
// the registry, and the block bookkeeping of random and stratified.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "core/plugin/loader.h"
#include "core/plugin/sampling.h"
#include "core/scene/parser.h"

namespace pbrt {
namespace {

const char* kWorld = R"(
WorldBegin
Shape "trianglemesh" "integer indices" [0 1 2] "point P" [-1 -1 5  1 -1 5  0 1 5]
WorldEnd
)";

struct Loaded {
    std::unique_ptr<PluginRegistry> registry = std::make_unique<PluginRegistry>();
    LoadedScene scene;
    std::vector<std::string> warnings;
};

// A 40 x 24 film (tiles of 16: the last column and row are partial) and the given sampler.
std::unique_ptr<Loaded> load(const std::string& sampler, const std::string& film = "") {
    auto l = std::make_unique<Loaded>();
    Diagnostics diag([&](const std::string& w) { l->warnings.push_back(w); });
    SceneDescription d = parseSceneString(
        (film.empty() ? "Film \"image\" \"integer xresolution\" 40 \"integer yresolution\" 24\n"
                      : film) +
            sampler + kWorld,
        "sampler.pbrt", diag, ".");
    l->scene = loadScene(d, *l->registry, diag);
    return l;
}

std::string netProblem(std::vector<std::pair<float, float>> points) {
    int m = 0;
    while ((1u << m) < points.size()) ++m;
    for (int a = 0; a <= m; ++a) {
        std::vector<int> cells(points.size(), 0);
        for (const auto& [x, y] : points)
            ++cells[static_cast<size_t>(std::floor(y * static_cast<float>(1 << (m - a)))) *
                        (1u << a) +
                    static_cast<size_t>(std::floor(x * static_cast<float>(1 << a)))];
        for (int c : cells)
            if (c != 1) return "2^" + std::to_string(a) + " x 2^" + std::to_string(m - a);
    }
    return "";
}

struct PixelSamples {
    std::vector<uint32_t> indices;
    std::vector<std::pair<float, float>> offsets;  // position within the pixel
};

// All samples of frame `frame`, by pixel, checking the block invariants on the way.
std::map<std::pair<int, int>, PixelSamples> samplesByPixel(const Sampler& sampler, int frame,
                                                           int expectPerPixel,
                                                           SampleSequence sequence) {
    std::map<std::pair<int, int>, PixelSamples> pixels;
    std::set<std::pair<int, int>> covered;
    for (int b = 0; b < sampler.blockCount(); ++b) {
        SampleBlock block;
        sampler.generateBlock(frame, b, block);
        EXPECT_EQ(block.index, b);
        EXPECT_EQ(block.samplesPerPixel, expectPerPixel);
        EXPECT_EQ(block.sequence, sequence);
        EXPECT_LE(block.x1 - block.x0, 16);
        EXPECT_LE(block.y1 - block.y0, 16);
        EXPECT_EQ(
            block.samples.size(),
            static_cast<size_t>((block.x1 - block.x0) * (block.y1 - block.y0) * expectPerPixel));
        for (int y = block.y0; y < block.y1; ++y)
            for (int x = block.x0; x < block.x1; ++x)
                EXPECT_TRUE(covered.insert({x, y}).second) << "pixel in two blocks";
        for (const CameraSample& s : block.samples) {
            const int x = static_cast<int>(std::floor(s.imageX));
            const int y = static_cast<int>(std::floor(s.imageY));
            EXPECT_GE(x, block.x0);
            EXPECT_LT(x, block.x1);
            EXPECT_GE(y, block.y0);
            EXPECT_LT(y, block.y1);
            EXPECT_GE(s.lensU, 0.0f);
            EXPECT_LT(s.lensU, 1.0f);
            EXPECT_GE(s.time, 0.0f);
            EXPECT_LE(s.time, 1.0f);
            PixelSamples& p = pixels[{x, y}];
            p.indices.push_back(s.pixelSample);
            p.offsets.emplace_back(s.imageX - x, s.imageY - y);
        }
    }
    EXPECT_EQ(covered.size(), 40u * 24u);
    return pixels;
}

TEST(LowDiscrepancySampler, EveryNameIsAModuleWithItsDefaultCount) {
    for (const auto& [name, count] : std::vector<std::pair<std::string, int>>{
             {"lowdiscrepancy", 4}, {"halton", 16}, {"sobol", 16}, {"zsobol", 16}}) {
        auto l = load("Sampler \"" + name + "\"\n");
        EXPECT_EQ(l->scene.find(PluginCategory::Sampler)->name, name);
        EXPECT_EQ(l->scene.find(PluginCategory::Sampler)->module->info->name, name);
        EXPECT_EQ(l->scene.sampler->samplesPerFrame(), 40 * 24 * count) << name;
        for (const std::string& w : l->warnings)
            EXPECT_EQ(w.find("is not in this build"), std::string::npos) << w;
    }
}

TEST(LowDiscrepancySampler, PbrtNamesWithoutAModuleUseIt) {
    for (std::string name : {"bestcandidate", "paddedsobol", "pmj02bn", "maxmindist"}) {
        auto l = load("Sampler \"" + name + "\"\n");
        EXPECT_EQ(l->scene.find(PluginCategory::Sampler)->name, "lowdiscrepancy") << name;
    }
    for (std::string name : {"independent", "adaptive"}) {
        auto l = load("Sampler \"" + name + "\"\n");
        EXPECT_EQ(l->scene.find(PluginCategory::Sampler)->name, "random") << name;
    }
}

TEST(LowDiscrepancySampler, BlocksCoverTheFilmWithNetsInEveryPixel) {
    for (std::string name : {"lowdiscrepancy", "sobol"}) {
        auto l = load("Sampler \"" + name + "\" \"integer pixelsamples\" 16\n");
        const Sampler& sampler = *l->scene.sampler;
        auto pixels = samplesByPixel(sampler, 3, 16, SampleSequence::LowDiscrepancy);
        ASSERT_EQ(pixels.size(), 40u * 24u);
        std::set<std::vector<std::pair<float, float>>> distinct;
        for (auto& [pixel, p] : pixels) {
            std::set<uint32_t> indices(p.indices.begin(), p.indices.end());
            EXPECT_EQ(indices.size(), 16u);
            EXPECT_EQ(*indices.rbegin(), 15u);
            EXPECT_EQ(netProblem(p.offsets), "")
                << name << " pixel " << pixel.first << "," << pixel.second;
            distinct.insert(p.offsets);
        }
        EXPECT_EQ(distinct.size(), pixels.size()) << "pixels share a point set";
    }
}

TEST(LowDiscrepancySampler, SamplesAreTheCoreSequenceThatSampleStreamContinues) {
    auto l = load("Sampler \"halton\" \"integer pixelsamples\" 8 \"integer seed\" 5\n");
    SampleBlock block;
    l->scene.sampler->generateBlock(2, 1, block);
    EXPECT_EQ(block.seed, 5u);
    for (const CameraSample& s : block.samples) {
        const int x = static_cast<int>(std::floor(s.imageX));
        const int y = static_cast<int>(std::floor(s.imageY));
        const uint64_t h = pixelSequenceHash(x, y, 2, -1, 5);
        EXPECT_EQ(s.imageX, positionInPixel(x, lowDiscrepancySample(s.pixelSample, 8, 0, h)));
        EXPECT_EQ(s.imageY, positionInPixel(y, lowDiscrepancySample(s.pixelSample, 8, 1, h)));
        EXPECT_EQ(s.lensU, lowDiscrepancySample(s.pixelSample, 8, 2, h));
        EXPECT_EQ(s.lensV, lowDiscrepancySample(s.pixelSample, 8, 3, h));
        EXPECT_EQ(s.time, lowDiscrepancySample(s.pixelSample, 8, 4, h));
        SampleStream stream(block, s, 2);
        EXPECT_EQ(stream.get1D(), lowDiscrepancySample(s.pixelSample, 8, 5, h));
    }
}

TEST(LowDiscrepancySampler, DeterministicForFrameAndBlock) {
    auto l = load("Sampler \"zsobol\" \"integer pixelsamples\" 4\n");
    const Sampler& sampler = *l->scene.sampler;
    auto same = [](const SampleBlock& a, const SampleBlock& b) {
        if (a.samples.size() != b.samples.size()) return false;
        for (size_t i = 0; i < a.samples.size(); ++i)
            if (a.samples[i].imageX != b.samples[i].imageX ||
                a.samples[i].imageY != b.samples[i].imageY ||
                a.samples[i].lensU != b.samples[i].lensU || a.samples[i].time != b.samples[i].time)
                return false;
        return true;
    };
    SampleBlock a, b, other, otherFrame;
    sampler.generateBlock(1, 2, a);
    sampler.generateBlock(0, 0, other);
    sampler.generateBlock(1, 2, b);  // after another block: the same values
    sampler.generateBlock(2, 2, otherFrame);
    EXPECT_TRUE(same(a, b));
    EXPECT_FALSE(same(a, otherFrame));
    // Another seed, another pattern.
    auto seeded = load("Sampler \"zsobol\" \"integer pixelsamples\" 4 \"integer seed\" 1\n");
    SampleBlock c;
    seeded->scene.sampler->generateBlock(1, 2, c);
    EXPECT_FALSE(same(a, c));
}

TEST(LowDiscrepancySampler, CountsRoundUpToAPowerOfTwoWithOneWarning) {
    auto l = load("Sampler \"lowdiscrepancy\" \"integer pixelsamples\" 5\n");
    EXPECT_EQ(l->scene.sampler->samplesPerFrame(), 40 * 24 * 8);
    int rounding = 0;
    for (const std::string& w : l->warnings)
        if (w.find("sampler 'lowdiscrepancy' rounds 'integer pixelsamples' 5 up to 8") !=
            std::string::npos)
            ++rounding;
    EXPECT_EQ(rounding, 1);
    auto exact = load("Sampler \"halton\" \"integer pixelsamples\" 32\n");
    for (const std::string& w : exact->warnings) EXPECT_EQ(w.find("rounds"), std::string::npos);
    auto one = load("Sampler \"sobol\" \"integer pixelsamples\" 1\n");
    EXPECT_EQ(one->scene.sampler->samplesPerFrame(), 40 * 24);
    for (const char* bad : {"0", "1048577", "-3"}) {
        PluginRegistry registry;
        Diagnostics diag([](const std::string&) {});
        SceneDescription d = parseSceneString(
            std::string("Sampler \"sobol\" \"integer pixelsamples\" ") + bad + kWorld, "bad.pbrt",
            diag, ".");
        try {
            loadScene(d, registry, diag);
            ADD_FAILURE() << bad;
        } catch (const SceneError& e) {
            EXPECT_NE(std::string(e.what()).find("must be between 1 and 1048576"),
                      std::string::npos);
        }
    }
}

TEST(LowDiscrepancySampler, Pbrt3And4ParametersAreAcceptedWithoutWarnings) {
    auto l = load(
        "Sampler \"halton\" \"integer pixelsamples\" 4 \"string randomization\" \"owen\" "
        "\"integer dimensions\" 8 \"integer seed\" 2\n");
    for (const std::string& w : l->warnings) EXPECT_EQ(w.find("not used"), std::string::npos) << w;
    auto centred = load(
        "Sampler \"halton\" \"integer pixelsamples\" 4 \"bool samplepixelcenter\" "
        "\"true\"\n");
    SampleBlock block;
    centred->scene.sampler->generateBlock(0, 0, block);
    for (const CameraSample& s : block.samples) {
        EXPECT_EQ(s.imageX - std::floor(s.imageX), 0.5f);
        EXPECT_EQ(s.imageY - std::floor(s.imageY), 0.5f);
    }
}

TEST(LowDiscrepancySampler, RandomAndStratifiedNumberTheirSamples) {
    auto random = load("Sampler \"random\" \"integer pixelsamples\" 3\n");
    for (auto& [pixel, p] :
         samplesByPixel(*random->scene.sampler, 0, 3, SampleSequence::Independent)) {
        EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2}));
    }
    auto stratified =
        load("Sampler \"stratified\" \"integer xsamples\" 3 \"integer ysamples\" 2\n");
    for (auto& [pixel, p] :
         samplesByPixel(*stratified->scene.sampler, 0, 6, SampleSequence::Independent)) {
        EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
    }
}

}  // namespace
}  // namespace pbrt
