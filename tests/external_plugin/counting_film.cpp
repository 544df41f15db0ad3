// Film "counting": writes a text file with the number of samples and their mean value.
// Built out of tree by tests/external_plugin/run_test.sh to prove the installed SDK works.
#include <atomic>
#include <fstream>
#include <mutex>

#include "core/plugin/plugin.h"

namespace {

class CountingFilm final : public pbrt::Film {
  public:
    static const pbrt::PluginInfo& info() {
        static const pbrt::PluginInfo kInfo{
            pbrt::PluginCategory::Film,
            "counting",
            "Counts samples and writes their number and mean to a text file.",
            {{"integer", "xresolution", "8", "width"},
             {"integer", "yresolution", "8", "height"},
             {"string", "filename", "counting.txt", "output text file"}},
            {pbrt::Capability::ImageOutput},
            {}};
        return kInfo;
    }
    static std::unique_ptr<CountingFilm> create(const pbrt::PluginParams& p,
                                                const pbrt::CreateContext&) {
        pbrt::ImageGeometry g;
        g.xResolution = g.x1 = p.getInt("xresolution");
        g.yResolution = g.y1 = p.getInt("yresolution");
        return std::make_unique<CountingFilm>(g, p.getString("filename"));
    }
    CountingFilm(pbrt::ImageGeometry g, std::string filename) : g_(g), filename_(filename) {}
    pbrt::ImageGeometry geometry() const override { return g_; }

    std::unique_ptr<pbrt::FilmFrame> beginFrame(const pbrt::FrameContext&) const override {
        struct Frame : pbrt::FilmFrame {
            std::string path;
            std::mutex mutex;
            long count = 0;
            double sum = 0;
            void addBlock(const pbrt::SampleBlock& b, const pbrt::ValueBlock& v) override {
                std::lock_guard<std::mutex> lock(mutex);
                count += static_cast<long>(b.samples.size());
                for (const auto& value : v.values) sum += value.x;
            }
            std::vector<std::string> write() override {
                std::ofstream(path) << "samples " << count << "\nmean " << sum / count << "\n";
                return {path};
            }
        };
        auto f = std::make_unique<Frame>();
        f->path = filename_;
        return f;
    }

  private:
    pbrt::ImageGeometry g_;
    std::string filename_;
};

}  // namespace

PBRT_REGISTER_PLUGIN(CountingFilm)
