// Plugin loading: names, unsafe names, version mismatch, stand-ins, parameter tables,
// compatibility, and that only what the scene names is loaded.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "core/plugin/loader.h"
#include "core/plugin/plugin_registry.h"
#include "core/runtime/stats.h"
#include "core/scene/parser.h"

namespace pbrt {
namespace {

std::string testPluginDir() {
    return PBRT_TEST_PLUGIN_DIR;
}

bool fileExists(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0;
}

LoadedScene loadText(const std::string& text, PluginRegistry& registry, Diagnostics& diag) {
    static int counter = 0;
    SceneDescription d =
        parseSceneString(text, "test" + std::to_string(counter++) + ".pbrt", diag, ".");
    return loadScene(d, registry, diag);
}

Diagnostics quietDiagnostics() {
    return Diagnostics([](const std::string&) {});
}

const char* kWorld = R"(
WorldBegin
Shape "trianglemesh" "integer indices" [0 1 2] "point P" [-1 -1 5  1 -1 5  0 1 5]
WorldEnd
)";

TEST(PluginRegistry, BuiltinDirectoryIsBesideTheCoreLibrary) {
    std::string dir = PluginRegistry::builtinDirectory();
    EXPECT_EQ(dir, std::string(PBRT_BUILTIN_PLUGIN_DIR));
    PluginRegistry registry;
    EXPECT_FALSE(registry.findModule(PluginCategory::Film, "image").empty());
    EXPECT_FALSE(registry.findModule(PluginCategory::Accelerator, "embree").empty());
    EXPECT_TRUE(registry.findModule(PluginCategory::Film, "embree").empty());
}

TEST(PluginRegistry, PluginPathEnvironmentAddsDirectories) {
    setenv("PBRT_PLUGIN_PATH", (testPluginDir() + ":/nonexistent").c_str(), 1);
    std::vector<std::string> dirs = PluginRegistry::defaultDirectories();
    unsetenv("PBRT_PLUGIN_PATH");
    ASSERT_EQ(dirs.size(), 3u);
    EXPECT_EQ(dirs[1], testPluginDir());
    EXPECT_EQ(dirs[2], "/nonexistent");
}

TEST(PluginRegistry, UnknownNameListsClosestNames) {
    PluginRegistry registry;
    try {
        registry.load(PluginCategory::Film, "imag");
        FAIL() << "expected PluginError";
    } catch (const PluginError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown film 'imag'; did you mean 'image'"),
                  std::string::npos)
            << e.what();
    }
    try {
        registry.load(PluginCategory::Accelerator, "embre");
        FAIL() << "expected PluginError";
    } catch (const PluginError& e) {
        EXPECT_NE(std::string(e.what()).find("'embree'"), std::string::npos) << e.what();
    }
}

TEST(PluginRegistry, UnsafeNamesAreRefusedBeforeAnythingIsOpened) {
    std::string marker = ::testing::TempDir() + "/pbrt_marker_" + std::to_string(getpid());
    std::remove(marker.c_str());
    setenv("PBRT_TEST_MARKER", marker.c_str(), 1);
    std::string unsafeDir = PBRT_UNSAFE_MODULE_DIR;
    // The modules exist (so a path-based lookup would find them), but names are not paths.
    ASSERT_TRUE(fileExists(unsafeDir + "/pbrt_film_evil.so"));
    ASSERT_TRUE(fileExists(unsafeDir + "/evil.so"));
    PluginRegistry registry({PluginRegistry::builtinDirectory()});
    for (const std::string& name :
         std::vector<std::string>{"../unsafe_modules/evil", "../../tests/unsafe_modules/evil",
                                  unsafeDir + "/evil.so", unsafeDir + "/pbrt_film_evil", "a/b",
                                  "evil.so", "..", ".", "", "name with space", "x\ny"}) {
        EXPECT_FALSE(PluginRegistry::isValidName(name)) << name;
        EXPECT_THROW(registry.load(PluginCategory::Film, name), PluginError) << name;
    }
    // A plain name that only exists outside the plugin directories is simply unknown.
    EXPECT_THROW(registry.load(PluginCategory::Film, "evil"), PluginError);
    EXPECT_FALSE(fileExists(marker)) << "a module outside the plugin directories was loaded";
    unsetenv("PBRT_TEST_MARKER");
}

