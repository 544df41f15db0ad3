// pbrt-image: looks at and compares the images the films write (OpenEXR, PNG).
//
//   pbrt-image info IMAGE                 size, crop window, mean/min/max, non-finite pixels
//   pbrt-image diff [--json] [--clamp MAX] [--max-rmse X] A B
//                                         RMSE, relative RMSE, largest difference; exit 1 above X
//   pbrt-image topng IMAGE OUT.png [--exposure STOPS]
//
// IMAGE, A and B are OpenEXR or PNG files (a PNG's sRGB values decoded to linear, as pbrt wrote
// them). Exit status: 0 success, 1 unreadable or mismatched images or an RMSE above the
// tolerance, 2 usage error.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "cmd/cli_numbers.h"
#include "cmd/cli_usage.h"
#include "core/image/image_io.h"
#include "core/runtime/error.h"

namespace {

constexpr const char* kUsage = R"(usage: pbrt-image COMMAND ...

commands:
  info IMAGE                           size, display window, mean / min / max, non-finite pixels
  diff [--json] [--clamp MAX] [--max-rmse X] A B
                                       root-mean-square error of B against A (per channel,
                                       over every pixel), relative to A's mean, and the largest
                                       difference; A is the reference. --clamp compares values
                                       clamped to [0, MAX] (1: what a PNG shows). Exit 1 when
                                       the RMSE is above X (default 0: identical images)
  topng IMAGE OUT.png [--exposure STOPS]
                                       8-bit sRGB PNG, values times 2^STOPS (-126 to 126),
                                       clamped to [0, 1]
IMAGE, A and B are OpenEXR or PNG files; a PNG's 8-bit sRGB values are decoded to linear
values in [0, 1] (the inverse of what pbrt writes), so compare a PNG with an EXR under
--clamp 1 and allow for 8-bit rounding.
exit status: 0 success, 1 unreadable or mismatched images or an RMSE above --max-rmse,
2 usage error.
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
    const pbrt::RGBImage image = pbrt::readImage(path);
    const Summary s = summarize(image);
    std::printf("%s: %d x %d pixels", path.c_str(), image.width, image.height);
    if (image.displayWidth != image.width || image.displayHeight != image.height)
        std::printf(" at (%d, %d) of a %d x %d display window", image.xOffset, image.yOffset,
                    image.displayWidth, image.displayHeight);
    std::printf("\n  mean %.6g  min %.6g  max %.6g  non-finite values %zu\n", s.mean, s.minimum,
                s.maximum, s.nonFinite);
    return s.nonFinite ? 1 : 0;
}

int diff(const std::string& a, const std::string& b, bool json, double clampTo, double maxRmse) {
    pbrt::RGBImage ref = pbrt::readImage(a), img = pbrt::readImage(b);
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
    const bool within = rmse <= maxRmse;
    if (json) {
        std::printf(
            "{\"rmse\": %.9g, \"relative_rmse\": %.9g, \"mean_abs\": %.9g, "
            "\"max_abs\": %.9g, \"reference_mean\": %.9g, \"pixels\": %zu, "
            "\"pixels_differing\": %zu, \"max_rmse\": %.9g, \"within_tolerance\": %s}\n",
            rmse, relative, meanAbs, largest, meanRef, ref.pixels.size(), differing, maxRmse,
            within ? "true" : "false");
    } else {
        std::printf(
            "rmse %.6g (%.4g%% of the reference mean %.6g), mean |d| %.6g, max |d| %.6g, "
            "%zu of %zu pixels differ\n",
            rmse, 100 * relative, meanRef, meanAbs, largest, differing, ref.pixels.size());
        std::printf("%s: rmse %.6g %s --max-rmse %.6g\n",
                    within ? "within tolerance" : "above tolerance", rmse, within ? "<=" : ">",
                    maxRmse);
    }
    return within ? 0 : 1;
}

int topng(const std::string& in, const std::string& out, double stops) {
    pbrt::RGBImage image = pbrt::readImage(in);
    const float scale = static_cast<float>(std::exp2(stops));
    for (glm::vec3& p : image.pixels)
        for (int c = 0; c < 3; ++c) p[c] = std::isfinite(p[c]) ? p[c] * scale : 0.0f;
    pbrt::writePNG(out, image);
    return 0;
}

int run(const std::vector<std::string>& args) {
    using Usage = pbrt::CliUsageError;
    if (args.empty()) throw Usage("no command given");
    if (pbrt::printedCommandHelp(kUsage, "pbrt-image", args[0],
                                 std::vector<std::string>(args.begin() + 1, args.end())))
        return 0;
    if (args[0] == "info") {
        if (args.size() != 2) throw Usage("info takes one image");
        return info(args[1]);
    }
    if (args[0] == "diff") {
        bool json = false;
        double clampTo = 0, maxRmse = 0;
        std::vector<std::string> files;
        for (size_t i = 1; i < args.size(); ++i) {
            auto value = [&](const std::string& option) {
                if (i + 1 >= args.size()) throw Usage("diff: " + option + " needs a number");
                return args[++i];
            };
            if (args[i] == "--json") {
                json = true;
            } else if (args[i] == "--clamp") {
                clampTo = pbrt::parseCliNumber(value("--clamp"), "diff: --clamp", 0,
                                               std::numeric_limits<double>::max(), true);
            } else if (args[i] == "--max-rmse") {
                maxRmse = pbrt::parseCliNumber(value("--max-rmse"), "diff: --max-rmse", 0);
            } else if (args[i].rfind("--", 0) == 0) {
                throw Usage("diff: unknown option '" + args[i] + "'");
            } else {
                files.push_back(args[i]);
            }
        }
        if (files.size() != 2) throw Usage("diff takes two images");
        return diff(files[0], files[1], json, clampTo, maxRmse);
    }
    if (args[0] == "topng") {
        double stops = 0;
        std::vector<std::string> files;
        for (size_t i = 1; i < args.size(); ++i) {
            if (args[i] == "--exposure") {
                if (i + 1 >= args.size()) throw Usage("topng: --exposure needs a number");
                // 2^STOPS stays a normal float.
                stops = pbrt::parseCliNumber(args[++i], "topng: --exposure", -126, 126);
            } else {
                files.push_back(args[i]);
            }
        }
        if (files.size() != 2) throw Usage("topng takes an image and an output file");
        return topng(files[0], files[1], stops);
    }
    throw Usage("unknown command '" + args[0] + "'");
}

}  // namespace

int main(int argc, char** argv) {
    pbrt::setDiagnosticProgramName("pbrt-image");
    std::vector<std::string> args(argv + 1, argv + argc);
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
        std::cout << kUsage;
        return 0;
    }
    try {
        return run(args);
    } catch (const pbrt::CliUsageError& e) {
        std::cerr << "pbrt-image: error: " << e.what() << "\n" << kUsage;
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "pbrt-image: error: " << e.what() << "\n";
        return 1;
    }
}
