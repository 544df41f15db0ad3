// pbrt-image: looks at and compares the images the films write (OpenEXR).
//
//   pbrt-image info IMAGE.exr             size, crop window, mean/min/max, non-finite pixels
//   pbrt-image diff [--json] [--clamp MAX] A.exr B.exr  RMSE, relative RMSE, largest difference
//   pbrt-image topng IMAGE.exr OUT.png [--exposure STOPS]
//
// Exit status: 0 success (diff: also when the images differ), 1 unreadable or mismatched
// images, 2 usage error.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "core/image_io.h"

namespace {

constexpr const char* kUsage = R"(usage: pbrt-image COMMAND ...

commands:
  info IMAGE.exr                       size, display window, mean / min / max, non-finite pixels
  diff [--json] [--clamp MAX] A.exr B.exr
                                       root-mean-square error of B against A (per channel,
                                       over every pixel), relative to A's mean, and the largest
                                       difference; A is the reference. --clamp compares values
                                       clamped to [0, MAX] (1: what a PNG shows)
  topng IMAGE.exr OUT.png [--exposure STOPS]
                                       8-bit sRGB PNG, values times 2^STOPS, clamped to [0, 1]
exit status: 0 success, 1 unreadable or mismatched images, 2 usage error.
)";

struct Summary {
    double mean = 0, minimum = 0, maximum = 0;
    size_t nonFinite = 0;
};

Summary summarize(const pbrt::RGBImage& image) {
    Summary s;
    double sum = 0;
    size_t n = 0;
    bool first = true;
    for (const glm::vec3& p : image.pixels)
        for (int c = 0; c < 3; ++c) {
            if (!std::isfinite(p[c])) {
                ++s.nonFinite;
                continue;
            }
            sum += p[c];
            ++n;
            if (first || p[c] < s.minimum) s.minimum = p[c];
            if (first || p[c] > s.maximum) s.maximum = p[c];
            first = false;
        }
    s.mean = n ? sum / static_cast<double>(n) : 0;
    return s;
}

int info(const std::string& path) {
    const pbrt::RGBImage image = pbrt::readEXR(path);
    const Summary s = summarize(image);
    std::printf("%s: %d x %d pixels", path.c_str(), image.width, image.height);
    if (image.displayWidth != image.width || image.displayHeight != image.height)
        std::printf(" at (%d, %d) of a %d x %d display window", image.xOffset, image.yOffset,
                    image.displayWidth, image.displayHeight);
    std::printf("\n  mean %.6g  min %.6g  max %.6g  non-finite values %zu\n", s.mean, s.minimum,
                s.maximum, s.nonFinite);
    return s.nonFinite ? 1 : 0;
}

