// Accelerator "objectlist": the scene as a flat list, every query tests every primitive. No
// acceleration, nothing to build: the seed's choice beside the OpenGL integrators, and an
// independent second implementation to check Embree against on small scenes. Triangles are
// tested in the scene scaled by normalizingScale (core/geometry/mesh.h), as Embree does, so that
// tiny and huge scenes work and power-of-two multiples of a scene give bit-identical answers; a
// ray's tMax >= kRayUnbounded has no end.
// Parameters: see info() below (the table is the only source).
#include <limits>

#include "core/geometry/ray_triangle.h"
#include "core/plugin/plugin.h"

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
            {Capability::RayQueries, Capability::ExactQuadrics, Capability::FlatList},
            {}};
        return kInfo;
    }

    static std::unique_ptr<ObjectListAccelerator> create(const PluginParams& params,
                                                         const CreateContext&) {
        return std::make_unique<ObjectListAccelerator>(params.getBool("exactquadrics"));
    }

    explicit ObjectListAccelerator(bool exactQuadrics) : exactQuadrics_(exactQuadrics) {}

    void build(const Geometry& geometry) override {
        geometry_ = &geometry;
        scale_ = normalizingScale(geometry);
    }

    void occluded(const Ray* rays, size_t count, uint8_t* blocked) const override {
        for (size_t i = 0; i < count; ++i) {
            Hit hit;
            blocked[i] = closest(rays[i], &hit, /*anyHit=*/true) ? 1 : 0;
        }
    }

    bool intersect(const Ray& ray, Hit* hit) const override { return closest(ray, hit, false); }

  private:
    bool closest(const Ray& ray, Hit* hit, bool anyHit) const {
        const float unbounded = std::numeric_limits<float>::infinity();
        Ray scaled = ray;  // in the scaled scene (exact: a power of two)
        scaled.origin = glm::vec3(glm::dvec3(ray.origin) * scale_);
        scaled.tMin = static_cast<float>(ray.tMin * scale_);
        scaled.tMax = ray.tMax >= kRayUnbounded ? unbounded : static_cast<float>(ray.tMax * scale_);
        WatertightRay wr(scaled);
        auto at = [this](const glm::vec3& p) { return glm::vec3(glm::dvec3(p) * scale_); };
        bool found = false;
        for (size_t m = 0; m < geometry_->meshes.size(); ++m) {
            const TriangleMesh& mesh = geometry_->meshes[m];
            if (exactQuadrics_ && mesh.analytic >= 0) continue;
            for (size_t t = 0; t < mesh.triangleCount(); ++t) {
                float tHit;
                if (!intersectTriangle(wr, at(mesh.positions[mesh.indices[3 * t]]),
                                       at(mesh.positions[mesh.indices[3 * t + 1]]),
                                       at(mesh.positions[mesh.indices[3 * t + 2]]), &tHit))
                    continue;
                found = true;
                wr.tMax = tHit;
                *hit = Hit{static_cast<float>(tHit / scale_), static_cast<int>(m), -1,
                           static_cast<int>(t)};
                if (anyHit) return true;
            }
        }
        if (exactQuadrics_) {
            // In world space.
            glm::dvec3 o(ray.origin), d(ray.direction);
            double tMax = found ? hit->t : (ray.tMax >= kRayUnbounded ? unbounded : ray.tMax);
            for (size_t q = 0; q < geometry_->quadrics.size(); ++q) {
                double tHit;
                if (!geometry_->quadrics[q].intersect(o, d, ray.tMin, tMax, &tHit)) continue;
                found = true;
                tMax = tHit;
                *hit = Hit{static_cast<float>(tHit), geometry_->quadrics[q].mesh,
                           static_cast<int>(q), -1};
                if (anyHit) return true;
            }
        }
        return found;
    }

    bool exactQuadrics_;
    const Geometry* geometry_ = nullptr;
    double scale_ = 1;  // normalizingScale of the geometry
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::ObjectListAccelerator)
