// Film "image" (pbrt-v1/v2/v3) and, from the same source, "rgb" (pbrt-v4; the compile
// definition PBRT_RGB_FILM picks it): filters the samples with the scene's PixelFilter
// (core/plugin/filter.h) and writes an OpenEXR file (.exr), or a PNG (.png).
// Parameters: see info() below (the table is the only source).
#include <cmath>
#include <limits>
#include <mutex>

#include "core/image/image_io.h"
#include "core/plugin/filter.h"
#include "core/plugin/plugin.h"
#include "core/runtime/memory.h"

#ifdef PBRT_RGB_FILM
#define PBRT_IMAGE_FILM_NAME "rgb"
#define PBRT_IMAGE_FILM_XRES "1280"
#define PBRT_IMAGE_FILM_YRES "720"
#else
#define PBRT_IMAGE_FILM_NAME "image"
#define PBRT_IMAGE_FILM_XRES "640"
#define PBRT_IMAGE_FILM_YRES "480"
#endif

namespace pbrt {

namespace {

#ifdef PBRT_RGB_FILM
constexpr bool kRgbFilm = true;
#else
constexpr bool kRgbFilm = false;
#endif

std::vector<ParamSpec> filmParams() {
    std::vector<ParamSpec> p = {
        {"integer", "xresolution", PBRT_IMAGE_FILM_XRES, "image width in pixels"},
        {"integer", "yresolution", PBRT_IMAGE_FILM_YRES, "image height in pixels"},
        {"float", "cropwindow", "0 1 0 1", "xmin xmax ymin ymax, fractions of the image to render"},
        {"string", "filename", "pbrt.exr",
         "output path (relative to the working directory): .exr writes OpenEXR, .png PNG, any "
         "other extension is an error; its directory must exist; a sequence inserts .<frame> "
         "before the extension"}};
    if (kRgbFilm) {
        const std::vector<ParamSpec> v4 = {
            {"integer", "pixelbounds", "",
             "x0 x1 y0 y1: the pixels to render, instead of cropwindow"},
            {"float", "maxcomponentvalue", "",
             "if given, a sample whose largest component exceeds it is scaled down to it "
             "(as pbrt-v4: keeps its hue), against fireflies"},
            {"float", "iso", "", "sensor sensitivity; accepted and ignored (no sensor model)"},
            {"float", "exposuretime", "", "accepted and ignored (no sensor model)"},
            {"float", "whitebalance", "", "colour temperature; accepted and ignored"},
            {"string", "sensor", "", "camera sensor (cie1931, ...); accepted and ignored"},
            {"bool", "savefp16", "",
             "half-float EXR; accepted and ignored (EXR is written as 32-bit float)"},
            {"string", "colorspace", "", "output colour space; accepted and ignored (sRGB)"},
            {"float", "diagonal", "", "film diagonal in mm; accepted and ignored"}};
        p.insert(p.end(), v4.begin(), v4.end());
    } else {
        const std::vector<ParamSpec> v2 = {
            {"integer", "writefrequency", "", "pbrt-v2 progressive writes; ignored"},
            {"bool", "premultiplyalpha", "", "pbrt-v2; ignored (no alpha channel)"},
            {"bool", "display", "", "pbrt-v2 display window; ignored"}};
        p.insert(p.end(), v2.begin(), v2.end());
    }
    return p;
}

}  // namespace

class ImageFilm final : public Film {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Film,
            PBRT_IMAGE_FILM_NAME,
            "Filters the samples with the scene's PixelFilter (default: each pixel's average); "
            "writes an RGB float OpenEXR image (.exr) or an 8-bit sRGB PNG (.png), as the file "
            "name's extension says.",
            filmParams(),
            {Capability::ImageOutput},
            {},
            "A sample counts towards every pixel whose centre lies within the filter's radius, "
            "with the filter's weight; each pixel is its weighted sum over the sum of its "
            "weights (0 where no sample reached it). Pixels at the edge of a crop window get "
            "only the samples inside it."};
        return kInfo;
    }

    static std::unique_ptr<ImageFilm> create(const PluginParams& params,
                                             const CreateContext& context) {
        int xres = params.getInt("xresolution"), yres = params.getInt("yresolution");
        constexpr int kMax = 1 << 16;
        if (xres < 1 || xres > kMax)
            params.fail("xresolution", "'integer xresolution' must be between 1 and 65536, got " +
                                           std::to_string(xres));
        if (yres < 1 || yres > kMax)
            params.fail("yresolution", "'integer yresolution' must be between 1 and 65536, got " +
                                           std::to_string(yres));
        std::vector<double> crop = params.getFloats("cropwindow");
        if (crop.size() != 4 || !(crop[0] >= 0 && crop[0] < crop[1] && crop[1] <= 1) ||
            !(crop[2] >= 0 && crop[2] < crop[3] && crop[3] <= 1))
            params.fail("cropwindow",
                        "'float cropwindow' needs 4 values xmin xmax ymin ymax "
                        "with 0 <= min < max <= 1");
        const std::vector<const char*> ignored =
            kRgbFilm
                ? std::vector<const char*>{"iso",      "exposuretime", "whitebalance", "sensor",
                                           "savefp16", "colorspace",   "diagonal"}
                : std::vector<const char*>{"writefrequency", "premultiplyalpha", "display"};
        for (const char* name : ignored) params.raw().markUsed(name);
        // Refused before rendering: a long render must not end in a file it cannot write.
        const std::string filename = params.getOutputPath("filename");
        const std::string unwritable = imageExtensionProblem(filename);
        if (!unwritable.empty())
            params.fail("filename", "cannot write '" + filename + "': " + unwritable);

        ImageGeometry g;
        g.xResolution = xres;
        g.yResolution = yres;
        g.x0 = static_cast<int>(std::ceil(xres * crop[0]));
        g.x1 = std::max(g.x0 + 1, static_cast<int>(std::ceil(xres * crop[1])));
        g.y0 = static_cast<int>(std::ceil(yres * crop[2]));
        g.y1 = std::max(g.y0 + 1, static_cast<int>(std::ceil(yres * crop[3])));
        g.x1 = std::min(g.x1, xres);
        g.y1 = std::min(g.y1, yres);

        float maxComponent = std::numeric_limits<float>::infinity();
        if (kRgbFilm) {
            if (params.has("pixelbounds")) {
                std::vector<int> b = params.getInts("pixelbounds");
                if (b.size() != 4)
                    params.fail("pixelbounds", "'integer pixelbounds' needs 4 values x0 x1 y0 y1");
                const int x0 = std::max(b[0], 0), x1 = std::min(b[1], xres);
                const int y0 = std::max(b[2], 0), y1 = std::min(b[3], yres);
                if (x0 >= x1 || y0 >= y1)
                    params.fail("pixelbounds", "'integer pixelbounds' selects no pixel of the " +
                                                   std::to_string(xres) + " x " +
                                                   std::to_string(yres) + " image");
                if (params.has("cropwindow"))
                    context.diagnostics.warning(params.locationOf("cropwindow"),
                                                "film '" + info().name +
                                                    "' is given both 'integer pixelbounds' and "
                                                    "'float cropwindow'; using pixelbounds");
                g.x0 = x0;
                g.x1 = x1;
                g.y0 = y0;
                g.y1 = y1;
            }
            if (params.has("maxcomponentvalue")) {
                const double m = params.getFloat("maxcomponentvalue");
                if (!(m > 0))
                    params.fail("maxcomponentvalue",
                                "'float maxcomponentvalue' must be greater than 0");
                maxComponent = static_cast<float>(m);
            }
        }

        // Per pixel of the crop window: 32 bytes to accumulate (a double RGB sum and a weight)
        // and 12 for the image written: refused before allocating if it would not fit in memory
        // (65536 x 65536 needs 176 GiB).
        std::string problem = memoryProblem(
            "an image of " + std::to_string(g.x1 - g.x0) + " x " + std::to_string(g.y1 - g.y0) +
                " pixels (44 bytes a pixel)",
            static_cast<uint64_t>(g.x1 - g.x0) * static_cast<uint64_t>(g.y1 - g.y0) * 44);
        if (!problem.empty()) params.fail("xresolution", "image: " + problem);
        std::shared_ptr<const PixelFilter> filter =
            createPixelFilter(context.scene.pixelFilter, context.diagnostics);
        return std::make_unique<ImageFilm>(g, filename, std::move(filter), maxComponent);
    }

    ImageFilm(ImageGeometry geometry, std::string filename,
              std::shared_ptr<const PixelFilter> filter, float maxComponent)
        : geometry_(geometry),
          filename_(std::move(filename)),
          filter_(std::move(filter)),
          maxComponent_(maxComponent) {}

    ImageGeometry geometry() const override { return geometry_; }

    std::unique_ptr<FilmFrame> beginFrame(const FrameContext& frame) const override {
        return std::make_unique<Frame>(geometry_, insertFileSuffix(filename_, frame.fileSuffix),
                                       filter_, maxComponent_);
    }

    std::vector<std::string> frameFiles(const FrameContext& frame) const override {
        return {insertFileSuffix(filename_, frame.fileSuffix)};
    }

  private:
    class Frame final : public FilmFrame {
      public:
        Frame(const ImageGeometry& g, std::string path, std::shared_ptr<const PixelFilter> filter,
              float maxComponent)
            : g_(g),
              path_(std::move(path)),
              filter_(std::move(filter)),
              maxComponent_(maxComponent),
              width_(g.x1 - g.x0) {
            size_t n = static_cast<size_t>(g.x1 - g.x0) * (g.y1 - g.y0);
            sum_.assign(n, glm::dvec3(0.0));
            weight_.assign(n, 0.0);
            if (!filter_->isPixelBox())
                rowLocks_ = std::make_unique<std::mutex[]>(static_cast<size_t>(g.y1 - g.y0));
        }

        void addBlock(const SampleBlock& block, const ValueBlock& values) override {
            if (filter_->isPixelBox())
                addPixelAverages(block, values);
            else
                addFiltered(block, values);
        }

        std::vector<std::string> write() override {
            RGBImage image;
            image.width = g_.x1 - g_.x0;
            image.height = g_.y1 - g_.y0;
            image.xOffset = g_.x0;
            image.yOffset = g_.y0;
            image.displayWidth = g_.xResolution;
            image.displayHeight = g_.yResolution;
            image.pixels.resize(sum_.size());
            for (size_t i = 0; i < sum_.size(); ++i)
                image.pixels[i] =
                    weight_[i] != 0 ? glm::vec3(sum_[i] / weight_[i]) : glm::vec3(0.0f);
            writeImage(path_, image);
            return {path_};
        }

      private:
        glm::vec3 clamped(const glm::vec3& v) const {
            const float m = std::max(v.x, std::max(v.y, v.z));
            return m > maxComponent_ ? v * (maxComponent_ / m) : v;
        }

        // The box of radius 0.5: each sample counts once, in the pixel it falls in. Blocks
        // cover disjoint pixels, so no lock is needed.
        void addPixelAverages(const SampleBlock& block, const ValueBlock& values) {
            for (size_t i = 0; i < block.samples.size(); ++i) {
                int x = static_cast<int>(std::floor(block.samples[i].imageX));
                int y = static_cast<int>(std::floor(block.samples[i].imageY));
                if (x < g_.x0 || x >= g_.x1 || y < g_.y0 || y >= g_.y1) continue;
                size_t index = static_cast<size_t>(y - g_.y0) * width_ + (x - g_.x0);
                sum_[index] += glm::dvec3(clamped(values.values[i]));
                weight_[index] += 1.0;
            }
        }

        // Wider filters reach pixels of the neighbouring blocks, which other threads may be
        // filling: the block is accumulated into a local buffer covering its footprint, then
        // added to the image a row at a time, each row under its own lock.
        void addFiltered(const SampleBlock& block, const ValueBlock& values) {
            const float rx = filter_->xRadius(), ry = filter_->yRadius();
            // The footprint: the pixels whose centre is within the radius of some sample.
            float minX = std::numeric_limits<float>::infinity(), maxX = -minX;
            float minY = minX, maxY = -minX;
            for (const CameraSample& s : block.samples) {
                if (!std::isfinite(s.imageX) || !std::isfinite(s.imageY)) continue;
                minX = std::min(minX, s.imageX);
                maxX = std::max(maxX, s.imageX);
                minY = std::min(minY, s.imageY);
                maxY = std::max(maxY, s.imageY);
            }
            if (!(minX <= maxX)) return;
            const int fx0 = std::max(g_.x0, lowPixel(minX, rx));
            const int fx1 = std::min(g_.x1, highPixel(maxX, rx) + 1);
            const int fy0 = std::max(g_.y0, lowPixel(minY, ry));
            const int fy1 = std::min(g_.y1, highPixel(maxY, ry) + 1);
            if (fx0 >= fx1 || fy0 >= fy1) return;
            const int fw = fx1 - fx0;
            std::vector<glm::dvec3> sum(static_cast<size_t>(fw) * (fy1 - fy0), glm::dvec3(0.0));
            std::vector<double> weight(sum.size(), 0.0);
            std::vector<float> wx, wy;
            for (size_t i = 0; i < block.samples.size(); ++i) {
                const CameraSample& s = block.samples[i];
                if (!std::isfinite(s.imageX) || !std::isfinite(s.imageY)) continue;
                const int x0 = std::max(fx0, lowPixel(s.imageX, rx));
                const int x1 = std::min(fx1 - 1, highPixel(s.imageX, rx));
                const int y0 = std::max(fy0, lowPixel(s.imageY, ry));
                const int y1 = std::min(fy1 - 1, highPixel(s.imageY, ry));
                if (x0 > x1 || y0 > y1) continue;
                wx.resize(static_cast<size_t>(x1 - x0 + 1));
                wy.resize(static_cast<size_t>(y1 - y0 + 1));
                for (int x = x0; x <= x1; ++x)
                    wx[x - x0] = filter_->weightX(centreOffset(x, s.imageX));
                for (int y = y0; y <= y1; ++y)
                    wy[y - y0] = filter_->weightY(centreOffset(y, s.imageY));
                const glm::dvec3 v(clamped(values.values[i]));
                for (int y = y0; y <= y1; ++y) {
                    const size_t row = static_cast<size_t>(y - fy0) * fw;
                    for (int x = x0; x <= x1; ++x) {
                        const double w = static_cast<double>(wx[x - x0] * wy[y - y0]);
                        if (w == 0) continue;
                        sum[row + (x - fx0)] += w * v;
                        weight[row + (x - fx0)] += w;
                    }
                }
            }
            for (int y = fy0; y < fy1; ++y) {
                const size_t local = static_cast<size_t>(y - fy0) * fw;
                const size_t global = static_cast<size_t>(y - g_.y0) * width_ + (fx0 - g_.x0);
                std::lock_guard<std::mutex> lock(rowLocks_[y - g_.y0]);
                for (int x = 0; x < fw; ++x) {
                    sum_[global + x] += sum[local + x];
                    weight_[global + x] += weight[local + x];
                }
            }
        }

        // Pixel x's centre is x + 0.5: the pixels within r of position p run from
        // ceil(p - 0.5 - r) to floor(p - 0.5 + r), both included (as pbrt).
        static int lowPixel(float p, float r) {
            return static_cast<int>(std::ceil(static_cast<double>(p) - 0.5 - r));
        }
        static int highPixel(float p, float r) {
            return static_cast<int>(std::floor(static_cast<double>(p) - 0.5 + r));
        }
        static float centreOffset(int pixel, float p) {
            return static_cast<float>(pixel + 0.5 - static_cast<double>(p));
        }

        ImageGeometry g_;
        std::string path_;
        std::shared_ptr<const PixelFilter> filter_;
        float maxComponent_;
        int width_;
        std::vector<glm::dvec3> sum_;
        std::vector<double> weight_;
        std::unique_ptr<std::mutex[]> rowLocks_;  // one per row, for filters wider than a pixel
    };

    ImageGeometry geometry_;
    std::string filename_;
    std::shared_ptr<const PixelFilter> filter_;
    float maxComponent_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::ImageFilm)
