// Films "image" and "rgb" with the scene's PixelFilter: weights normalize (a constant stays
// constant), an impulse spreads as the filter, an edge blurs symmetrically, the one-pixel box is
// still the exact per-pixel average, crop windows and concurrent blocks work.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <functional>

#include "core/image/image_io.h"
#include "core/plugin/filter.h"
#include "core/plugin/loader.h"
#include "core/runtime/parallel.h"
#include "core/scene/parser.h"

namespace pbrt {
namespace {

const char* kWorld = R"(
WorldBegin
Shape "trianglemesh" "integer indices" [0 1 2] "point P" [-1 -1 5  1 -1 5  0 1 5]
WorldEnd
)";

std::string tempPath(const std::string& name) {
    return ::testing::TempDir() + "/pbrt_filter_" + std::to_string(getpid()) + "_" + name;
}

struct Setup {
    std::unique_ptr<PluginRegistry> registry = std::make_unique<PluginRegistry>();
    LoadedScene scene;
    std::vector<std::string> warnings;
    std::string path;
};

// `filter` is a PixelFilter directive (or ""), `film` the Film's extra parameters.
std::unique_ptr<Setup> load(const std::string& filter, const std::string& film,
                            const std::string& name, const std::string& sampler = "",
                            const std::string& filmName = "image") {
    auto s = std::make_unique<Setup>();
    s->path = tempPath(name + ".exr");
    Diagnostics diag([&](const std::string& w) { s->warnings.push_back(w); });
    SceneDescription d = parseSceneString(
        filter + "\nFilm \"" + filmName + "\" \"string filename\" \"" + s->path + "\" " + film +
            "\n" +
            (sampler.empty() ? "Sampler \"lowdiscrepancy\" \"integer pixelsamples\" 4\n"
                             : sampler) +
            kWorld,
        "film.pbrt", diag, ".");
    s->scene = loadScene(d, *s->registry, diag);
    return s;
}

// Renders every block of the scene's sampler with value(sample) on `threads` threads.
RGBImage renderWith(Setup& s, const std::function<glm::vec3(const CameraSample&)>& value,
                    int threads = 2) {
    setThreadCount(threads);
    std::unique_ptr<FilmFrame> frame = s.scene.film->beginFrame(FrameContext{});
    const Sampler& sampler = *s.scene.sampler;
    parallelFor(sampler.blockCount(), [&](int64_t b) {
        SampleBlock block;
        sampler.generateBlock(0, static_cast<int>(b), block);
        ValueBlock values;
        for (const CameraSample& c : block.samples) values.values.push_back(value(c));
        frame->addBlock(block, values);
    });
    setThreadCount(0);
    EXPECT_EQ(frame->write(), std::vector<std::string>{s.path});
    RGBImage image = readEXR(s.path);
    unlink(s.path.c_str());
    return image;
}

// One sample at the centre of every pixel of a w x h image, value(x, y), in one block.
RGBImage renderCentres(Setup& s, int w, int h, const std::function<glm::vec3(int, int)>& value) {
    std::unique_ptr<FilmFrame> frame = s.scene.film->beginFrame(FrameContext{});
    SampleBlock block;
    block.x0 = block.y0 = 0;
    block.x1 = w;
    block.y1 = h;
    ValueBlock values;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            CameraSample c;
            c.imageX = x + 0.5f;
            c.imageY = y + 0.5f;
            block.samples.push_back(c);
            values.values.push_back(value(x, y));
        }
    frame->addBlock(block, values);
    frame->write();
    RGBImage image = readEXR(s.path);
    unlink(s.path.c_str());
    return image;
}

const std::vector<std::string> kFilters = {
    "",
    "PixelFilter \"box\"",
    "PixelFilter \"box\" \"float xwidth\" 1 \"float ywidth\" 1",
    "PixelFilter \"triangle\"",
    "PixelFilter \"gaussian\"",
    "PixelFilter \"gaussian\" \"float xradius\" 1.5 \"float yradius\" 1.5 \"float sigma\" 0.5",
    "PixelFilter \"mitchell\"",
    "PixelFilter \"mitchell\" \"float xwidth\" 3 \"float B\" 0.5 \"float C\" 0.25",
    "PixelFilter \"sinc\"",
};

