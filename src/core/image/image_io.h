// OpenEXR reading and writing (RGB float). Writes go to a temporary name beside the target and
// are renamed into place, so no file under its final name is ever partial.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace pbrt {

struct RGBImage {
    int width = 0, height = 0;
    // Placement in a larger display window (a film's crop window); 0 = the image itself.
    int xOffset = 0, yOffset = 0, displayWidth = 0, displayHeight = 0;
    std::vector<glm::vec3> pixels;  // row-major, top row first
    glm::vec3& at(int x, int y) { return pixels[static_cast<size_t>(y) * width + x]; }
    const glm::vec3& at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
};

// Throws std::runtime_error with the path and the reason on failure.
void writeEXR(const std::string& path, const RGBImage& image);
RGBImage readEXR(const std::string& path);
// 8-bit sRGB PNG: values clamped to [0,1] and sRGB-encoded (display window ignored).
void writePNG(const std::string& path, const RGBImage& image);
// Any PNG libpng reads (grey, palette, 16-bit, with alpha: composited onto black), decoded
// from sRGB to linear values in [0, 1], the inverse of writePNG's encoding: a PNG that writePNG
// wrote reads back as the image clamped to [0, 1], to 8-bit rounding. Throws
// std::runtime_error with the path and the reason on failure.
RGBImage readPNG(const std::string& path);
// readPNG for a file that starts with the PNG signature, readEXR otherwise.
RGBImage readImage(const std::string& path);
// writePNG for paths ending in .png, writeEXR for .exr (any case); any other extension throws
// (imageExtensionProblem), so no file ever holds a format its name does not say.
void writeImage(const std::string& path, const RGBImage& image);
// "" when writeImage writes path's extension, else why not ("it ends in '.jpg'; images are
// written as OpenEXR (.exr) or PNG (.png), chosen by the extension").
std::string imageExtensionProblem(const std::string& path);
// "" unless path ends in an image format's extension (.exr, .png, .jpg, ...), which a vismap
// written there would misname: why not, for the plugins that write vismaps.
std::string vismapExtensionProblem(const std::string& path);
// True for a vismap bundle's name (core/vismap/bundle.h): it ends in ".vismaps" (a trailing
// slash allowed).
bool isBundlePath(const std::string& path);

// Checked before rendering, so a long render does not fail at its end: "" when a file can be
// created at path (its directory exists, is a directory and is writable, and path is not a
// directory), else the reason, naming the directory.
std::string outputPathProblem(const std::string& path);

// Writes bytes atomically: an unnamed file (O_TMPFILE) linked in under the final name once
// complete, or a temporary beside the target renamed over it (a name that exists already, a file
// system without O_TMPFILE). No file is ever partial under its final name. Throws
// std::runtime_error naming the file and the reason (errno).
void writeFileAtomically(const std::string& path, const std::string& bytes);
// A temporary path beside `path`, unique to this process and call.
std::string temporaryPathFor(const std::string& path);
// rename() the temporary into place, or throw naming the file.
void commitTemporary(const std::string& temporary, const std::string& path);

// Inserts suffix before the extension: ("out/a.exr", ".3") -> "out/a.3.exr".
std::string insertFileSuffix(const std::string& path, const std::string& suffix);

}  // namespace pbrt