TEST(PluginRegistry, SceneNamingAPathLoadsNothing) {
    std::string marker = ::testing::TempDir() + "/pbrt_marker_scene_" + std::to_string(getpid());
    std::remove(marker.c_str());
    setenv("PBRT_TEST_MARKER", marker.c_str(), 1);
    PluginRegistry registry;
    Diagnostics diag = quietDiagnostics();
    std::string unsafeDir = PBRT_UNSAFE_MODULE_DIR;
    for (const std::string& film :
         std::vector<std::string>{"../tests/unsafe_modules/evil", unsafeDir + "/evil.so",
                                  unsafeDir + "/pbrt_film_evil.so"}) {
        try {
            loadText("Film \"" + film + "\"\n" + kWorld, registry, diag);
            FAIL() << "expected SceneError for " << film;
        } catch (const SceneError& e) {
            EXPECT_NE(std::string(e.what()).find("not a valid plugin name"), std::string::npos)
                << e.what();
            EXPECT_EQ(e.location().line, 1);
        }
    }
    EXPECT_FALSE(fileExists(marker));
    unsetenv("PBRT_TEST_MARKER");
}

TEST(PluginRegistry, OtherCoreVersionIsRefusedNamingBothVersions) {
    PluginRegistry registry({testPluginDir()});
    try {
        registry.load(PluginCategory::Film, "test_old_version");
        FAIL() << "expected PluginError";
    } catch (const PluginError& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("built against pbrt core 0.0.1-old"), std::string::npos) << m;
        EXPECT_NE(m.find(std::string("this pbrt is core ") + PBRT_VERSION_STRING),
                  std::string::npos)
            << m;
        EXPECT_NE(m.find("plugin ABI " + std::to_string(PBRT_PLUGIN_ABI + 7)), std::string::npos)
            << m;
    }
}

TEST(PluginRegistry, ListModulesFindsEveryCategory) {
    PluginRegistry registry;
    std::vector<ModuleEntry> modules = registry.listModules();
    for (PluginCategory c : kAllCategories) {
        bool any = false;
        for (const ModuleEntry& m : modules) any = any || m.category == c;
        EXPECT_TRUE(any) << categoryName(c);
    }
}

TEST(Loader, CompatibilityConflictSaysWhatToUseInstead) {
    setenv("PBRT_PLUGIN_PATH", testPluginDir().c_str(), 1);
    PluginRegistry registry;
    unsetenv("PBRT_PLUGIN_PATH");
    Diagnostics diag = quietDiagnostics();
    try {
        loadText(std::string("Camera \"test_needs_special\"\nSampler \"random\"\n") + kWorld,
                 registry, diag);
        FAIL() << "expected a compatibility error";
    } catch (const SceneError& e) {
        std::string m = e.what();
        EXPECT_NE(m.find(":1:1: error: camera 'test_needs_special' needs a sampler that provides "
                         "'test-special', but sampler 'random' does not; use Sampler "
                         "\"test_special\""),
                  std::string::npos)
            << m;
    }
    // The default sampler conflicts too, and the message still names it.
    try {
        loadText(std::string("Camera \"test_needs_special\"\n") + kWorld, registry, diag);
        FAIL() << "expected a compatibility error";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("sampler 'stratified' does not"), std::string::npos);
    }
    LoadedScene ok =
        loadText(std::string("Camera \"test_needs_special\"\nSampler \"test_special\"\n") + kWorld,
                 registry, diag);
    EXPECT_NE(ok.camera, nullptr);
}