TEST(FilmFilter, ConstantImageStaysExactlyConstantUnderEveryFilter) {
    for (const std::string& filter : kFilters) {
        for (const char* crop : {"", "\"float cropwindow\" [0.2 0.7 0.1 0.9]"}) {
            auto s =
                load(filter,
                     std::string("\"integer xresolution\" 37 \"integer yresolution\" 29 ") + crop,
                     "constant");
            ASSERT_TRUE(s->warnings.empty()) << s->warnings.front();
            // A power of two times each weight is exact, so the normalized sum is exact.
            RGBImage image = renderWith(*s, [](const CameraSample&) { return glm::vec3(0.5f); });
            ASSERT_EQ(image.pixels.size(), static_cast<size_t>(image.width) * image.height);
            for (const glm::vec3& p : image.pixels) {
                ASSERT_EQ(p.x, 0.5f) << filter << " " << crop;
                ASSERT_EQ(p.z, 0.5f) << filter << " " << crop;
            }
            image = renderWith(*s, [](const CameraSample&) { return glm::vec3(0.3f, 1.7f, 0.0f); });
            for (const glm::vec3& p : image.pixels) {
                ASSERT_FLOAT_EQ(p.x, 0.3f) << filter << " " << crop;
                ASSERT_FLOAT_EQ(p.y, 1.7f) << filter << " " << crop;
                ASSERT_EQ(p.z, 0.0f) << filter << " " << crop;
            }
        }
    }
}

TEST(FilmFilter, ImpulseSpreadsAsTheFilterWeights) {
    for (const std::string& filter : kFilters) {
        if (filter.empty()) continue;
        auto s = load(filter, "\"integer xresolution\" 30 \"integer yresolution\" 24", "impulse");
        Diagnostics quiet([](const std::string&) {});
        SceneDescription d =
            parseSceneString(filter + "\nWorldBegin\nWorldEnd\n", "f.pbrt", quiet, ".");
        std::unique_ptr<PixelFilter> f = createPixelFilter(d.pixelFilter, quiet);
        const int cx = 14, cy = 11;
        RGBImage image = renderCentres(
            *s, 30, 24, [&](int x, int y) { return glm::vec3(x == cx && y == cy ? 1.0f : 0.0f); });
        // Every interior pixel gets the samples of all pixels within the radius: the sum of
        // the weights at integer offsets.
        double total = 0;
        const int rx = static_cast<int>(f->xRadius()), ry = static_cast<int>(f->yRadius());
        for (int j = -ry; j <= ry; ++j)
            for (int i = -rx; i <= rx; ++i) total += f->weight(static_cast<float>(i), j);
        for (int y = cy - ry - 1; y <= cy + ry + 1; ++y)
            for (int x = cx - rx - 1; x <= cx + rx + 1; ++x) {
                const double expected = f->weight(static_cast<float>(cx - x), cy - y) / total;
                EXPECT_NEAR(image.at(x, y).x, expected, 1e-6) << filter << " at " << x << "," << y;
            }
        EXPECT_EQ(image.at(0, 0).x, 0.0f);
    }
    // The one-pixel box keeps the impulse in its pixel.
    auto s = load("", "\"integer xresolution\" 30 \"integer yresolution\" 24", "impulse_box");
    RGBImage image = renderCentres(
        *s, 30, 24, [](int x, int y) { return glm::vec3(x == 14 && y == 11 ? 1.0f : 0.0f); });
    for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 30; ++x) EXPECT_EQ(image.at(x, y).x, x == 14 && y == 11 ? 1.0f : 0.0f);
}

