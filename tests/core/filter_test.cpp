// Pixel filters (core/plugin/filter.h): weights at known points, radii in both spellings, parameter
// checks through the tables, unknown names.
#include <gtest/gtest.h>

#include <cmath>

#include "core/plugin/filter.h"
#include "core/scene/parser.h"

namespace pbrt {
namespace {

struct Made {
    std::unique_ptr<PixelFilter> filter;
    std::vector<std::string> warnings;
};

// The filter of a scene whose only directive of note is `directive` (e.g. PixelFilter "box").
Made make(const std::string& directive) {
    Made m;
    Diagnostics diag([&](const std::string& w) { m.warnings.push_back(w); });
    SceneDescription d =
        parseSceneString(directive + "\nWorldBegin\nWorldEnd\n", "filter.pbrt", diag, ".");
    m.filter = createPixelFilter(d.pixelFilter, diag);
    return m;
}

std::string errorOf(const std::string& directive) {
    try {
        make(directive);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

bool contains(const std::vector<std::string>& all, const std::string& part) {
    for (const std::string& s : all)
        if (s.find(part) != std::string::npos) return true;
    return false;
}

// Midpoint rule over [-xr, xr] x [-yr, yr].
double integral(const PixelFilter& f, int steps = 400) {
    const double hx = 2.0 * f.xRadius() / steps, hy = 2.0 * f.yRadius() / steps;
    double sum = 0;
    for (int j = 0; j < steps; ++j)
        for (int i = 0; i < steps; ++i)
            sum += f.weight(static_cast<float>(-f.xRadius() + (i + 0.5) * hx),
                            static_cast<float>(-f.yRadius() + (j + 0.5) * hy));
    return sum * hx * hy;
}

TEST(PixelFilter, DefaultIsTheOnePixelBox) {
    Made m = make("");
    EXPECT_EQ(m.filter->name(), "box");
    EXPECT_TRUE(m.filter->isPixelBox());
    EXPECT_EQ(m.filter->xRadius(), 0.5f);
    EXPECT_TRUE(m.warnings.empty());
    EXPECT_TRUE(make("PixelFilter \"box\"").filter->isPixelBox());
    EXPECT_FALSE(make("PixelFilter \"box\" \"float xwidth\" 1").filter->isPixelBox());
}

TEST(PixelFilter, BoxWeights) {
    Made m = make("PixelFilter \"box\" \"float xwidth\" 1 \"float ywidth\" 0.75");
    EXPECT_EQ(m.filter->weight(0, 0), 1.0f);
    EXPECT_EQ(m.filter->weight(-1, 0.75f), 1.0f);  // the radius is included
    EXPECT_EQ(m.filter->weight(1.01f, 0), 0.0f);
    EXPECT_EQ(m.filter->weight(0, -0.8f), 0.0f);
}

TEST(PixelFilter, TriangleWeights) {
    Made m = make("PixelFilter \"triangle\"");  // radius 2
    EXPECT_FLOAT_EQ(m.filter->weight(0, 0), 4.0f);
    EXPECT_FLOAT_EQ(m.filter->weight(1, 0), 2.0f);
    EXPECT_FLOAT_EQ(m.filter->weight(-1, 1.5f), 0.5f);
    EXPECT_EQ(m.filter->weight(2, 0), 0.0f);
    EXPECT_EQ(m.filter->weight(0, 2.5f), 0.0f);
}

TEST(PixelFilter, GaussianWeightsFallToZeroAtTheRadius) {
    Made m = make("PixelFilter \"gaussian\"");  // alpha 2, radius 2
    const float edge = std::exp(-2.0f * 4.0f);
    EXPECT_FLOAT_EQ(m.filter->weight(0, 0), (1 - edge) * (1 - edge));
    EXPECT_FLOAT_EQ(m.filter->weightX(1), std::exp(-2.0f) - edge);
    EXPECT_FLOAT_EQ(m.filter->weight(0.5f, -1),
                    (std::exp(-0.5f) - edge) * (std::exp(-2.0f) - edge));
    EXPECT_NEAR(m.filter->weightX(2), 0.0f, 1e-7);
    EXPECT_NEAR(m.filter->weightX(1.9999f), 0.0f, 1e-5);
    EXPECT_EQ(m.filter->weightX(2.01f), 0.0f);
    // Decreasing towards the radius, symmetric.
    for (float d = 0.1f; d < 2; d += 0.1f) {
        EXPECT_LT(m.filter->weightX(d), m.filter->weightX(d - 0.1f));
        EXPECT_EQ(m.filter->weightX(d), m.filter->weightX(-d));
    }
    // A wider alpha-1 gaussian.
    Made wide = make("PixelFilter \"gaussian\" \"float alpha\" 1 \"float xwidth\" 3");
    EXPECT_FLOAT_EQ(wide.filter->weightX(1), std::exp(-1.0f) - std::exp(-9.0f));
}

TEST(PixelFilter, MitchellMatchesTheCubicAndIntegratesToOne) {
    Made m = make("PixelFilter \"mitchell\"");  // B = C = 1/3, radius 2
    // The cubic at t = 2d/width = d: k(0) = (6 - 2B)/6 = 8/9, k(1) = (6 - 2B ...)= 1/18,
    // k(2) = 0.
    EXPECT_NEAR(m.filter->weightX(0), 8.0 / 9.0, 1e-6);
    EXPECT_NEAR(m.filter->weightX(1), 1.0 / 18.0, 1e-6);
    EXPECT_NEAR(m.filter->weightX(-1), 1.0 / 18.0, 1e-6);
    EXPECT_NEAR(m.filter->weightX(2), 0.0, 1e-6);
    EXPECT_LT(m.filter->weightX(1.5f), 0.0f);  // the negative lobe
    EXPECT_NEAR(m.filter->weight(0, 1), 8.0 / 9.0 / 18.0, 1e-6);
    // Over its support [-2, 2]^2 it integrates to (width / 2)^2 = 1.
    EXPECT_NEAR(integral(*m.filter), 1.0, 1e-3);
    // B = 1, C = 0: the cubic B-spline, k(0) = 4/6.
    Made spline = make("PixelFilter \"mitchell\" \"float B\" 1 \"float C\" 0");
    EXPECT_NEAR(spline.filter->weightX(0), 4.0 / 6.0, 1e-6);
    EXPECT_NEAR(integral(*spline.filter), 1.0, 1e-3);
}

TEST(PixelFilter, LanczosSinc) {
    Made m = make("PixelFilter \"sinc\"");  // radius 4, tau 3
    EXPECT_FLOAT_EQ(m.filter->weightX(0), 1.0f);
    EXPECT_NEAR(m.filter->weightX(1), 0.0f, 1e-6);  // sinc's zeros at the integers
    EXPECT_NEAR(m.filter->weightX(2), 0.0f, 1e-6);
    const double pi = 3.14159265358979323846;
    EXPECT_NEAR(m.filter->weightX(0.5f), std::sin(pi / 2) / (pi / 2) * std::sin(pi / 6) / (pi / 6),
                1e-6);
    EXPECT_EQ(m.filter->weightX(4.5f), 0.0f);
}

TEST(PixelFilter, Pbrt4RadiusSpellingEqualsTheWidth) {
    for (std::string name : {"box", "triangle", "gaussian", "mitchell", "sinc"}) {
        Made v2 = make("PixelFilter \"" + name + "\" \"float xwidth\" 1.5 \"float ywidth\" 2.5");
        Made v4 = make("PixelFilter \"" + name + "\" \"float xradius\" 1.5 \"float yradius\" 2.5");
        EXPECT_TRUE(v4.warnings.empty()) << name;
        EXPECT_EQ(v2.filter->xRadius(), v4.filter->xRadius()) << name;
        EXPECT_EQ(v2.filter->yRadius(), 2.5f) << name;
        for (float d : {0.0f, 0.3f, 1.0f, 1.4f, 2.2f})
            EXPECT_EQ(v2.filter->weight(d, d), v4.filter->weight(d, d)) << name << " " << d;
    }
    // sigma (pbrt-v4) is alpha = 1 / (2 sigma^2).
    Made sigma = make("PixelFilter \"gaussian\" \"float sigma\" 1");
    Made alpha = make("PixelFilter \"gaussian\" \"float alpha\" 0.5");
    for (float d : {0.0f, 0.5f, 1.5f})
        EXPECT_EQ(sigma.filter->weightX(d), alpha.filter->weightX(d));
}

TEST(PixelFilter, UnknownFilterWarnsWithItsLocationAndUsesTheGaussian) {
    Made m = make("\n  PixelFilter \"gausian\" \"float xwidth\" 7");
    EXPECT_EQ(m.filter->name(), "gaussian");
    EXPECT_EQ(m.filter->xRadius(), 2.0f);
    ASSERT_EQ(m.warnings.size(), 1u);
    EXPECT_NE(m.warnings[0].find("filter.pbrt:2:3: warning: pixel filter 'gausian' is not in this "
                                 "build; using 'gaussian' in its place (did you mean 'gaussian'?)"),
              std::string::npos)
        << m.warnings[0];
}

TEST(PixelFilter, ParametersAreCheckedAgainstTheTable) {
    Made m = make("PixelFilter \"mitchell\" \"float alpha\" 2");
    EXPECT_TRUE(
        contains(m.warnings, "parameter 'float alpha' is not used by pixel filter 'mitchell'"));
    EXPECT_NE(errorOf("PixelFilter \"box\" \"string xwidth\" \"wide\"")
                  .find("of pixel filter 'box' must be 'float xwidth'"),
              std::string::npos);
    EXPECT_NE(errorOf("PixelFilter \"triangle\" \"float xwidth\" 0")
                  .find("'float xwidth' must be "
                        "greater than 0"),
              std::string::npos);
    EXPECT_NE(errorOf("PixelFilter \"gaussian\" \"float yradius\" -1").find("'float yradius'"),
              std::string::npos);
    Made both = make("PixelFilter \"gaussian\" \"float alpha\" 3 \"float sigma\" 1");
    EXPECT_TRUE(contains(both.warnings, "using sigma"));
}

TEST(PixelFilter, TablesAreListedForTheDocs) {
    std::vector<std::string> names;
    for (const PluginInfo* t : pixelFilterTables()) {
        names.push_back(t->name);
        EXPECT_STREQ(t->nounText(), "pixel filter");
        EXPECT_NE(t->findParam("xwidth"), nullptr);
        EXPECT_NE(t->findParam("yradius"), nullptr);
    }
    EXPECT_EQ(names, (std::vector<std::string>{"box", "gaussian", "mitchell", "sinc", "triangle"}));
}

}  // namespace
}  // namespace pbrt
