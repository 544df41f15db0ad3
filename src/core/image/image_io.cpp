#include "core/image/image_io.h"

#include "core/runtime/error.h"
#include "core/runtime/stats.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <ImathBox.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <png.h>

#include <algorithm>
#include <cmath>

namespace pbrt {

std::string temporaryPathFor(const std::string& path) {
    static std::atomic<int> counter{0};
    return path + ".tmp." + std::to_string(getpid()) + "." + std::to_string(counter++);
}

void commitTemporary(const std::string& temporary, const std::string& path) {
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
        int err = errno;
        std::remove(temporary.c_str());
        throw std::runtime_error("cannot write '" + path + "': " + std::strerror(err));
    }
}

namespace {
// Writes all of bytes to fd; false (errno set) on failure.
bool writeAll(int fd, const std::string& bytes) {
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            if (n == 0) errno = EIO;
            return false;
        }
        done += static_cast<size_t>(n);
    }
    return true;
}

std::string parentDirectory(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}
}  // namespace

void writeFileAtomically(const std::string& path, const std::string& bytes) {
    StageTimer timer(Stats::FileIO);
    auto fail = [&](int err) {
        throw std::runtime_error("cannot write '" + path + "': " + std::strerror(err));
    };
    // An unnamed file in the target's directory, linked in under its final name once complete:
    // one directory operation, and a killed run leaves nothing behind. Where the file system
    // has no O_TMPFILE, or the name exists already, a named temporary renamed into place.
    const int unnamed =
        ::open(parentDirectory(path).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
    if (unnamed >= 0) {
        if (!writeAll(unnamed, bytes)) {
            const int err = errno;
            ::close(unnamed);
            fail(err);
        }
        const std::string self = "/proc/self/fd/" + std::to_string(unnamed);
        if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, path.c_str(), AT_SYMLINK_FOLLOW) == 0) {
            if (::close(unnamed) != 0) fail(errno);
            return;
        }
        const int err = errno;
        if (err != EEXIST) {
            ::close(unnamed);
            fail(err);
        }
        // Replacing a file: link under a temporary name, then rename over the old one.
        const std::string temporary = temporaryPathFor(path);
        const bool linked =
            ::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, temporary.c_str(), AT_SYMLINK_FOLLOW) == 0;
        const int linkErr = errno;
        if (::close(unnamed) != 0 || !linked) {
            const int e = linked ? errno : linkErr;
            if (linked) std::remove(temporary.c_str());
            fail(e);
        }
        commitTemporary(temporary, path);
        return;
    }
    const std::string temporary = temporaryPathFor(path);
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) fail(errno);
    if (!writeAll(fd, bytes)) {
        const int err = errno;
        ::close(fd);
        std::remove(temporary.c_str());
        fail(err);
    }
    // close reports a delayed write error (a full disk on a network file system, say).
    if (::close(fd) != 0) {
        const int err = errno;
        std::remove(temporary.c_str());
        fail(err);
    }
    commitTemporary(temporary, path);
}

void writeEXR(const std::string& path, const RGBImage& image) {
    std::string temporary = temporaryPathFor(path);
    try {
        int displayWidth = image.displayWidth > 0 ? image.displayWidth : image.width;
        int displayHeight = image.displayHeight > 0 ? image.displayHeight : image.height;
        Imath::Box2i display(Imath::V2i(0, 0), Imath::V2i(displayWidth - 1, displayHeight - 1));
        Imath::Box2i data(
            Imath::V2i(image.xOffset, image.yOffset),
            Imath::V2i(image.xOffset + image.width - 1, image.yOffset + image.height - 1));
        Imf::Header header(display, data);
        header.channels().insert("R", Imf::Channel(Imf::FLOAT));
        header.channels().insert("G", Imf::Channel(Imf::FLOAT));
        header.channels().insert("B", Imf::Channel(Imf::FLOAT));
        Imf::OutputFile file(temporary.c_str(), header);
        Imf::FrameBuffer frame;
        // OpenEXR addresses the buffer with absolute data-window coordinates.
        char* base = const_cast<char*>(reinterpret_cast<const char*>(image.pixels.data())) -
                     (static_cast<ptrdiff_t>(image.xOffset) +
                      static_cast<ptrdiff_t>(image.yOffset) * image.width) *
                         static_cast<ptrdiff_t>(sizeof(glm::vec3));
        size_t xStride = sizeof(glm::vec3), yStride = sizeof(glm::vec3) * image.width;
        frame.insert("R", Imf::Slice(Imf::FLOAT, base, xStride, yStride));
        frame.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), xStride, yStride));
        frame.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xStride, yStride));
        file.setFrameBuffer(frame);
        file.writePixels(image.height);
    } catch (const std::exception& e) {
        std::remove(temporary.c_str());
        throw std::runtime_error("cannot write '" + path + "': " + e.what());
    }
    commitTemporary(temporary, path);
}