TEST(FilmFilter, EdgeBlursSymmetrically) {
    for (const std::string& filter : kFilters) {
        auto s = load(filter, "\"integer xresolution\" 40 \"integer yresolution\" 20", "edge");
        RGBImage image =
            renderCentres(*s, 40, 20, [](int x, int) { return glm::vec3(x < 20 ? 1.0f : 0.0f); });
        const bool positive = filter.find("mitchell") == std::string::npos &&
                              filter.find("sinc") == std::string::npos;
        for (int k = 0; k < 8; ++k) {
            // Mirror symmetry about the edge: v(19 - k) + v(20 + k) = 1.
            EXPECT_NEAR(image.at(19 - k, 10).x + image.at(20 + k, 10).x, 1.0, 1e-6)
                << filter << " " << k;
            if (positive) {
                EXPECT_GE(image.at(19 - k, 10).x, image.at(19 - k + 1, 10).x) << filter;
                EXPECT_GE(image.at(19 - k, 10).x, 0.5f) << filter;
            }
        }
        if (filter.empty() || filter == "PixelFilter \"box\"") {  // the one-pixel box
            EXPECT_EQ(image.at(19, 10).x, 1.0f);
            EXPECT_EQ(image.at(20, 10).x, 0.0f);
        } else if (filter.find("sinc") == std::string::npos) {  // sinc is ~0 at whole pixels
            EXPECT_LT(image.at(19, 10).x, 1.0f) << filter;      // blurred
            EXPECT_GT(image.at(20, 10).x, 0.0f) << filter;
        }
    }
}

TEST(FilmFilter, OnePixelBoxIsExactlyThePerPixelAverage) {
    auto s = load("PixelFilter \"box\" \"float xwidth\" 0.5",
                  "\"integer xresolution\" 35 \"integer yresolution\" 18", "average",
                  "Sampler \"random\" \"integer pixelsamples\" 5\n");
    auto value = [](const CameraSample& c) {
        return glm::vec3(std::sin(c.imageX * 7.1f) + c.lensU, c.imageY * 0.37f, c.time);
    };
    RGBImage image = renderWith(*s, value);
    std::vector<glm::dvec3> sum(35 * 18, glm::dvec3(0.0));
    std::vector<double> count(35 * 18, 0);
    for (int b = 0; b < s->scene.sampler->blockCount(); ++b) {
        SampleBlock block;
        s->scene.sampler->generateBlock(0, b, block);
        for (const CameraSample& c : block.samples) {
            const size_t i = static_cast<size_t>(std::floor(c.imageY)) * 35 +
                             static_cast<size_t>(std::floor(c.imageX));
            sum[i] += glm::dvec3(value(c));
            count[i] += 1;
        }
    }
    for (size_t i = 0; i < sum.size(); ++i) {
        const glm::vec3 expected(sum[i] / count[i]);
        ASSERT_EQ(image.pixels[i].x, expected.x) << i;
        ASSERT_EQ(image.pixels[i].y, expected.y) << i;
        ASSERT_EQ(image.pixels[i].z, expected.z) << i;
    }
}

TEST(FilmFilter, ThreadCountChangesNothingBeyondRounding) {
    auto s = load("PixelFilter \"mitchell\"",
                  "\"integer xresolution\" 50 \"integer yresolution\" 40", "threads");
    auto value = [](const CameraSample& c) { return glm::vec3(c.imageX * 0.01f + c.lensV); };
    RGBImage one = renderWith(*s, value, 1);
    RGBImage two = renderWith(*s, value, 4);
    ASSERT_EQ(one.pixels.size(), two.pixels.size());
    for (size_t i = 0; i < one.pixels.size(); ++i)
        EXPECT_NEAR(one.pixels[i].x, two.pixels[i].x, 1e-6 * (1 + std::abs(one.pixels[i].x)));
}

