// Accelerator "objectlist": the scene as a flat list, every query tests every primitive. No
// acceleration, nothing to build: the seed's choice beside the OpenGL integrators, and an
// independent second implementation to check Embree against on small scenes.
// Parameters: see info() below (the table is the only source).
#include "core/plugin.h"
#include "core/ray_triangle.h"

namespace pbrt {

class ObjectListAccelerator final : public Accelerator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Accelerator,
            "objectlist",
            "A flat list of all primitives, no acceleration (watertight triangle test).",
            {{"bool", "exactquadrics", "true",
              "intersect spheres and disks exactly (false: use their tessellation)"}},
            {"ray-queries", "exact-quadrics", "flat-list"},
            {}};
        return kInfo;
    }

    static std::unique_ptr<ObjectListAccelerator> create(const PluginParams& params,
                                                         const CreateContext&) {
        return std::make_unique<ObjectListAccelerator>(params.getBool("exactquadrics"));
    }

    explicit ObjectListAccelerator(bool exactQuadrics) : exactQuadrics_(exactQuadrics) {}

    void build(const Geometry& geometry) override { geometry_ = &geometry; }

    void occluded(const Ray* rays, size_t count, uint8_t* blocked) const override {
        for (size_t i = 0; i < count; ++i) {
            Hit hit;
            blocked[i] = closest(rays[i], &hit, /*anyHit=*/true) ? 1 : 0;
        }
    }

    bool intersect(const Ray& ray, Hit* hit) const override { return closest(ray, hit, false); }

  private:
    bool closest(const Ray& ray, Hit* hit, bool anyHit) const {
        WatertightRay wr(ray);
        bool found = false;
        for (size_t m = 0; m < geometry_->meshes.size(); ++m) {
            const TriangleMesh& mesh = geometry_->meshes[m];
            if (exactQuadrics_ && mesh.analytic >= 0) continue;
            for (size_t t = 0; t < mesh.triangleCount(); ++t) {
                float tHit;
                if (!intersectTriangle(wr, mesh.positions[mesh.indices[3 * t]],
                                       mesh.positions[mesh.indices[3 * t + 1]],
                                       mesh.positions[mesh.indices[3 * t + 2]], &tHit))
                    continue;
                found = true;
                wr.tMax = tHit;
                *hit = Hit{tHit, static_cast<int>(m), -1, static_cast<int>(t)};
                if (anyHit) return true;
            }
        }
        if (exactQuadrics_) {
            glm::dvec3 o(ray.origin), d(ray.direction);
            for (size_t q = 0; q < geometry_->quadrics.size(); ++q) {
                double tHit;
                if (!geometry_->quadrics[q].intersect(o, d, wr.tMin, wr.tMax, &tHit)) continue;
                found = true;
                wr.tMax = static_cast<float>(tHit);
                *hit = Hit{static_cast<float>(tHit), geometry_->quadrics[q].mesh,
                           static_cast<int>(q), -1};
                if (anyHit) return true;
            }
        }
        return found;
    }

    bool exactQuadrics_;
    const Geometry* geometry_ = nullptr;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::ObjectListAccelerator)
