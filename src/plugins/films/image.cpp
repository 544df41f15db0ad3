// Film "image": averages the samples of each pixel (box filter) and writes an OpenEXR file.
// Parameters: see info() below (the table is the only source).
#include <cmath>

#include "core/image_io.h"
#include "core/memory.h"
#include "core/plugin.h"

namespace pbrt {

class ImageFilm final : public Film {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Film,
            "image",
            "Averages the samples in each pixel; writes an RGB float OpenEXR image (or an 8-bit "
            "sRGB PNG when the file name ends in .png).",
            {{"integer", "xresolution", "640", "image width in pixels"},
             {"integer", "yresolution", "480", "image height in pixels"},
             {"float", "cropwindow", "0 1 0 1",
              "xmin xmax ymin ymax, fractions of the image to render"},
             {"string", "filename", "pbrt.exr",
              "output path (relative to the working directory); .png writes PNG; a "
              "sequence inserts .<frame> before the extension"},
             {"integer", "writefrequency", "", "pbrt-v2 progressive writes; ignored"},
             {"bool", "premultiplyalpha", "", "pbrt-v2; ignored (no alpha channel)"},
             {"bool", "display", "", "pbrt-v2 display window; ignored"}},
            {"image-output"},
            {}};
        return kInfo;
    }

    static std::unique_ptr<ImageFilm> create(const PluginParams& params, const CreateContext&) {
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
        for (const char* ignored : {"writefrequency", "premultiplyalpha", "display"})
            params.raw().markUsed(ignored);
        std::string filename = params.getString("filename");
        if (filename.empty()) params.fail("filename", "'string filename' must not be empty");

        ImageGeometry g;
        g.xResolution = xres;
        g.yResolution = yres;
        g.x0 = static_cast<int>(std::ceil(xres * crop[0]));
        g.x1 = std::max(g.x0 + 1, static_cast<int>(std::ceil(xres * crop[1])));
        g.y0 = static_cast<int>(std::ceil(yres * crop[2]));
        g.y1 = std::max(g.y0 + 1, static_cast<int>(std::ceil(yres * crop[3])));
        g.x1 = std::min(g.x1, xres);
        g.y1 = std::min(g.y1, yres);
        // Per pixel of the crop window: 32 bytes to accumulate (a double RGB sum and a count)
        // and 12 for the image written: refused before allocating if it would not fit in memory
        // (65536 x 65536 needs 176 GiB).
        std::string problem = memoryProblem(
            "an image of " + std::to_string(g.x1 - g.x0) + " x " + std::to_string(g.y1 - g.y0) +
                " pixels (44 bytes a pixel)",
            static_cast<uint64_t>(g.x1 - g.x0) * static_cast<uint64_t>(g.y1 - g.y0) * 44);
        if (!problem.empty()) params.fail("xresolution", "image: " + problem);
        return std::make_unique<ImageFilm>(g, filename);
    }

    ImageFilm(ImageGeometry geometry, std::string filename)
        : geometry_(geometry), filename_(std::move(filename)) {}

    ImageGeometry geometry() const override { return geometry_; }

    std::unique_ptr<FilmFrame> beginFrame(const FrameContext& frame) const override {
        return std::make_unique<Frame>(geometry_, insertFileSuffix(filename_, frame.fileSuffix));
    }

    std::vector<std::string> frameFiles(const FrameContext& frame) const override {
        return {insertFileSuffix(filename_, frame.fileSuffix)};
    }

  private:
    class Frame final : public FilmFrame {
      public:
        Frame(const ImageGeometry& g, std::string path) : g_(g), path_(std::move(path)) {
            size_t n = static_cast<size_t>(g.x1 - g.x0) * (g.y1 - g.y0);
            sum_.assign(n, glm::dvec3(0.0));
            count_.assign(n, 0.0);
        }

        void addBlock(const SampleBlock& block, const ValueBlock& values) override {
            for (size_t i = 0; i < block.samples.size(); ++i) {
                int x = static_cast<int>(std::floor(block.samples[i].imageX));
                int y = static_cast<int>(std::floor(block.samples[i].imageY));
                if (x < g_.x0 || x >= g_.x1 || y < g_.y0 || y >= g_.y1) continue;
                size_t index = static_cast<size_t>(y - g_.y0) * (g_.x1 - g_.x0) + (x - g_.x0);
                sum_[index] += glm::dvec3(values.values[i]);
                count_[index] += 1.0;
            }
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
                image.pixels[i] = count_[i] > 0 ? glm::vec3(sum_[i] / count_[i]) : glm::vec3(0.0f);
            writeImage(path_, image);
            return {path_};
        }

      private:
        ImageGeometry g_;
        std::string path_;
        std::vector<glm::dvec3> sum_;
        std::vector<double> count_;
    };

    ImageGeometry geometry_;
    std::string filename_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::ImageFilm)
