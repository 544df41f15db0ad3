// Accelerator "embree": Intel Embree 3 BVH for triangles, with spheres and disks intersected
// exactly through user geometry. Robust mode (watertight traversal, no cracks where rays pass
// through shared edges) is on by default; the accuracy report measures what it costs.
// Embree sees the scene scaled by normalizingScale (core/geometry/mesh.h), a power of two that
// brings its coordinates to about 1: its float tests multiply three coordinates, which underflow or
// overflow for scenes smaller than about 2^-40 or larger than 2^40, and scaled so, a scene and
// its power-of-two multiples give bit-identical answers. Rays are scaled alike; a ray's
// tMax >= kRayUnbounded has no end.
// Parameters: see info() below (the table is the only source).
#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "core/plugin/plugin.h"

namespace pbrt {

class EmbreeAccelerator final : public Accelerator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Accelerator,
            "embree",
            "Embree 3 BVH; occlusion queries in streams; exact spheres and disks.",
            {{"bool", "robust", "true",
              "robust (watertight) traversal: no leaks through shared edges, a little slower"},
             {"string", "quality", "medium", "BVH build quality: low, medium or high"},
             {"bool", "exactquadrics", "true",
              "intersect spheres and disks exactly (false: use their tessellation)"}},
            {Capability::RayQueries, Capability::ExactQuadrics},
            {}};
        return kInfo;
    }

    static std::unique_ptr<EmbreeAccelerator> create(const PluginParams& params,
                                                     const CreateContext&) {
        std::string quality = params.getString("quality");
        RTCBuildQuality q;
        if (quality == "low")
            q = RTC_BUILD_QUALITY_LOW;
        else if (quality == "medium")
            q = RTC_BUILD_QUALITY_MEDIUM;
        else if (quality == "high")
            q = RTC_BUILD_QUALITY_HIGH;
        else
            params.fail("quality",
                        "'string quality' must be \"low\", \"medium\" or \"high\", "
                        "not \"" +
                            quality + "\"");
        return std::make_unique<EmbreeAccelerator>(params.getBool("robust"), q,
                                                   params.getBool("exactquadrics"));
    }

    EmbreeAccelerator(bool robust, RTCBuildQuality quality, bool exactQuadrics)
        : robust_(robust), quality_(quality), exactQuadrics_(exactQuadrics) {}

    ~EmbreeAccelerator() override {
        if (scene_) rtcReleaseScene(scene_);
        if (device_) rtcReleaseDevice(device_);
    }

    void build(const Geometry& geometry) override {
        geometry_ = &geometry;
        device_ = rtcNewDevice(nullptr);
        if (!device_) throw std::runtime_error("Embree: cannot create a device");
        rtcSetDeviceErrorFunction(device_, &EmbreeAccelerator::onError, this);
        scene_ = rtcNewScene(device_);
        rtcSetSceneFlags(scene_, robust_ ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
        rtcSetSceneBuildQuality(scene_, quality_);
        scale_ = normalizingScale(geometry);

        for (size_t m = 0; m < geometry.meshes.size(); ++m) {
            const TriangleMesh& mesh = geometry.meshes[m];
            if (exactQuadrics_ && mesh.analytic >= 0) continue;
            if (mesh.indices.empty()) continue;
            RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
            auto* vertices = static_cast<float*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                        3 * sizeof(float), mesh.positions.size()));
            auto* indices = static_cast<unsigned*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                        3 * sizeof(unsigned), mesh.triangleCount()));
            if (!vertices || !indices) throwPendingError("allocating geometry buffers");
            for (size_t v = 0; v < mesh.positions.size(); ++v)
                for (int k = 0; k < 3; ++k)
                    vertices[3 * v + k] = static_cast<float>(mesh.positions[v][k] * scale_);
            std::copy(mesh.indices.begin(), mesh.indices.end(), indices);
            attach(g, Target{static_cast<int>(m), -1});
        }
        if (exactQuadrics_) {
            quadricRefs_.resize(geometry.quadrics.size());  // addresses stay fixed from here
            for (size_t q = 0; q < geometry.quadrics.size(); ++q) {
                quadricRefs_[q] = {&geometry.quadrics[q], scale_};
                RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
                rtcSetGeometryUserPrimitiveCount(g, 1);
                rtcSetGeometryUserData(g, &quadricRefs_[q]);
                rtcSetGeometryBoundsFunction(g, &EmbreeAccelerator::quadricBounds, nullptr);
                rtcSetGeometryIntersectFunction(g, &EmbreeAccelerator::quadricIntersect);
                rtcSetGeometryOccludedFunction(g, &EmbreeAccelerator::quadricOccluded);
                attach(g, Target{-1, static_cast<int>(q)});
            }
        }
        rtcCommitScene(scene_);
        throwPendingError("building the BVH");
    }

    void occluded(const Ray* rays, size_t count, uint8_t* blocked) const override {
        constexpr size_t kChunk = 256;
        RTCRay batch[kChunk];
        for (size_t start = 0; start < count; start += kChunk) {
            size_t n = std::min(kChunk, count - start);
            for (size_t i = 0; i < n; ++i) toEmbree(rays[start + i], scale_, batch[i]);
            RTCIntersectContext context;
            rtcInitIntersectContext(&context);
            rtcOccluded1M(scene_, &context, batch, static_cast<unsigned>(n), sizeof(RTCRay));
            for (size_t i = 0; i < n; ++i)
                blocked[start + i] = batch[i].tfar == -std::numeric_limits<float>::infinity();
        }
    }

    bool intersect(const Ray& ray, Hit* hit) const override {
        RTCRayHit rh;
        toEmbree(ray, scale_, rh.ray);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        rtcIntersect1(scene_, &context, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
        const Target& target = targets_[rh.hit.geomID];
        hit->t = static_cast<float>(rh.ray.tfar / scale_);
        hit->mesh = target.mesh;
        hit->quadric = target.quadric;
        hit->triangle = target.mesh >= 0 ? static_cast<int>(rh.hit.primID) : -1;
        if (target.quadric >= 0) hit->mesh = geometry_->quadrics[target.quadric].mesh;
        return true;
    }

  private:
    struct Target {
        int mesh, quadric;
    };
    // What a quadric's user geometry sees: the quadric (world space) and the scene's scale.
    struct QuadricRef {
        const Quadric* quadric = nullptr;
        double scale = 1;
    };

    void attach(RTCGeometry g, Target target) {
        rtcCommitGeometry(g);
        unsigned id = rtcAttachGeometry(scene_, g);
        rtcReleaseGeometry(g);
        if (targets_.size() <= id) targets_.resize(id + 1, Target{-1, -1});
        targets_[id] = target;
        throwPendingError("adding geometry");
    }

    // The ray in the scaled scene: origin and segment times the scale (the direction is unit).
    static void toEmbree(const Ray& r, double scale, RTCRay& e) {
        e.org_x = static_cast<float>(r.origin.x * scale);
        e.org_y = static_cast<float>(r.origin.y * scale);
        e.org_z = static_cast<float>(r.origin.z * scale);
        e.tnear = static_cast<float>(r.tMin * scale);
        e.dir_x = r.direction.x;
        e.dir_y = r.direction.y;
        e.dir_z = r.direction.z;
        e.time = 0;
        e.tfar = r.tMax >= kRayUnbounded ? std::numeric_limits<float>::infinity()
                                         : static_cast<float>(r.tMax * scale);
        e.mask = 0xFFFFFFFFu;
        e.id = 0;
        e.flags = 0;
    }

    // Embree reports errors through this callback; they are rethrown on our side of the API.
    static void onError(void* user, RTCError code, const char* message) {
        auto* self = static_cast<EmbreeAccelerator*>(user);
        std::lock_guard<std::mutex> lock(self->errorMutex_);
        if (self->error_.empty())
            self->error_ = "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                           (message ? message : "");
    }

    void throwPendingError(const char* what) {
        std::lock_guard<std::mutex> lock(errorMutex_);
        if (!error_.empty()) throw std::runtime_error(error_ + " (while " + what + ")");
    }

    static void quadricBounds(const RTCBoundsFunctionArguments* args) {
        const auto* ref = static_cast<const QuadricRef*>(args->geometryUserPtr);
        Bounds3 b = ref->quadric->worldBounds();
        b.lower *= ref->scale;
        b.upper *= ref->scale;
        // Pad by a relative ulp or two so float rounding never culls a true hit.
        glm::dvec3 pad = (glm::abs(b.lower) + glm::abs(b.upper)) * 1e-6 + 1e-12;
        args->bounds_o->lower_x = static_cast<float>(b.lower.x - pad.x);
        args->bounds_o->lower_y = static_cast<float>(b.lower.y - pad.y);
        args->bounds_o->lower_z = static_cast<float>(b.lower.z - pad.z);
        args->bounds_o->upper_x = static_cast<float>(b.upper.x + pad.x);
        args->bounds_o->upper_y = static_cast<float>(b.upper.y + pad.y);
        args->bounds_o->upper_z = static_cast<float>(b.upper.z + pad.z);
    }

    // In world space (the quadric's), back from the scaled scene: exact, a power of two.
    static bool quadricHit(const QuadricRef& q, RTCRayN* ray, unsigned N, unsigned i, double* t) {
        glm::dvec3 o(RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i));
        glm::dvec3 d(RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i));
        const double tNear = RTCRayN_tnear(ray, N, i), tFar = RTCRayN_tfar(ray, N, i);
        if (!q.quadric->intersect(o / q.scale, d, tNear / q.scale, tFar / q.scale, t)) return false;
        *t *= q.scale;
        return true;
    }

    static void quadricIntersect(const RTCIntersectFunctionNArguments* args) {
        const auto* q = static_cast<const QuadricRef*>(args->geometryUserPtr);
        RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
        RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
        for (unsigned i = 0; i < args->N; ++i) {
            if (args->valid[i] == 0) continue;
            double t;
            if (!quadricHit(*q, ray, args->N, i, &t)) continue;
            RTCRayN_tfar(ray, args->N, i) = static_cast<float>(t);
            RTCHitN_Ng_x(hit, args->N, i) = 0;
            RTCHitN_Ng_y(hit, args->N, i) = 0;
            RTCHitN_Ng_z(hit, args->N, i) = 1;
            RTCHitN_u(hit, args->N, i) = 0;
            RTCHitN_v(hit, args->N, i) = 0;
            RTCHitN_primID(hit, args->N, i) = args->primID;
            RTCHitN_geomID(hit, args->N, i) = args->geomID;
            RTCHitN_instID(hit, args->N, i, 0) = args->context->instID[0];
        }
    }

    static void quadricOccluded(const RTCOccludedFunctionNArguments* args) {
        const auto* q = static_cast<const QuadricRef*>(args->geometryUserPtr);
        for (unsigned i = 0; i < args->N; ++i) {
            if (args->valid[i] == 0) continue;
            double t;
            if (quadricHit(*q, args->ray, args->N, i, &t))
                RTCRayN_tfar(args->ray, args->N, i) = -std::numeric_limits<float>::infinity();
        }
    }

    bool robust_;
    RTCBuildQuality quality_;
    bool exactQuadrics_;
    const Geometry* geometry_ = nullptr;
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    std::vector<Target> targets_;
    std::vector<QuadricRef> quadricRefs_;
    double scale_ = 1;  // normalizingScale of the geometry
    std::mutex errorMutex_;
    std::string error_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::EmbreeAccelerator)