TEST(Loader, RendererNameInTheFilmDirectiveNamesTheRendererDirective) {
    PluginRegistry registry;
    Diagnostics diag = quietDiagnostics();
    try {
        loadText(std::string("Film \"still_renderer\"\n") + kWorld, registry, diag);
        FAIL() << "expected SceneError";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("'still_renderer' is a renderer, not a film: name "
                                             "it with the Renderer directive"),
                  std::string::npos)
            << e.what();
    }
}

TEST(Loader, UnknownPluginIsAnErrorWithSuggestions) {
    PluginRegistry registry;
    Diagnostics diag = quietDiagnostics();
    try {
        loadText(std::string("Camera \"perspectiv\"\n") + kWorld, registry, diag);
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown camera 'perspectiv'; did you mean "
                                             "'perspective'"),
                  std::string::npos)
            << e.what();
    }
}

TEST(Loader, PbrtNamesNotInThisBuildUseAStandInWithAWarning) {
    PluginRegistry registry;
    std::vector<std::string> warnings;
    Diagnostics diag([&](const std::string& w) { warnings.push_back(w); });
    LoadedScene s = loadText(
        std::string("Sampler \"pmj02bn\" \"integer pixelsamples\" 2\nAccelerator \"kdtree\"\n") +
            kWorld,
        registry, diag);
    EXPECT_EQ(s.find(PluginCategory::Sampler)->name, "lowdiscrepancy");
    EXPECT_EQ(s.find(PluginCategory::Accelerator)->name, "embree");
    bool sawStandIn = false;
    for (const std::string& w : warnings)
        sawStandIn = sawStandIn || w.find(
                                       "sampler 'pmj02bn' is not in this build; using "
                                       "'lowdiscrepancy'") != std::string::npos;
    EXPECT_TRUE(sawStandIn);
}

TEST(Loader, ParameterTypesAreCheckedAgainstTheTable) {
    PluginRegistry registry;
    Diagnostics diag = quietDiagnostics();
    try {
        loadText(std::string("Film \"image\" \"float xresolution\" 10\n") + kWorld, registry, diag);
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("must be 'integer xresolution'"), std::string::npos)
            << e.what();
        EXPECT_EQ(e.location().line, 1);
        EXPECT_EQ(e.location().column, 14);
    }
}

TEST(Loader, UnknownParameterIsWarnedWithItsLocation) {
    PluginRegistry registry;
    std::vector<std::string> warnings;
    Diagnostics diag([&](const std::string& w) { warnings.push_back(w); });
    loadText(std::string("Film \"image\"\n  \"integer xres\" 10\n") + kWorld, registry, diag);
    bool found = false;
    for (const std::string& w : warnings)
        found = found || (w.find(":2:3: warning: parameter 'integer xres' is not used by film "
                                 "'image'; did you mean 'xresolution'") != std::string::npos);
    EXPECT_TRUE(found);
}

TEST(Loader, RequiredParameterMissingIsAnError) {
    PluginInfo info{
        PluginCategory::Film, "needs", "x", {{"string", "filename", "", "output", true}}, {}, {}};
    Diagnostics diag = quietDiagnostics();
    ParamSet empty;
    EXPECT_THROW(checkParameters(empty, info, SourceLocation{}, diag), SceneError);
}

TEST(Loader, OnlyWhatTheSceneNamesIsLoadedAndNothingBuiltWithoutRays) {
    Stats::instance().reset();
    PluginRegistry registry;
    Diagnostics diag = quietDiagnostics();
    LoadedScene s = loadText(std::string("Camera \"orthographic\"\n") + kWorld, registry, diag);
    std::vector<std::string> loaded = Stats::instance().pluginsLoaded();
    auto has = [&](const std::string& n) {
        return std::find(loaded.begin(), loaded.end(), n) != loaded.end();
    };
    EXPECT_TRUE(has("orthographic"));
    EXPECT_FALSE(has("perspective"));
    EXPECT_FALSE(has("environment"));
    EXPECT_FALSE(has("objectlist"));
    EXPECT_TRUE(has("embree"));  // the default accelerator: visibility traces rays
    EXPECT_FALSE(s.scene->acceleratorBuilt());
    EXPECT_FALSE(Stats::instance().acceleratorBuilt.load());
}

}  // namespace
}  // namespace pbrt