int diff(const std::string& a, const std::string& b, bool json, double clampTo) {
    pbrt::RGBImage ref = pbrt::readEXR(a), img = pbrt::readEXR(b);
    if (clampTo > 0)
        for (pbrt::RGBImage* image : {&ref, &img})
            for (glm::vec3& p : image->pixels)
                for (int c = 0; c < 3; ++c)
                    if (std::isfinite(p[c]))
                        p[c] = std::min(std::max(p[c], 0.0f), static_cast<float>(clampTo));
    if (ref.width != img.width || ref.height != img.height) {
        std::cerr << "pbrt-image: error: '" << a << "' is " << ref.width << " x " << ref.height
                  << " but '" << b << "' is " << img.width << " x " << img.height << "\n";
        return 1;
    }
    double squared = 0, absolute = 0, largest = 0, sumRef = 0;
    size_t n = 0, differing = 0;
    for (size_t i = 0; i < ref.pixels.size(); ++i) {
        bool pixelDiffers = false;
        for (int c = 0; c < 3; ++c) {
            const double d = static_cast<double>(img.pixels[i][c]) - ref.pixels[i][c];
            if (!std::isfinite(d)) {
                std::cerr << "pbrt-image: error: pixel " << i % ref.width << ", " << i / ref.width
                          << " is not finite in one of the images\n";
                return 1;
            }
            squared += d * d;
            absolute += std::abs(d);
            largest = std::max(largest, std::abs(d));
            sumRef += ref.pixels[i][c];
            pixelDiffers = pixelDiffers || d != 0;
            ++n;
        }
        differing += pixelDiffers;
    }
    const double rmse = n ? std::sqrt(squared / static_cast<double>(n)) : 0;
    const double meanRef = n ? sumRef / static_cast<double>(n) : 0;
    const double relative = meanRef != 0 ? rmse / std::abs(meanRef) : 0;
    const double meanAbs = n ? absolute / static_cast<double>(n) : 0;
    if (json) {
        std::printf(
            "{\"rmse\": %.9g, \"relative_rmse\": %.9g, \"mean_abs\": %.9g, "
            "\"max_abs\": %.9g, \"reference_mean\": %.9g, \"pixels\": %zu, "
            "\"pixels_differing\": %zu}\n",
            rmse, relative, meanAbs, largest, meanRef, ref.pixels.size(), differing);
    } else {
        std::printf(
            "rmse %.6g (%.4g%% of the reference mean %.6g), mean |d| %.6g, max |d| %.6g, "
            "%zu of %zu pixels differ\n",
            rmse, 100 * relative, meanRef, meanAbs, largest, differing, ref.pixels.size());
    }
    return 0;
}

int topng(const std::string& in, const std::string& out, double stops) {
    pbrt::RGBImage image = pbrt::readEXR(in);
    const float scale = static_cast<float>(std::exp2(stops));
    for (glm::vec3& p : image.pixels)
        for (int c = 0; c < 3; ++c) p[c] = std::isfinite(p[c]) ? p[c] * scale : 0.0f;
    pbrt::writePNG(out, image);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    auto usage = [](const std::string& why) {
        std::cerr << "pbrt-image: error: " << why << "\n" << kUsage;
        return 2;
    };
    if (args.empty()) return usage("no command given");
    if (args[0] == "--help" || args[0] == "-h") {
        std::cout << kUsage;
        return 0;
    }
    try {
        if (args[0] == "info") {
            if (args.size() != 2) return usage("info takes one image");
            return info(args[1]);
        }
        if (args[0] == "diff") {
            bool json = false;
            double clampTo = 0;
            std::vector<std::string> files;
            for (size_t i = 1; i < args.size(); ++i) {
                if (args[i] == "--json") {
                    json = true;
                } else if (args[i] == "--clamp") {
                    if (i + 1 >= args.size()) return usage("--clamp needs a number");
                    char* end = nullptr;
                    clampTo = std::strtod(args[++i].c_str(), &end);
                    if (*end != 0 || !(clampTo > 0) || !std::isfinite(clampTo))
                        return usage("--clamp needs a positive number, not '" + args[i] + "'");
                } else {
                    files.push_back(args[i]);
                }
            }
            if (files.size() != 2) return usage("diff takes two images");
            return diff(files[0], files[1], json, clampTo);
        }
        if (args[0] == "topng") {
            double stops = 0;
            std::vector<std::string> files;
            for (size_t i = 1; i < args.size(); ++i) {
                if (args[i] == "--exposure") {
                    if (i + 1 >= args.size()) return usage("--exposure needs a number");
                    char* end = nullptr;
                    stops = std::strtod(args[++i].c_str(), &end);
                    if (*end != 0 || !std::isfinite(stops))
                        return usage("--exposure needs a number, not '" + args[i] + "'");
                } else {
                    files.push_back(args[i]);
                }
            }
            if (files.size() != 2) return usage("topng takes an image and an output file");
            return topng(files[0], files[1], stops);
        }
        return usage("unknown command '" + args[0] + "'");
    } catch (const std::exception& e) {
        std::cerr << "pbrt-image: error: " << e.what() << "\n";
        return 1;
    }
}
