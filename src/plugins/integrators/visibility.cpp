// Surface integrator "visibility": occlusion queries only, no shading. A sample is 1 where its
// ray escapes the scene (within maxdistance) and 0 where anything blocks it. The rays of a
// block go to the accelerator together, but for those in a cone of directions that no geometry
// reaches (core/geometry/cone_culler.h): open without a ray, the same bits as traced.
// Parameters: see info() below (the table is the only source).
#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <vector>

#include "core/geometry/cone_culler.h"
#include "core/plugin/plugin.h"
#include "core/plugin/scene.h"
#include "core/runtime/stats.h"

namespace pbrt {

class VisibilityIntegrator final : public BlockIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Integrator,
            "visibility",
            "1 where the ray escapes, 0 where it is blocked: occlusion queries, no shading.",
            {{"float", "maxdistance", "1e30",
              "occluders farther than this along the ray are ignored (ambient occlusion "
              "radius)"},
             {"bool", "cull", "false",
              "decide open without a ray the rays of a face, or of a tile of 8x8 texels, whose "
              "pyramid of directions no geometry reaches (the same maps bit for bit; "
              "--stats counts them as rays_culled). Off by default: proving a pyramid empty "
              "costs more than the rays it saves on the meshes measured (docs/performance.md)"}},
            {Capability::Visibility},
            {{PluginCategory::Accelerator, Capability::RayQueries,
              "use Accelerator \"embree\" or \"objectlist\""}}};
        return kInfo;
    }

    static std::unique_ptr<VisibilityIntegrator> create(const PluginParams& params,
                                                        const CreateContext&) {
        double maxDistance = params.getFloat("maxdistance");
        if (!(maxDistance > 0)) params.fail("maxdistance", "'float maxdistance' must be positive");
        return std::make_unique<VisibilityIntegrator>(
            static_cast<float>(std::min(maxDistance, 1e30)), params.getBool("cull"));
    }

    VisibilityIntegrator(float maxDistance, bool cull) : maxDistance_(maxDistance), cull_(cull) {}

    void preprocess(const Scene& scene, const FrameContext&) override {
        if (cull_)
            std::call_once(cullerMade_,
                           [&] { culler_ = std::make_unique<ConeCuller>(scene.geometry()); });
    }

    void evaluate(const Scene& scene, const FrameContext&, const SampleBlock& block,
                  const RayBlock& rays, ValueBlock& out) const override {
        const size_t n = block.samples.size();
        out.values.assign(n, glm::vec3(0.0f));
        // Usually (no culling, every sample with a ray that maxdistance does not shorten) the
        // rays go to the accelerator as they are, without a copy.
        bool direct = !culler_;
        for (size_t i = 0; i < n && direct; ++i)
            direct = rays.weights[i] != 0.0f && shortened(rays.rays[i]).tMax == rays.rays[i].tMax;
        if (direct) {
            thread_local std::vector<uint8_t> blocked;
            blocked.assign(n, 0);
            if (n > 0) scene.accelerator().occluded(rays.rays.data(), n, blocked.data());
            int64_t hits = 0;
            for (size_t i = 0; i < n; ++i) {
                hits += blocked[i];
                out.values[i] = glm::vec3(blocked[i] ? 0.0f : 1.0f);
            }
            Stats::instance().raysTraced += static_cast<int64_t>(n);
            Stats::instance().raysBlocked += hits;
            return;
        }
        // Otherwise the samples to decide are those with a ray (weight 0: no ray, the value
        // stays 0); of them, the ones in a pyramid that holds no geometry are open without a
        // ray traced, and the rest are gathered and traced.
        thread_local std::vector<uint8_t> open;
        open.assign(n, 0);
        thread_local std::vector<std::vector<uint32_t>> tiles;  // the block's tiles, if made
        tiles.clear();
        const int64_t culled = culler_ ? cullEmptyCones(block, rays, open, tiles) : 0;
        thread_local std::vector<Ray> gathered;
        thread_local std::vector<uint32_t> which;
        gathered.clear();
        which.clear();
        for (size_t i = 0; i < n; ++i) {
            if (rays.weights[i] == 0.0f) continue;
            if (open[i]) {
                out.values[i] = glm::vec3(1.0f);
                continue;
            }
            gathered.push_back(shortened(rays.rays[i]));
            which.push_back(static_cast<uint32_t>(i));
        }
        thread_local std::vector<uint8_t> blocked;
        blocked.assign(gathered.size(), 0);
        if (!gathered.empty())
            scene.accelerator().occluded(gathered.data(), gathered.size(), blocked.data());
        int64_t hits = 0;
        for (size_t k = 0; k < gathered.size(); ++k) {
            hits += blocked[k];
            out.values[which[k]] = glm::vec3(blocked[k] ? 0.0f : 1.0f);
        }
        Stats::instance().raysTraced += static_cast<int64_t>(gathered.size());
        Stats::instance().raysBlocked += hits;
        Stats::instance().raysCulled += culled;
        if (culler_) {
            // The most that culling these tiles could save: the rays of the tiles (or of the
            // whole block, culled as one) whose every ray escapes.
            int64_t inOpenTiles = tiles.empty() ? culled : 0;
            for (const std::vector<uint32_t>& tile : tiles)
                if (std::all_of(tile.begin(), tile.end(),
                                [&](uint32_t i) { return out.values[i].x == 1.0f; }))
                    inOpenTiles += static_cast<int64_t>(tile.size());
            Stats::instance().raysInOpenTiles += inOpenTiles;
        }
    }

  private:
    Ray shortened(Ray r) const {
        r.tMax = std::min(r.tMax, maxDistance_);
        return r;
    }

    // Marks `open` the samples (with a ray) of every tile of kTile x kTile texels whose rays
    // share an origin and whose cone of directions holds no geometry; the whole block is tried
    // as one cone first. Returns how many were marked.
    int64_t cullEmptyCones(const SampleBlock& block, const RayBlock& rays,
                           std::vector<uint8_t>& open,
                           std::vector<std::vector<uint32_t>>& tiles) const {
        constexpr int kTile = 8;
        const size_t n = block.samples.size();
        if (n == 0) return 0;
        thread_local std::vector<uint32_t> members;
        thread_local std::vector<const Ray*> tileRays;
        // The pyramid's sides follow the texel rows: `across` is the direction from the tile's
        // first ray towards the one with the largest imageX.
        auto tryCone = [&](const std::vector<uint32_t>& samples) -> int64_t {
            tileRays.clear();
            uint32_t first = samples.front(), right = first;
            for (uint32_t i : samples) {
                tileRays.push_back(&rays.rays[i]);
                if (block.samples[i].imageX > block.samples[right].imageX) right = i;
            }
            const Vec3 across = glm::normalize(Vec3(rays.rays[right].direction)) -
                                glm::normalize(Vec3(rays.rays[first].direction));
            ConeCuller::Pyramid pyramid;
            if (!ConeCuller::boundingPyramid(tileRays.data(), tileRays.size(), across, &pyramid) ||
                !culler_->empty(pyramid))
                return 0;
            for (uint32_t i : samples) open[i] = 1;
            return static_cast<int64_t>(samples.size());
        };
        members.clear();
        int maxX = 0, maxY = 0;
        for (size_t i = 0; i < n; ++i) {
            if (rays.weights[i] == 0.0f) continue;
            members.push_back(static_cast<uint32_t>(i));
            maxX = std::max(maxX, static_cast<int>(block.samples[i].imageX));
            maxY = std::max(maxY, static_cast<int>(block.samples[i].imageY));
        }
        if (members.empty()) return 0;
        const int64_t whole = tryCone(members);
        if (whole > 0) return whole;
        const int tilesX = maxX / kTile + 1, tilesY = maxY / kTile + 1;
        tiles.resize(static_cast<size_t>(tilesX) * tilesY);
        for (auto& t : tiles) t.clear();
        for (uint32_t i : members) {
            const int tx = std::max(0, static_cast<int>(block.samples[i].imageX)) / kTile;
            const int ty = std::max(0, static_cast<int>(block.samples[i].imageY)) / kTile;
            tiles[static_cast<size_t>(ty) * tilesX + tx].push_back(i);
        }
        int64_t culled = 0;
        for (const auto& t : tiles)
            if (!t.empty()) culled += tryCone(t);
        return culled;
    }

    float maxDistance_;
    bool cull_;
    std::once_flag cullerMade_;
    std::unique_ptr<ConeCuller> culler_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::VisibilityIntegrator)
