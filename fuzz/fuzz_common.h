// Shared by the fuzz targets: a sandbox directory for the scene targets.
//
// The parser itself reads files: Include and Import resolve their path against the including
// file's directory (or take it as absolute), and plymesh shapes name files read by assimp. The
// parser has no hook to refuse file access, so the scene targets
//   - run in a fresh temporary directory (created at start-up, made the working directory) that
//     holds a few small files for the fuzzer to find: an included scene, an include cycle, a
//     missing include, a directory, a PLY mesh;
//   - skip (return early on) any input that could name a path outside it: one with a '/' or
//     ".." in it while it mentions Include, Import or a "filename" parameter.
// So the fuzzer exercises Include/Import resolution, cycle and error handling, without reading
// anything but the sandbox.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace pbrt_fuzz {

inline const std::string& sandboxDirectory() {
    static const std::string dir = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/pbrt-fuzz-XXXXXX";
        if (!mkdtemp(pattern.data())) {
            std::perror("fuzz: mkdtemp");
            std::abort();
        }
        return pattern;
    }();
    return dir;
}

inline void writeSandboxFile(const std::string& name, const std::string& text) {
    std::ofstream(sandboxDirectory() + "/" + name, std::ios::binary) << text;
}

// Creates the sandbox, fills it and makes it the working directory (removed again at exit).
inline void enterSandbox() {
    namespace fs = std::filesystem;
    const std::string& dir = sandboxDirectory();
    writeSandboxFile("inc.pbrt",
                     "AttributeBegin\n  Translate 1 2 3\n  Shape \"sphere\" \"float radius\" 0.5\n"
                     "AttributeEnd\n");
    writeSandboxFile("self.pbrt", "Include \"self.pbrt\"\n");
    writeSandboxFile("loop1.pbrt", "Include \"loop2.pbrt\"\n");
    writeSandboxFile("loop2.pbrt", "Import \"loop1.pbrt\"\n");
    writeSandboxFile("missing.pbrt", "Include \"nothing-here.pbrt\"\n");
    writeSandboxFile("bad.pbrt", "WorldBegin \"oops\n");
    writeSandboxFile("mesh.ply",
                     "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                     "property float y\nproperty float z\nelement face 2\n"
                     "property list uchar int vertex_indices\nend_header\n"
                     "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
    writeSandboxFile("broken.ply", "ply\nformat ascii 1.0\nelement vertex 2\nend_header\n1 2\n");
    std::error_code ec;
    fs::create_directory(dir + "/dir", ec);
    if (chdir(dir.c_str()) != 0) {
        std::perror("fuzz: chdir");
        std::abort();
    }
    std::atexit([] {
        std::error_code e;
        std::filesystem::remove_all(sandboxDirectory(), e);
    });
}

// Whether the input may name a file outside the sandbox (see above).
inline bool mayEscapeSandbox(std::string_view text) {
    const bool names = text.find("Include") != text.npos || text.find("Import") != text.npos ||
                       text.find("filename") != text.npos;
    return names && (text.find('/') != text.npos || text.find("..") != text.npos);
}

// PBRT_FUZZ_STRICT=1: an exception other than SceneError is a finding too (by default any
// std::exception is an accepted way to reject an input; the strict mode shows which others the
// scene code lets out, e.g. std::length_error from a container).
inline bool strictExceptions() {
    static const bool strict = [] {
        const char* v = std::getenv("PBRT_FUZZ_STRICT");
        return v && *v && std::string(v) != "0";
    }();
    return strict;
}

inline void otherException(const std::exception& e) {
    if (!strictExceptions()) return;
    std::fprintf(stderr, "fuzz: PBRT_FUZZ_STRICT: an exception other than SceneError: %s\n",
                 e.what());
    std::abort();
}

}  // namespace pbrt_fuzz
