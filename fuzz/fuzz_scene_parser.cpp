// libFuzzer target: the scene-file lexer and parser, with the scene builder behind them
// (parseSceneString, core/scene/parser.h).
//
// Any input must either parse or be rejected with a SceneError (or another std::exception:
// e.g. std::bad_alloc is not expected, but is an ordinary failure for this contract). Anything
// else -- a crash, a sanitizer report, an uncaught exception of another type, a hang (-timeout)
// or runaway memory (-rss_limit_mb) -- is a bug. Includes read only the sandbox (fuzz_common.h).
//
//   scripts/fuzz.sh                        build, seed and run every target (docs/reliability.md)
//   build-fuzz/bin/fuzz_scene_parser FILE  replay one input
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "core/runtime/error.h"
#include "core/scene/parser.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    pbrt_fuzz::enterSandbox();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    if (pbrt_fuzz::mayEscapeSandbox(text)) return 0;
    pbrt::Diagnostics diag([](const std::string&) {});
    try {
        pbrt::SceneDescription scene = pbrt::parseSceneString(text, "fuzz.pbrt", diag);
        (void)scene;
    } catch (const pbrt::SceneError&) {
    } catch (const std::exception& e) {
        pbrt_fuzz::otherException(e);
    }
    return 0;
}