RGBImage readEXR(const std::string& path) {
    requireReadableFile(path);
    try {
        Imf::InputFile file(path.c_str());
        Imath::Box2i dw = file.header().dataWindow();
        RGBImage image;
        image.width = dw.max.x - dw.min.x + 1;
        image.height = dw.max.y - dw.min.y + 1;
        Imath::Box2i display = file.header().displayWindow();
        image.xOffset = dw.min.x;
        image.yOffset = dw.min.y;
        image.displayWidth = display.max.x - display.min.x + 1;
        image.displayHeight = display.max.y - display.min.y + 1;
        image.pixels.assign(static_cast<size_t>(image.width) * image.height, glm::vec3(0));
        char* base =
            reinterpret_cast<char*>(image.pixels.data()) -
            (static_cast<ptrdiff_t>(dw.min.x) + static_cast<ptrdiff_t>(dw.min.y) * image.width) *
                static_cast<ptrdiff_t>(sizeof(glm::vec3));
        size_t xStride = sizeof(glm::vec3), yStride = sizeof(glm::vec3) * image.width;
        Imf::FrameBuffer frame;
        const char* names[3] = {"R", "G", "B"};
        for (int c = 0; c < 3; ++c) {
            const char* name = file.header().channels().findChannel(names[c]) ? names[c] : "Y";
            frame.insert(name, Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xStride, yStride));
        }
        file.setFrameBuffer(frame);
        file.readPixels(dw.min.y, dw.max.y);
        return image;
    } catch (const std::exception& e) {
        throw std::runtime_error("cannot read '" + path + "': " + withoutPath(e.what(), path));
    }
}

namespace {
uint8_t toSRGB8(float linear) {
    float v = std::clamp(std::isfinite(linear) ? linear : 0.0f, 0.0f, 1.0f);
    float encoded = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    return static_cast<uint8_t>(std::lround(encoded * 255.0f));
}

// libpng reports errors by longjmp; keep that confined to this function, whose locals are all
// set before setjmp.
bool encodePNG(FILE* file, const RGBImage& image, std::vector<uint8_t>& row) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png)) != 0) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_init_io(png, file);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
                 static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const glm::vec3& p = image.at(x, y);
            size_t k = 3 * static_cast<size_t>(x);
            row[k] = toSRGB8(p.x);
            row[k + 1] = toSRGB8(p.y);
            row[k + 2] = toSRGB8(p.z);
        }
        png_write_row(png, row.data());
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

void writePNG(const std::string& path, const RGBImage& image) {
    std::string temporary = temporaryPathFor(path);
    FILE* file = std::fopen(temporary.c_str(), "wb");
    if (!file) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
    std::vector<uint8_t> row(static_cast<size_t>(image.width) * 3u);
    bool ok = encodePNG(file, image, row);
    bool closed = std::fclose(file) == 0;
    if (!ok || !closed) {
        std::remove(temporary.c_str());
        throw std::runtime_error("cannot write '" + path + "': PNG encoding or I/O failed");
    }
    commitTemporary(temporary, path);
}