TEST(FilmFilter, UnknownFilterWarnsAndTheFilmUsesTheGaussian) {
    auto s = load("PixelFilter \"lanczos\" \"float tau\" 3",
                  "\"integer xresolution\" 20 \"integer yresolution\" 20", "unknown");
    ASSERT_EQ(s->warnings.size(), 1u);
    EXPECT_NE(s->warnings[0].find("film.pbrt:1:1: warning: pixel filter 'lanczos' is not in this "
                                  "build; using 'gaussian' in its place"),
              std::string::npos)
        << s->warnings[0];
    // And a misspelt parameter of a known filter is warned about with its location.
    auto t = load("PixelFilter \"gaussian\" \"float alpah\" 3",
                  "\"integer xresolution\" 20 \"integer yresolution\" 20", "misspelt");
    ASSERT_EQ(t->warnings.size(), 1u);
    EXPECT_NE(t->warnings[0].find("film.pbrt:1:24: warning: parameter 'float alpah' is not used "
                                  "by pixel filter 'gaussian'; did you mean 'alpha'"),
              std::string::npos)
        << t->warnings[0];
}

TEST(FilmFilter, RgbFilmIsAModuleWithPbrt4Parameters) {
    auto s = load("PixelFilter \"gaussian\"",
                  "\"integer xresolution\" 24 \"integer yresolution\" 16 \"float iso\" 100 "
                  "\"float exposuretime\" 1 \"float whitebalance\" 6500 \"string sensor\" "
                  "\"cie1931\" \"bool savefp16\" \"false\" \"string colorspace\" \"srgb\" "
                  "\"float maxcomponentvalue\" 2",
                  "rgb", "", "rgb");
    EXPECT_TRUE(s->warnings.empty()) << s->warnings.front();
    EXPECT_EQ(s->scene.find(PluginCategory::Film)->name, "rgb");
    RGBImage image = renderWith(*s, [](const CameraSample&) { return glm::vec3(4, 2, 1); });
    // Scaled so that the largest component is maxcomponentvalue (pbrt-v4: hue kept).
    for (const glm::vec3& p : image.pixels) {
        ASSERT_FLOAT_EQ(p.x, 2.0f);
        ASSERT_FLOAT_EQ(p.y, 1.0f);
        ASSERT_FLOAT_EQ(p.z, 0.5f);
    }
    // pbrt-v4's default resolution, and pixelbounds.
    auto d = load("", "", "rgb_default", "", "rgb");
    EXPECT_EQ(d->scene.film->geometry().xResolution, 1280);
    EXPECT_EQ(d->scene.film->geometry().yResolution, 720);
    auto b = load("", "\"integer pixelbounds\" [10 30 5 9]", "rgb_bounds", "", "rgb");
    const ImageGeometry g = b->scene.film->geometry();
    EXPECT_EQ(g.x0, 10);
    EXPECT_EQ(g.x1, 30);
    EXPECT_EQ(g.y0, 5);
    EXPECT_EQ(g.y1, 9);
}

TEST(FilmFilter, ImageFilmStillWritesPng) {
    // A film whose file name ends in .png writes PNG bytes.
    const std::string png = tempPath("out.png");
    Diagnostics diag([](const std::string&) {});
    PluginRegistry registry;
    SceneDescription d = parseSceneString(
        "PixelFilter \"triangle\"\nFilm \"image\" \"integer xresolution\" 8 \"integer "
        "yresolution\" 8 \"string filename\" \"" +
            png + "\"\n" + kWorld,
        "png.pbrt", diag, ".");
    LoadedScene scene = loadScene(d, registry, diag);
    std::unique_ptr<FilmFrame> frame = scene.film->beginFrame(FrameContext{});
    SampleBlock block;
    scene.sampler->generateBlock(0, 0, block);
    ValueBlock values;
    values.values.assign(block.samples.size(), glm::vec3(1.0f));
    frame->addBlock(block, values);
    frame->write();
    FILE* f = fopen(png.c_str(), "rb");
    ASSERT_NE(f, nullptr);
    unsigned char magic[4] = {0, 0, 0, 0};
    EXPECT_EQ(fread(magic, 1, 4, f), 4u);
    fclose(f);
    unlink(png.c_str());
    EXPECT_EQ(magic[1], 'P');
    EXPECT_EQ(magic[2], 'N');
    EXPECT_EQ(magic[3], 'G');
}

}  // namespace
}  // namespace pbrt
