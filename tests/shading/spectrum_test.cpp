// Spectra reduced to RGB: band averages, sampled spectra, blackbodies, XYZ, named spectra,
// spectrum files, and the errors of spectrumParameter. Exact up to float rounding except
// where a tolerance is stated.
#include "shading/spectrum.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "shading_test_util.h"

namespace pbrt {
namespace {

using test::numberParam;

TEST(Spectrum, BandAverageOfConstantAndRamp) {
    EXPECT_DOUBLE_EQ(bandAverage({400, 700}, {2, 2}, 450, 550), 2.0);
    EXPECT_DOUBLE_EQ(bandAverage({400, 500, 600, 700}, {2, 2, 2, 2}, 410, 690), 2.0);
    // value = (lambda - 400) / 100: the average over a band is its midpoint's value.
    EXPECT_NEAR(bandAverage({400, 700}, {0, 3}, 500, 600), 1.5, 1e-12);
    EXPECT_NEAR(bandAverage({400, 450, 520, 700}, {0, 0.5, 1.2, 3}, 430, 610), 1.2, 1e-12);
    // A triangle: exact for piecewise-linear data.
    EXPECT_NEAR(bandAverage({400, 450, 500}, {0, 1, 0}, 400, 500), 0.5, 1e-12);
    // Outside the samples the end values continue.
    EXPECT_NEAR(bandAverage({500, 600}, {1, 3}, 400, 500), 1.0, 1e-12);
    EXPECT_NEAR(bandAverage({500, 600}, {1, 3}, 550, 650), 2.75, 1e-12);
    EXPECT_DOUBLE_EQ(bandAverage({550}, {4}, 400, 500), 4.0);
    EXPECT_DOUBLE_EQ(bandAverage({}, {}, 400, 500), 0.0);
}

TEST(Spectrum, SampledToRGBBands) {
    // Blue 400-500, green 500-600, red 600-700.
    const RGB c = sampledSpectrumToRGB({400, 500, 600, 700}, {1, 1, 0, 0});
    EXPECT_NEAR(c.b, 1.0f, 1e-6f);
    EXPECT_NEAR(c.g, 0.5f, 1e-6f);
    EXPECT_NEAR(c.r, 0.0f, 1e-6f);
    const RGB flat = sampledSpectrumToRGB({300, 800}, {0.7, 0.7});
    EXPECT_NEAR(flat.r, 0.7f, 1e-6f);
    EXPECT_NEAR(flat.g, 0.7f, 1e-6f);
    EXPECT_NEAR(flat.b, 0.7f, 1e-6f);
}

TEST(Spectrum, Parameters) {
    const std::string dir = ::testing::TempDir();
    EXPECT_EQ(spectrumParameter(numberParam(ParamType::RGB, "Kd", {0.1, 0.2, 0.3}), dir),
              RGB(0.1f, 0.2f, 0.3f));
    // Sampled pairs.
    const RGB sampled = spectrumParameter(
        numberParam(ParamType::Spectrum, "Kd", {400, 1, 500, 1, 600, 0, 700, 0}), dir);
    EXPECT_NEAR(sampled.b, 1.0f, 1e-6f);
    EXPECT_NEAR(sampled.g, 0.5f, 1e-6f);
    EXPECT_NEAR(sampled.r, 0.0f, 1e-6f);
    // D65 white in XYZ is (about) RGB white: the Rec. 709 matrix, 1% tolerance.
    const RGB white = spectrumParameter(numberParam(ParamType::XYZ, "L", {0.9505, 1, 1.089}), dir);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(white[c], 1.0f, 1e-2f) << c;
    const RGB y = spectrumParameter(numberParam(ParamType::XYZ, "L", {0, 1, 0}), dir);
    EXPECT_NEAR(luminance(y), 1.0f, 1e-3f);  // Y is luminance
}

TEST(Spectrum, Blackbody) {
    const std::string dir;
    // pbrt-v4 (one value): normalized to luminance 1; hotter is bluer.
    for (double kelvin : {2000.0, 3000.0, 5500.0, 6500.0, 10000.0}) {
        const RGB c = spectrumParameter(numberParam(ParamType::Blackbody, "L", {kelvin}), dir);
        EXPECT_NEAR(luminance(c), 1.0f, 1e-5f) << kelvin;
        EXPECT_GT(c.b, 0.0f) << kelvin;
    }
    const RGB warm = spectrumParameter(numberParam(ParamType::Blackbody, "L", {3000}), dir);
    EXPECT_LT(warm.b, warm.g);
    EXPECT_LT(warm.g, warm.r);
    const RGB hot = spectrumParameter(numberParam(ParamType::Blackbody, "L", {15000}), dir);
    EXPECT_LT(hot.r, hot.g);
    EXPECT_LT(hot.g, hot.b);
    // pbrt-v2/v3 (temperature, scale): divided by the spectral peak, so no band average
    // exceeds the scale, and the band holding the peak (red at 3000 K: 966 nm is past it, so
    // the red band, nearest the peak, is largest) comes close.
    const RGB peak = spectrumParameter(numberParam(ParamType::Blackbody, "L", {3000, 1}), dir);
    EXPECT_LE(maxComponent(peak), 1.0f);
    EXPECT_GT(peak.r, 0.5f);
    EXPECT_NEAR(peak.g / peak.r, warm.g / warm.r, 1e-5f);  // the same colour, scaled
    const RGB scaled = spectrumParameter(numberParam(ParamType::Blackbody, "L", {3000, 2.5}), dir);
    EXPECT_NEAR(scaled.r, 2.5f * peak.r, 1e-5f);
    EXPECT_NEAR(scaled.g, 2.5f * peak.g, 1e-5f);
    // At 5000 K the peak (580 nm) lies in the green band: that band's average is near 1.
    const RGB mid = spectrumParameter(numberParam(ParamType::Blackbody, "L", {5000, 1}), dir);
    EXPECT_GT(mid.g, 0.95f);
    EXPECT_LE(mid.g, 1.0f);
}

TEST(Spectrum, AFloatIsGrey) {
    // pbrt-v4 writes light scales as floats; a float where a spectrum goes is grey.
    const RGB c = spectrumParameter(numberParam(ParamType::Float, "scale", {2.5}), "");
    EXPECT_EQ(c, RGB(2.5f));
}

TEST(Spectrum, NamedAndFiles) {
    ASSERT_TRUE(namedSpectrum("metal-Cu-eta"));
    EXPECT_FALSE(namedSpectrum("metal-Xx-eta"));
    Param named = test::stringParam("eta", "metal-Au-k", ParamType::Spectrum);
    EXPECT_EQ(spectrumParameter(named, ""), *namedSpectrum("metal-Au-k"));
    EXPECT_TRUE(named.used);
    EXPECT_NEAR(namedSpectrum("glass-BK7")->g, 1.5168f, 1e-6f);

    const std::filesystem::path dir = ::testing::TempDir();
    {
        std::ofstream out(dir / "spectrum_test.spd");
        out << "# a pbrt-v2 .spd file\n400 1\n500 1 # inline comment\n600 0.5\n700 0.5\n";
    }
    const RGB c = spectrumParameter(
        test::stringParam("Kd", "spectrum_test.spd", ParamType::Spectrum), dir.string());
    EXPECT_NEAR(c.b, 1.0f, 1e-6f);
    EXPECT_NEAR(c.g, 0.75f, 1e-6f);
    EXPECT_NEAR(c.r, 0.5f, 1e-6f);
    {
        std::ofstream out(dir / "spectrum_test_bad.spd");
        out << "500 1\n400 1\n";
    }
    EXPECT_THROW(
        spectrumParameter(test::stringParam("Kd", "spectrum_test_bad.spd", ParamType::Spectrum),
                          dir.string()),
        SceneError);
    EXPECT_THROW(
        spectrumParameter(test::stringParam("Kd", "no_such.spd", ParamType::Spectrum), dir),
        SceneError);
}

TEST(Spectrum, ErrorsAtTheParameter) {
    const SourceFile* file = SourceRegistry::instance().add("spectrum_test.pbrt", "line\n");
    auto located = [&](Param p) {
        p.location = {file, 1, 7};
        return p;
    };
    const std::vector<Param> bad = {
        located(numberParam(ParamType::RGB, "Kd", {1, 2})),
        located(numberParam(ParamType::RGB, "Kd", {1, 2, 3, 4})),
        located(numberParam(ParamType::XYZ, "Kd", {1, 2, 3, 4})),
        located(numberParam(ParamType::Blackbody, "L", {})),
        located(numberParam(ParamType::Blackbody, "L", {-300})),
        located(numberParam(ParamType::Blackbody, "L", {3000, 1, 2})),
        located(numberParam(ParamType::Spectrum, "Kd", {400})),
        located(numberParam(ParamType::Spectrum, "Kd", {400, 1, 500})),
        located(numberParam(ParamType::Spectrum, "Kd", {500, 1, 400, 1})),
        located(numberParam(ParamType::RGB, "Kd", {1, INFINITY, 0})),
        located(numberParam(ParamType::Float, "Kd", {1, 2})),
        located(test::stringParam("Kd", "red")),
    };
    for (const Param& p : bad) {
        try {
            spectrumParameter(p, "");
            ADD_FAILURE() << p.declaration() << " with " << p.numbers.size() << " numbers";
        } catch (const SceneError& e) {
            EXPECT_EQ(e.location().line, 1) << p.declaration();
            EXPECT_EQ(e.location().column, 7) << p.declaration();
            EXPECT_NE(e.message().find(p.name), std::string::npos) << e.message();
        }
    }
}

TEST(Spectrum, Helpers) {
    EXPECT_NEAR(luminance(RGB(1.0f)), 1.0f, 1e-6f);
    EXPECT_FLOAT_EQ(maxComponent(RGB(0.1f, 0.7f, 0.3f)), 0.7f);
    EXPECT_TRUE(isBlack(RGB(0.0f)));
    EXPECT_FALSE(isBlack(RGB(0, 0, 1e-9f)));
}

}  // namespace
}  // namespace pbrt