namespace {

// The extension after the last '.' of the file name, lower case ("" for none).
std::string lowerExtension(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

}  // namespace

std::string imageExtensionProblem(const std::string& path) {
    const std::string ext = lowerExtension(path);
    if (ext == "exr" || ext == "png") return "";
    return (ext.empty() ? std::string("it has no extension") : "it ends in '." + ext + "'") +
           "; images are written as OpenEXR (.exr) or PNG (.png), chosen by the extension";
}

std::string vismapExtensionProblem(const std::string& path) {
    static const char* const kImages[] = {"exr", "png", "jpg", "jpeg", "tga", "tif", "tiff",
                                          "bmp", "hdr", "pfm", "ppm",  "pgm", "gif", "webp"};
    const std::string ext = lowerExtension(path);
    for (const char* image : kImages)
        if (ext == image)
            return "it ends in '." + ext +
                   "', an image format, but this plugin writes vismaps (docs/formats.md); name "
                   "the file .vismap (or .dat, the pbrt extensions' name), or use Film \"image\" "
                   "for a picture";
    return "";
}

namespace {
// The sRGB decoding, the inverse of toSRGB8's encoding.
float fromSRGB8(uint8_t byte) {
    const float v = byte / 255.0f;
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}
}  // namespace

RGBImage readPNG(const std::string& path) {
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    requireReadableFile(path);
    if (!png_image_begin_read_from_file(&png, path.c_str()))
        throw std::runtime_error("cannot read '" + path + "': " + withoutPath(png.message, path));
    // 8-bit sRGB whatever the file holds (libpng converts grey, palettes, 16 bits and other
    // gammas); alpha is composited onto the buffer, which starts black.
    png.format = PNG_FORMAT_RGB;
    std::vector<uint8_t> bytes(PNG_IMAGE_SIZE(png), 0);
    if (!png_image_finish_read(&png, nullptr, bytes.data(), 0, nullptr)) {
        const std::string message = png.message;
        png_image_free(&png);
        throw std::runtime_error("cannot read '" + path + "': " + withoutPath(message, path));
    }
    RGBImage image;
    image.width = image.displayWidth = static_cast<int>(png.width);
    image.height = image.displayHeight = static_cast<int>(png.height);
    image.pixels.resize(static_cast<size_t>(image.width) * image.height);
    for (size_t i = 0; i < image.pixels.size(); ++i)
        image.pixels[i] = glm::vec3(fromSRGB8(bytes[3 * i]), fromSRGB8(bytes[3 * i + 1]),
                                    fromSRGB8(bytes[3 * i + 2]));
    return image;
}

RGBImage readImage(const std::string& path) {
    static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    std::ifstream in(path, std::ios::binary);
    unsigned char head[8] = {};
    if (in.read(reinterpret_cast<char*>(head), sizeof head) &&
        std::memcmp(head, kSignature, sizeof head) == 0)
        return readPNG(path);
    return readEXR(path);
}

void writeImage(const std::string& path, const RGBImage& image) {
    const std::string problem = imageExtensionProblem(path);
    if (!problem.empty()) throw std::runtime_error("cannot write '" + path + "': " + problem);
    if (lowerExtension(path) == "png")
        writePNG(path, image);
    else
        writeEXR(path, image);
}

std::string outputPathProblem(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(path, ec)) return "'" + path + "' is a directory";
    fs::path dir = fs::path(path).parent_path();
    if (dir.empty()) dir = ".";
    const std::string shown = "'" + dir.string() + "'";
    ec.clear();
    const fs::file_status status = fs::status(dir, ec);
    if (status.type() == fs::file_type::not_found)
        return "the directory " + shown + " does not exist";
    if (ec) return "the directory " + shown + " cannot be read: " + ec.message();
    if (status.type() != fs::file_type::directory) return shown + " is not a directory";
    if (access(dir.c_str(), W_OK | X_OK) != 0)
        return "the directory " + shown + " is not writable: " + std::strerror(errno);
    return "";
}

bool isBundlePath(const std::string& path) {
    std::string p = path;
    while (p.size() > 1 && p.back() == '/') p.pop_back();
    const std::string ext = ".vismaps";
    return p.size() > ext.size() && p.compare(p.size() - ext.size(), ext.size(), ext) == 0;
}

std::string insertFileSuffix(const std::string& path, const std::string& suffix) {
    if (suffix.empty()) return path;
    size_t slash = path.find_last_of('/');
    size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash) ||
        dot == (slash == std::string::npos ? 0 : slash + 1))
        return path + suffix;
    return path.substr(0, dot) + suffix + path.substr(dot);
}

}  // namespace pbrt
