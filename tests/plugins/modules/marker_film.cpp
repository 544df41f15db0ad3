// A module that leaves a marker file when it is loaded (its static initializer runs at dlopen).
// It is built OUTSIDE every plugin directory: tests name it by path in a scene and check that
// the marker never appears, i.e. a scene cannot make pbrt load code from a place of its choosing.
#include <cstdio>
#include <cstdlib>

namespace {
struct Marker {
    Marker() {
        if (const char* path = std::getenv("PBRT_TEST_MARKER"))
            if (FILE* f = std::fopen(path, "w")) {
                std::fputs("loaded\n", f);
                std::fclose(f);
            }
    }
} marker;
}  // namespace
