// Materials: which BSDF each material type builds (checked through its f values and specular
// samples against BSDFs built here from lobes), fallbacks with their warnings, textures as
// parameters, and parameter errors with their locations. Comparisons are exact up to float
// rounding (relative 1e-5).
#include "shading/material.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/scene/parser.h"
#include "shading_test_util.h"

namespace pbrt {
namespace {

using test::CollectedDiagnostics;
using test::degrees;
using test::directionAround;
using test::relativelyEqual;

const glm::vec3 kN = glm::normalize(glm::vec3(-0.2f, 0.4f, 0.9f));

SceneDescription parse(const std::string& worldText) {
    Diagnostics quiet;
    quiet.setQuiet(true);
    return parseSceneString("WorldBegin\n" + worldText, "material_test.pbrt", quiet);
}

// The materials of a scene, with their textures.
struct Built {
    SceneDescription scene;
    CollectedDiagnostics diag;
    std::unique_ptr<TextureLibrary> textures;
    std::vector<std::unique_ptr<Material>> materials;
};

std::unique_ptr<Built> build(const std::string& worldText) {
    auto b = std::make_unique<Built>();
    b->scene = parse(worldText);
    b->textures = std::make_unique<TextureLibrary>(b->scene, b->diag.diagnostics);
    for (const MaterialDesc& m : b->scene.materials)
        b->materials.push_back(createMaterial(m, *b->textures, b->diag.diagnostics));
    return b;
}

BSDF bsdfOf(const Material& m, const glm::vec2& uv = glm::vec2(0.5f)) {
    return m.bsdf({uv, glm::vec3(0.0f)}, kN, kN);
}

// Pairs of directions above the surface, including near-mirror ones.
std::vector<std::pair<glm::vec3, glm::vec3>> pairs() {
    std::vector<std::pair<glm::vec3, glm::vec3>> out;
    for (float to : {0.0f, 30.0f, 60.0f, 80.0f})
        for (float ti : {5.0f, 30.0f, 45.0f, 70.0f})
            for (float dphi : {0.0f, 0.05f, 1.0f, 3.14159f})
                out.push_back({directionAround(kN, degrees(to), 0.3f),
                               directionAround(kN, degrees(ti), 0.3f + 3.14159f + dphi)});
    return out;
}

void expectSameF(const BSDF& got, const BSDF& want, const std::string& what) {
    ASSERT_EQ(got.lobeCount(), want.lobeCount()) << what;
    for (const auto& [wo, wi] : pairs()) {
        const RGB a = got.f(wo, wi), b = want.f(wo, wi);
        for (int c = 0; c < 3; ++c)
            ASSERT_TRUE(relativelyEqual(a[c], b[c], 1e-5, 1e-9))
                << what << ": " << a[c] << " vs " << b[c];
    }
}

BSDF manual(std::initializer_list<Lobe> lobes) {
    BSDF b(kN, kN);
    for (const Lobe& l : lobes) b.add(l);
    return b;
}

Lobe lambertLobe(const RGB& kd) {
    Lobe l;
    l.color = kd;
    return l;
}

// plastic's gloss: pbrt-v2/v3 build FresnelDielectric(1.5, 1), so its index is 1/1.5;
// coateddiffuse's coating is 1.5.
Lobe glossLobe(const RGB& ks, float alpha, float eta = 1 / 1.5f) {
    Lobe l;
    l.kind = Lobe::Kind::MicrofacetDielectric;
    l.color = ks;
    l.eta = RGB(eta);
    l.alpha = alpha;
    return l;
}

Lobe conductorLobe(const RGB& eta, const RGB& k, float alpha) {
    Lobe l;
    l.kind = alpha > 0 ? Lobe::Kind::MicrofacetConductor : Lobe::Kind::SpecularConductor;
    l.color = RGB(1.0f);
    l.eta = eta;
    l.k = k;
    l.alpha = alpha;
    return l;
}

// f |cos| / pdf of the specular sample chosen by uLobe, seen from wo.
RGB specularThroughput(const BSDF& b, const glm::vec3& wo, float uLobe,
                       bool* transmission = nullptr) {
    BSDFSample s;
    EXPECT_TRUE(b.sample(wo, uLobe, {0.5f, 0.5f}, false, &s));
    EXPECT_TRUE(s.specular);
    if (transmission) *transmission = s.transmission;
    return s.pdf > 0 ? s.f * std::abs(glm::dot(s.wi, kN)) / s.pdf : RGB(-1.0f);
}

float reflectedFraction(const BSDF& b, const glm::vec3& wo) {
    BSDFSample s;
    EXPECT_TRUE(b.sample(wo, 0.0f, {0.5f, 0.5f}, false, &s));
    EXPECT_FALSE(s.transmission);
    return s.pdf;  // the Fresnel reflectance
}

TEST(Material, MatteAndDiffuse) {
    auto b = build(
        "Material \"matte\" \"rgb Kd\" [0.2 0.4 0.6]\n"
        "Material \"matte\"\n"
        "Material \"matte\" \"rgb Kd\" [0 0 0]\n"
        "Material \"matte\" \"rgb Kd\" [2 0.5 -1]\n"
        "Material \"diffuse\" \"rgb reflectance\" [0.3 0.3 0.1]\n"
        "Material \"matte\" \"rgb Kd\" [1 1 1] \"float sigma\" 20\n");
    EXPECT_EQ(b->diag.count(), 0u);
    expectSameF(bsdfOf(*b->materials[0]), manual({lambertLobe(RGB(0.2f, 0.4f, 0.6f))}), "matte");
    expectSameF(bsdfOf(*b->materials[1]), manual({lambertLobe(RGB(0.5f))}), "matte default");
    EXPECT_EQ(bsdfOf(*b->materials[2]).lobeCount(), 0);
    expectSameF(bsdfOf(*b->materials[3]), manual({lambertLobe(RGB(1, 0.5f, 0))}), "clamped");
    expectSameF(bsdfOf(*b->materials[4]), manual({lambertLobe(RGB(0.3f, 0.3f, 0.1f))}), "diffuse");
    expectSameF(bsdfOf(*defaultMaterial()), manual({lambertLobe(RGB(0.5f))}), "default material");

    // Oren-Nayar, sigma 20 degrees: A = 1 - s^2 / (2 (s^2 + 0.33)), B = 0.45 s^2 / (s^2 + 0.09).
    const BSDF on = bsdfOf(*b->materials[5]);
    ASSERT_EQ(on.lobeCount(), 1);
    const float s = degrees(20), s2 = s * s;
    const float A = 1 - s2 / (2 * (s2 + 0.33f)), B = 0.45f * s2 / (s2 + 0.09f);
    const glm::vec3 wo = directionAround(kN, degrees(60), 0.0f),
                    wi = directionAround(kN, degrees(30), 0.0f);
    const float expected = kInvPi * (A + B * 1.0f * std::sin(degrees(60)) * std::tan(degrees(30)));
    EXPECT_NEAR(on.f(wo, wi).r, expected, 1e-5f * expected);
    const glm::vec3 opposite = directionAround(kN, degrees(30), 3.14159f);
    EXPECT_NEAR(on.f(wo, opposite).r, kInvPi * A, 1e-5f);  // back-scattering term vanishes
}

TEST(Material, PlasticAndCoatedDiffuse) {
    auto b = build(
        "Material \"plastic\" \"rgb Kd\" [0.3 0.2 0.1] \"rgb Ks\" [0.5 0.5 0.5] \"float "
        "roughness\" 0.1\n"
        "Material \"plastic\" \"rgb Kd\" [0.3 0.2 0.1] \"rgb Ks\" [0.5 0.5 0.5] \"float "
        "roughness\" 0.2 \"bool remaproughness\" false\n"
        "Material \"plastic\"\n"
        "Material \"coateddiffuse\" \"rgb reflectance\" [0.6 0.5 0.4] \"float roughness\" 0.04\n"
        "Material \"coateddiffuse\" \"rgb reflectance\" [0.1 0.1 0.1] \"float uroughness\" 0.01 "
        "\"float vroughness\" 0.09\n");
    const RGB kd(0.3f, 0.2f, 0.1f), ks(0.5f);
    expectSameF(bsdfOf(*b->materials[0]),
                manual({lambertLobe(kd), glossLobe(ks, roughnessToAlphaV2(0.1f))}), "plastic");
    expectSameF(bsdfOf(*b->materials[1]), manual({lambertLobe(kd), glossLobe(ks, 0.2f)}),
                "plastic, not remapped");
    expectSameF(bsdfOf(*b->materials[2]),
                manual({lambertLobe(RGB(0.25f)), glossLobe(RGB(0.25f), roughnessToAlphaV2(0.1f))}),
                "plastic defaults");
    // coateddiffuse: plastic with Kd = reflectance, Ks = 1, alpha = sqrt(roughness).
    expectSameF(bsdfOf(*b->materials[3]),
                manual({lambertLobe(RGB(0.6f, 0.5f, 0.4f)), glossLobe(RGB(1.0f), 0.2f, 1.5f)}),
                "coateddiffuse");
    expectSameF(bsdfOf(*b->materials[4]),
                manual({lambertLobe(RGB(0.1f)), glossLobe(RGB(1.0f), std::sqrt(0.05f), 1.5f)}),
                "coateddiffuse, mean of u and v roughness");
    // One warning for coateddiffuse however many there are.
    EXPECT_EQ(b->diag.count(), 1u);
    EXPECT_TRUE(b->diag.anyContains("coateddiffuse"));
    // The gloss (alpha 0.2) shows: far brighter at the mirror direction than 20 degrees off.
    const BSDF plastic = bsdfOf(*b->materials[1]);
    const glm::vec3 wo = directionAround(kN, degrees(40), 0.0f);
    const glm::vec3 mirror = 2 * glm::dot(wo, kN) * kN - wo;
    const float diffuse = kd.r * kInvPi;
    EXPECT_GT(plastic.f(wo, mirror).r - diffuse, 10 * (plastic.f(wo, kN).r - diffuse));
}

TEST(Material, MirrorAndGlass) {
    auto b = build(
        "Material \"mirror\" \"rgb Kr\" [0.9 0.8 0.7]\n"
        "Material \"mirror\"\n"
        "Material \"glass\"\n"
        "Material \"glass\" \"float index\" 2\n"
        "Material \"glass\" \"float index\" 2 \"float eta\" 1.7\n"
        "Material \"glass\" \"rgb Kr\" [0.5 0.5 0.5] \"rgb Kt\" [0.8 0.6 0.4]\n"
        "Material \"dielectric\" \"float eta\" 1.33\n"
        "Material \"glass\" \"float uroughness\" 0.1\n");
    const BSDF mirror = bsdfOf(*b->materials[0]);
    ASSERT_EQ(mirror.lobeCount(), 1);
    EXPECT_FALSE(mirror.hasNonSpecular());
    const glm::vec3 wo = directionAround(kN, degrees(35), 1.0f);
    const RGB kr = specularThroughput(mirror, wo, 0.5f);
    EXPECT_NEAR(kr.r, 0.9f, 1e-5f);
    EXPECT_NEAR(kr.g, 0.8f, 1e-5f);
    EXPECT_NEAR(kr.b, 0.7f, 1e-5f);
    EXPECT_NEAR(specularThroughput(bsdfOf(*b->materials[1]), wo, 0.5f).g, 0.9f, 1e-5f);

    auto r0 = [](float eta) { return (eta - 1) * (eta - 1) / ((eta + 1) * (eta + 1)); };
    EXPECT_NEAR(reflectedFraction(bsdfOf(*b->materials[2]), kN), r0(1.5f), 1e-5f);
    EXPECT_NEAR(reflectedFraction(bsdfOf(*b->materials[3]), kN), r0(2.0f), 1e-5f);
    EXPECT_NEAR(reflectedFraction(bsdfOf(*b->materials[4]), kN), r0(1.7f), 1e-5f);
    EXPECT_NEAR(reflectedFraction(bsdfOf(*b->materials[6]), kN), r0(1.33f), 1e-5f);

    const BSDF tinted = bsdfOf(*b->materials[5]);
    bool transmission = true;
    const RGB reflected = specularThroughput(tinted, wo, 0.0f, &transmission);
    EXPECT_FALSE(transmission);
    EXPECT_NEAR(reflected.g, 0.5f, 1e-5f);
    const RGB refracted = specularThroughput(tinted, wo, 0.99f, &transmission);
    EXPECT_TRUE(transmission);
    EXPECT_NEAR(refracted.r, 0.8f / 2.25f, 1e-5f);
    EXPECT_NEAR(refracted.b, 0.4f / 2.25f, 1e-5f);
    // Rough glass: smooth, with a warning.
    EXPECT_EQ(b->diag.count(), 1u);
    EXPECT_TRUE(b->diag.anyContains("rough"));
}

TEST(Material, DielectricWithANamedSpectrum) {
    // pbrt-v4 writes "spectrum eta" "glass-BK7"; the table says a named spectrum is accepted.
    auto b = build(
        "Material \"dielectric\" \"spectrum eta\" \"glass-BK7\"\n"
        "Material \"glass\" \"spectrum eta\" \"glass-F11\"\n"
        "Material \"dielectric\" \"spectrum eta\" [400 1.6 700 1.6]\n");
    ASSERT_EQ(b->materials.size(), 3u);
    auto r0 = [](float eta) { return (eta - 1) * (eta - 1) / ((eta + 1) * (eta + 1)); };
    EXPECT_NEAR(reflectedFraction(bsdfOf(*b->materials[0]), kN), r0(1.5168f), 1e-5f);
    EXPECT_NEAR(reflectedFraction(bsdfOf(*b->materials[1]), kN), r0(1.62f), 1e-5f);
    EXPECT_NEAR(reflectedFraction(bsdfOf(*b->materials[2]), kN), r0(1.6f), 1e-5f);
    EXPECT_EQ(b->diag.count(), 0u);
    // Other spectral types are still errors (an index is one number).
    EXPECT_THROW(build("Material \"dielectric\" \"rgb eta\" [1.5 1.5 1.5]\n"), SceneError);
}

TEST(Material, MetalAndConductor) {
    auto b = build(
        "Material \"metal\"\n"
        "Material \"metal\" \"float roughness\" 0\n"
        "Material \"conductor\"\n"
        "Material \"conductor\" \"spectrum eta\" \"metal-Au-eta\" \"spectrum k\" \"metal-Au-k\" "
        "\"float roughness\" 0.09\n"
        "Material \"conductor\" \"rgb reflectance\" [0.9 0.5 0.2]\n"
        "Material \"metal\" \"float uroughness\" 0.1 \"float vroughness\" 0.3 \"bool "
        "remaproughness\" false\n"
        "Material \"metal\" \"rgb eta\" [0.2 0.9 1.1] \"rgb k\" [3.9 2.4 2.1] \"float "
        "roughness\" 0.05\n");
    EXPECT_EQ(b->diag.count(), 0u);
    const RGB cuEta = *namedSpectrum("metal-Cu-eta"), cuK = *namedSpectrum("metal-Cu-k");
    expectSameF(bsdfOf(*b->materials[0]),
                manual({conductorLobe(cuEta, cuK, roughnessToAlphaV2(0.01f))}), "metal default");
    const RGB polished = specularThroughput(bsdfOf(*b->materials[1]), kN, 0.5f);
    const RGB fresnel = fresnelConductor(1, cuEta, cuK);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(polished[c], fresnel[c], 1e-4f) << c;
    const RGB conductor = specularThroughput(bsdfOf(*b->materials[2]), kN, 0.5f);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(conductor[c], fresnel[c], 1e-4f) << c;
    expectSameF(
        bsdfOf(*b->materials[3]),
        manual({conductorLobe(*namedSpectrum("metal-Au-eta"), *namedSpectrum("metal-Au-k"), 0.3f)}),
        "gold, alpha = sqrt(roughness)");
    // From a reflectance: the normal-incidence reflectance is that colour.
    const RGB fromReflectance = specularThroughput(bsdfOf(*b->materials[4]), kN, 0.5f);
    EXPECT_NEAR(fromReflectance.r, 0.9f, 1e-4f);
    EXPECT_NEAR(fromReflectance.g, 0.5f, 1e-4f);
    EXPECT_NEAR(fromReflectance.b, 0.2f, 1e-4f);
    expectSameF(bsdfOf(*b->materials[5]), manual({conductorLobe(cuEta, cuK, 0.2f)}),
                "mean of u and v roughness");
    expectSameF(bsdfOf(*b->materials[6]),
                manual({conductorLobe(RGB(0.2f, 0.9f, 1.1f), RGB(3.9f, 2.4f, 2.1f),
                                      roughnessToAlphaV2(0.05f))}),
                "metal with rgb eta and k");
}

TEST(Material, UnsimulatedTypesAreMatteWithOneWarningEach) {
    auto b = build(
        "Material \"measured\" \"rgb Kd\" [0.1 0.2 0.3] \"string filename\" \"x.brdf\"\n"
        "Material \"measured\"\n"
        "Material \"uber\" \"rgb Kd\" [0.4 0.4 0.4] \"rgb Ks\" [1 1 1]\n"
        "Material \"substrate\"\n"
        "Material \"coatedconductor\" \"rgb reflectance\" [0.7 0.6 0.5]\n");
    expectSameF(bsdfOf(*b->materials[0]), manual({lambertLobe(RGB(0.1f, 0.2f, 0.3f))}), "measured");
    expectSameF(bsdfOf(*b->materials[1]), manual({lambertLobe(RGB(0.5f))}), "measured, no Kd");
    expectSameF(bsdfOf(*b->materials[2]), manual({lambertLobe(RGB(0.4f))}), "uber");
    expectSameF(bsdfOf(*b->materials[3]), manual({lambertLobe(RGB(0.5f))}), "substrate");
    expectSameF(bsdfOf(*b->materials[4]), manual({lambertLobe(RGB(0.7f, 0.6f, 0.5f))}),
                "coatedconductor");
    EXPECT_EQ(b->diag.count(), 4u);  // measured (once), uber, substrate, coatedconductor
    EXPECT_TRUE(b->diag.anyContains("measured"));
    EXPECT_TRUE(b->diag.anyContains("uber"));
    for (const MaterialDesc& m : b->scene.materials) EXPECT_TRUE(m.params.unused().empty());
}

TEST(Material, PassThrough) {
    auto b = build("Material \"interface\"\nMaterial \"none\"\nMaterial \"matte\"\n");
    ASSERT_EQ(b->materials.size(), 3u);
    EXPECT_TRUE(b->materials[0]->passThrough());
    EXPECT_TRUE(b->materials[1]->passThrough());
    EXPECT_FALSE(b->materials[2]->passThrough());
    EXPECT_EQ(bsdfOf(*b->materials[0]).lobeCount(), 0);
    MaterialDesc empty;
    CollectedDiagnostics diag;
    const TextureLibrary none(SceneDescription(), diag.diagnostics);
    EXPECT_TRUE(createMaterial(empty, none, diag.diagnostics)->passThrough());
}

TEST(Material, TexturedParameters) {
    auto b = build(
        "Texture \"checks\" \"spectrum\" \"checkerboard\" \"float uscale\" 2 \"rgb tex1\" [1 0 "
        "0] \"rgb tex2\" [0 1 0]\n"
        "Texture \"rough\" \"float\" \"constant\" \"float value\" 0.3\n"
        "Material \"matte\" \"texture Kd\" \"checks\"\n"
        "Material \"plastic\" \"texture roughness\" \"rough\" \"bool remaproughness\" false\n");
    const BSDF even = bsdfOf(*b->materials[0], {0.25f, 0.5f});
    const BSDF odd = bsdfOf(*b->materials[0], {0.75f, 0.5f});
    const glm::vec3 wo = directionAround(kN, 0.3f, 0), wi = directionAround(kN, 0.6f, 2);
    EXPECT_NEAR(even.f(wo, wi).r, kInvPi, 1e-6f);
    EXPECT_NEAR(even.f(wo, wi).g, 0.0f, 1e-6f);
    EXPECT_NEAR(odd.f(wo, wi).r, 0.0f, 1e-6f);
    EXPECT_NEAR(odd.f(wo, wi).g, kInvPi, 1e-6f);
    expectSameF(bsdfOf(*b->materials[1]),
                manual({lambertLobe(RGB(0.25f)), glossLobe(RGB(0.25f), 0.3f)}),
                "textured roughness");
}

TEST(Material, BumpMapsWarn) {
    auto b = build(
        "Texture \"bump\" \"float\" \"constant\"\n"
        "Material \"matte\" \"texture bumpmap\" \"bump\"\n"
        "Material \"plastic\" \"texture bumpmap\" \"bump\"\n");
    EXPECT_EQ(b->diag.count(), 1u);
    EXPECT_TRUE(b->diag.anyContains("bumpmap"));
}

// The line and column of the error creating the last material of worldText.
std::pair<int, int> errorAt(const std::string& worldText) {
    try {
        build(worldText);
    } catch (const SceneError& e) {
        return {e.location().line, e.location().column};
    }
    return {-1, -1};
}

TEST(Material, ParameterErrorsAreLocated) {
    // Line 1 is WorldBegin.
    EXPECT_EQ(errorAt("Material \"matte\" \"string Kd\" \"red\"\n"), std::make_pair(2, 18));
    EXPECT_EQ(errorAt("Material \"matte\"\n  \"rgb sigma\" [1 2 3]\n"), std::make_pair(3, 3));
    EXPECT_EQ(errorAt("Material \"plastic\" \"float remaproughness\" 1\n"), std::make_pair(2, 20));
    EXPECT_EQ(errorAt("Material \"matte\" \"texture Kd\" \"nope\"\n"), std::make_pair(2, 18));
    EXPECT_EQ(errorAt("Texture \"f\" \"float\" \"constant\"\n"
                      "Material \"matte\" \"texture Kd\" \"f\"\n"),
              std::make_pair(3, 18));
    EXPECT_EQ(errorAt("Texture \"c\" \"spectrum\" \"constant\"\n"
                      "Material \"matte\" \"texture sigma\" \"c\"\n"),
              std::make_pair(3, 18));
    EXPECT_EQ(errorAt("Material \"glass\" \"rgb index\" [1 1 1]\n"), std::make_pair(2, 18));
    EXPECT_EQ(errorAt("Material \"metal\" \"blackbody eta\" [-5]\n"), std::make_pair(2, 18));
}

TEST(Material, RoughnessToAlphaV2) {
    // alpha = sqrt(2 / (1 / r + 2)): the Trowbridge-Reitz alpha of a Blinn exponent 1 / r.
    EXPECT_NEAR(roughnessToAlphaV2(1.0f), std::sqrt(2.0f / 3.0f), 1e-6f);
    EXPECT_NEAR(roughnessToAlphaV2(0.5f), std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(roughnessToAlphaV2(0.1f), std::sqrt(2.0f / 12.0f), 1e-6f);
    EXPECT_NEAR(roughnessToAlphaV2(0.01f), std::sqrt(2.0f / 102.0f), 1e-6f);
    // Roughness 0 is clamped to 1e-4, not a zero alpha.
    EXPECT_NEAR(roughnessToAlphaV2(0.0f), std::sqrt(2.0f / 10002.0f), 1e-7f);
    EXPECT_NEAR(roughnessToAlphaV2(-1.0f), roughnessToAlphaV2(0.0f), 1e-9f);
    float previous = 0;
    for (float r = 0.001f; r < 10; r *= 1.5f) {
        EXPECT_GT(roughnessToAlphaV2(r), previous);
        EXPECT_LT(roughnessToAlphaV2(r), 1.0f);
        previous = roughnessToAlphaV2(r);
    }
}

TEST(Material, TablesNameEveryType) {
    std::vector<std::string> names;
    for (const PluginInfo* info : materialTables()) names.push_back(info->name);
    for (const char* type : {"matte", "diffuse", "plastic", "coateddiffuse", "mirror", "glass",
                             "dielectric", "metal", "conductor"})
        EXPECT_NE(std::find(names.begin(), names.end(), type), names.end()) << type;
}

}  // namespace
}  // namespace pbrt