namespace pbrt {
namespace {

std::string loadError(const std::string& text) {
    PluginRegistry registry;
    Diagnostics diag([](const std::string&) {});
    try {
        SceneDescription d = parseSceneString(text, "compat.pbrt", diag, ".");
        loadScene(d, registry, diag);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

TEST(LoaderHemicube, SeedsFilmSequenceRendererNamesTheRendererDirective) {
    std::string e = loadError("Film \"sequence_renderer\" \"point positions\" [0 0 0]\n");
    EXPECT_NE(e.find("'sequence_renderer' is a renderer, not a film: name it with the Renderer "
                     "directive (Renderer \"sequence_renderer\")"),
              std::string::npos)
        << e;
}

TEST(LoaderHemicube, ConflictsSayWhatToUse) {
    const std::string world = "WorldBegin\nShape \"sphere\"\nWorldEnd\n";
    std::string e = loadError("Sampler \"hemicube_sampler\"\nFilm \"hemicube_vismap\"\n" + world);
    EXPECT_NE(e.find("sampler 'hemicube_sampler' needs a camera that provides 'hemicube-rays', "
                     "but camera 'perspective' does not; use Camera \"hemicube_camera\""),
              std::string::npos)
        << e;
    e = loadError("Camera \"hemicube_camera\"\nSampler \"stratified\"\nFilm \"hemicube_vismap\"\n" +
                  world);
    EXPECT_NE(e.find("camera 'hemicube_camera' needs a sampler that provides 'hemicube-faces', "
                     "but sampler 'stratified' does not; use Sampler \"hemicube_sampler\""),
              std::string::npos)
        << e;
    e = loadError("Camera \"hemicube_camera\"\nSampler \"hemicube_sampler\"\n" + world);
    EXPECT_NE(e.find("needs a film that provides 'cube-faces', but film 'image' does not; use "
                     "Film \"hemicube_vismap\""),
              std::string::npos)
        << e;
    e = loadError("Camera \"hemicube_camera\"\nSampler \"hemicube_sampler\"\nFilm \"vismap\"\n" +
                  world);
    EXPECT_NE(e.find("film 'vismap' needs a camera that provides 'image-rays'"), std::string::npos)
        << e;
    // The working combinations load.
    EXPECT_EQ(loadError("Camera \"hemicube_camera\"\nSampler \"hemicube_sampler\"\nFilm "
                        "\"hemicube_vismap\"\n" +
                        world),
              "");
    EXPECT_EQ(loadError("Camera \"hemisphere_camera\"\nFilm \"vismap\"\n" + world), "");
    EXPECT_EQ(loadError("Camera \"hemicube_camera_global\"\nSampler \"hemicube_sampler\" "
                        "\"integer xresolution\" 1 \"integer yresolution\" 1\nFilm "
                        "\"film_noop\"\n" +
                        world),
              "");
}

TEST(LoaderHemicube, SamplerTooCoarseForTheFilmIsAnError) {
    std::string e = loadError(
        "Camera \"hemicube_camera\"\nSampler \"hemicube_sampler\" \"integer xresolution\" 8 "
        "\"integer yresolution\" 8\nFilm \"hemicube_vismap\" \"integer xresolution\" 16 "
        "\"integer yresolution\" 16\nWorldBegin\nWorldEnd\n");
    EXPECT_NE(e.find("8 samples per face side cannot fill a film of 16 texels per side"),
              std::string::npos)
        << e;
    e = loadError(
        "Camera \"hemicube_camera\"\nSampler \"hemicube_sampler\"\nFilm "
        "\"hemicube_vismap\" \"integer xresolution\" 15 \"integer yresolution\" 15\n"
        "WorldBegin\nWorldEnd\n");
    EXPECT_NE(e.find("odd"), std::string::npos) << e;
}

}  // namespace
}  // namespace pbrt
