#include "shading/shading_scene.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "core/geometry/transform.h"
#include "core/plugin/loader.h"

namespace pbrt {

ShadingScene::ShadingScene(const SceneDescription& d, Diagnostics& diag,
                           bool withMaterialsAndLights) {
    default_ = defaultMaterial();
    if (withMaterialsAndLights) {
        textures_ = std::make_unique<TextureLibrary>(d, diag);
        const int version = guessPbrtVersion(d);
        for (const MaterialDesc& m : d.materials)
            materials_.push_back(createMaterial(m, *textures_, diag, version));
        ownedLights_ = createLights(d, diag);
        for (const LightDesc& a : d.areaLights)
            areaLightParams_.push_back(areaLightParams(a, diag));
    }
    auto binding = [](const ShapeDesc& s, const Mat4& toWorld) {
        ShapeBinding b;
        b.material = s.material;
        b.areaLight = s.areaLight;
        b.reverseOrientation = s.reverseOrientation;
        b.swapsHandedness = glm::determinant(glm::dmat3(toWorld)) < 0;
        return b;
    };
    for (const ShapeDesc& s : d.shapes) shapes_.push_back(binding(s, s.objectToWorld));
    for (const auto& [name, shapes] : d.objects) {
        std::vector<ShapeBinding>& out = objects_[name];
        for (const ShapeDesc& s : shapes) out.push_back(binding(s, s.objectToWorld));
    }
    for (const InstanceDesc& i : d.instances) {
        instanceObjects_.push_back(i.objectName);
        instanceToWorld_.push_back(i.instanceToWorld);
    }
    for (const auto& light : ownedLights_) lights_.push_back(light.get());
    for (const auto& m : materials_) hasPassThrough_ = hasPassThrough_ || m->passThrough();
}

void ShadingScene::bind(const Geometry& geometry, Diagnostics& diag) {
    geometry_ = &geometry;
    const size_t meshes = geometry.meshes.size();
    meshMaterial_.assign(meshes, default_.get());
    meshLight_.assign(meshes, nullptr);
    meshFlip_.assign(meshes, false);
    quadricFlip_.assign(geometry.quadrics.size(), false);

    auto bindingOf = [&](const ShapeOrigin& origin, bool* swaps) -> const ShapeBinding* {
        if (origin.shapeIndex >= 0 && origin.shapeIndex < static_cast<int>(shapes_.size())) {
            *swaps = shapes_[static_cast<size_t>(origin.shapeIndex)].swapsHandedness;
            return &shapes_[static_cast<size_t>(origin.shapeIndex)];
        }
        if (origin.instanceIndex >= 0 &&
            origin.instanceIndex < static_cast<int>(instanceObjects_.size())) {
            auto it = objects_.find(instanceObjects_[static_cast<size_t>(origin.instanceIndex)]);
            if (it != objects_.end() && origin.objectShapeIndex >= 0 &&
                origin.objectShapeIndex < static_cast<int>(it->second.size())) {
                const ShapeBinding& b = it->second[static_cast<size_t>(origin.objectShapeIndex)];
                const bool instanceSwaps =
                    glm::determinant(glm::dmat3(
                        instanceToWorld_[static_cast<size_t>(origin.instanceIndex)])) < 0;
                *swaps = b.swapsHandedness != instanceSwaps;
                return &b;
            }
        }
        return nullptr;
    };

    for (size_t q = 0; q < geometry.quadrics.size(); ++q) {
        bool swaps = false;
        const ShapeBinding* b = bindingOf(geometry.quadrics[q].origin, &swaps);
        quadricFlip_[q] = b && b->reverseOrientation;
    }
    for (size_t i = 0; i < meshes; ++i) {
        const TriangleMesh& mesh = geometry.meshes[i];
        bool swaps = false;
        const ShapeBinding* b = bindingOf(mesh.origin, &swaps);
        if (!b) continue;
        meshFlip_[i] = b->reverseOrientation != swaps;
        if (b->material >= 0 && b->material < static_cast<int>(materials_.size()))
            meshMaterial_[i] = materials_[static_cast<size_t>(b->material)].get();
        if (b->areaLight < 0 || b->areaLight >= static_cast<int>(areaLightParams_.size())) continue;
        const AreaLightParams& params = areaLightParams_[static_cast<size_t>(b->areaLight)];
        if (isBlack(params.radiance)) continue;
        auto light = std::make_unique<AreaLight>(params.radiance, params.twoSided);
        light->setSampleCount(params.samples);
        bool bound = false;
        if (mesh.analytic >= 0) {
            const Quadric& q = geometry.quadrics[static_cast<size_t>(mesh.analytic)];
            bound = light->bindQuadric(q, b->reverseOrientation);
            if (!bound) light->projectOnto(q);
        }
        if (!bound) bound = light->bindMesh(mesh, meshFlip_[i]);
        if (!bound) {
            diag.warning(mesh.origin.location, "area light on this '" + mesh.origin.type +
                                                   "' shape has no area; it emits nothing");
            continue;
        }
        meshLight_[i] = light.get();
        lights_.push_back(light.get());
        areaLights_.push_back(std::move(light));
    }
    const Bounds3 bounds = geometry.surfaceBounds();
    if (!bounds.empty()) {
        const glm::dvec3 extent = glm::max(glm::abs(bounds.lower), glm::abs(bounds.upper));
        sceneScale_ = static_cast<float>(std::max(extent.x, std::max(extent.y, extent.z)));
        const glm::vec3 centre(0.5 * (bounds.lower + bounds.upper));
        const float radius = static_cast<float>(0.5 * glm::length(bounds.upper - bounds.lower));
        for (const auto& l : ownedLights_) l->bindScene(centre, radius);
    }
    infinite_.clear();
    for (const Light* l : lights_)
        if (l->isInfinite()) infinite_.push_back(l);
}

float ShadingScene::offsetFor(const glm::vec3& p) const {
    const glm::vec3 a = glm::abs(p);
    return 1e-5f * (std::max(a.x, std::max(a.y, a.z)) + 1e-2f * sceneScale_);
}

Ray ShadingScene::spawn(const SurfacePoint& from, const glm::vec3& w) const {
    const float side = glm::dot(w, from.ng) >= 0 ? 1.0f : -1.0f;
    Ray r;
    r.origin = from.p + from.ng * (side * offsetFor(from.p));
    r.direction = w;
    r.tMin = 0;
    r.tMax = kRayUnbounded;
    return r;
}

bool ShadingScene::unoccluded(const Scene& scene, const SurfacePoint& from,
                              const LightSample& light, int64_t* rays) const {
    Ray r = spawn(from, light.wi);
    if (!light.atInfinity) {
        const float distance = glm::length(light.point - r.origin);
        r.tMax = distance * (1 - 1e-4f) - offsetFor(light.point);
        if (!(r.tMax > 0)) return true;
    }
    if (!hasPassThrough_) {
        uint8_t blocked = 0;
        scene.accelerator().occluded(&r, 1, &blocked);
        ++*rays;
        return blocked == 0;
    }
    // Interfaces ("interface", "none") do not block light: look for a real surface instead.
    SurfacePoint hit;
    return !intersect(scene, r, &hit, rays);
}

const Material& ShadingScene::materialOfMesh(int mesh) const {
    if (mesh >= 0 && static_cast<size_t>(mesh) < meshMaterial_.size())
        return *meshMaterial_[static_cast<size_t>(mesh)];
    return *default_;
}

RGB ShadingScene::escaped(const glm::vec3& w) const {
    RGB sum(0.0f);
    for (const Light* l : infinite_) sum += l->escaped(w);
    return sum;
}

bool ShadingScene::intersect(const Scene& scene, Ray ray, SurfacePoint* out, int64_t* rays) const {
    const Geometry& g = *geometry_;
    for (int passes = 0; passes < 64; ++passes) {
        Hit hit;
        ++*rays;
        if (!scene.accelerator().intersect(ray, &hit)) return false;
        if (hit.mesh < 0 && hit.quadric < 0) return false;
        SurfacePoint& sp = *out;
        const glm::dvec3 o(ray.origin), d(ray.direction);
        sp.t = hit.t;
        int meshIndex = hit.mesh;
        if (hit.quadric >= 0) {
            const Quadric& q = g.quadrics[static_cast<size_t>(hit.quadric)];
            glm::dvec3 p = o + static_cast<double>(hit.t) * d;
            glm::dvec3 local = transformPoint(q.worldToObject, p);
            // Back onto the exact surface: o + t d carries the error of t times the distance,
            // which the spawn offset would not cover for a small shape seen from afar.
            if (q.kind == Quadric::Kind::Sphere) {
                const double len = glm::length(local);
                if (len > 0) local *= q.radius / len;
            } else {
                local.z = q.height;
            }
            p = transformPoint(q.objectToWorld, local);
            glm::dvec3 nLocal(0, 0, 1);
            const double phiRaw = std::atan2(local.y, local.x);
            const double phi = phiRaw < 0 ? phiRaw + 2 * M_PI : phiRaw;
            if (q.kind == Quadric::Kind::Sphere) {
                nLocal = local;
                const double thetaMin = std::acos(std::clamp(q.zMin / q.radius, -1.0, 1.0));
                const double thetaMax = std::acos(std::clamp(q.zMax / q.radius, -1.0, 1.0));
                const double theta = std::acos(std::clamp(local.z / glm::length(local), -1.0, 1.0));
                sp.uv = glm::vec2(static_cast<float>(phi / q.phiMax),
                                  static_cast<float>((theta - thetaMin) / (thetaMax - thetaMin)));
            } else {
                const double r = std::sqrt(local.x * local.x + local.y * local.y);
                sp.uv = glm::vec2(
                    static_cast<float>(phi / q.phiMax),
                    static_cast<float>((q.radius - r) / std::max(q.radius - q.innerRadius, 1e-30)));
            }
            glm::vec3 n(glm::normalize(transformNormal(q.worldToObject, nLocal)));
            if (quadricFlip_[static_cast<size_t>(hit.quadric)]) n = -n;
            sp.p = glm::vec3(p);
            sp.ng = sp.ns = n;
            meshIndex = q.mesh;
            sp.mesh = q.mesh;
            sp.triangle = -1;
            sp.barycentric = glm::vec3(0.0f);
        } else {
            const TriangleMesh& mesh = g.meshes[static_cast<size_t>(hit.mesh)];
            const size_t t = static_cast<size_t>(hit.triangle);
            const uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1],
                           i2 = mesh.indices[3 * t + 2];
            const glm::dvec3 p0(mesh.positions[i0]), p1(mesh.positions[i1]), p2(mesh.positions[i2]);
            // Barycentrics of the hit (Moller-Trumbore in double, without bounds tests).
            const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
            const glm::dvec3 pv = glm::cross(d, e2);
            const double det = glm::dot(e1, pv);
            double b1 = 1.0 / 3, b2 = 1.0 / 3;
            if (det != 0) {
                const glm::dvec3 tv = o - p0;
                b1 = std::clamp(glm::dot(tv, pv) / det, 0.0, 1.0);
                b2 = std::clamp(glm::dot(d, glm::cross(tv, e1)) / det, 0.0, 1.0 - b1);
            }
            const double b0 = 1 - b1 - b2;
            sp.mesh = hit.mesh;
            sp.triangle = hit.triangle;
            sp.barycentric = glm::vec3(glm::dvec3(b0, b1, b2));
            sp.p = glm::vec3(b0 * p0 + b1 * p1 + b2 * p2);
            glm::dvec3 ng = glm::cross(p0 - p2, p1 - p2);
            const double len = glm::length(ng);
            ng = len > 0 ? ng / len : glm::dvec3(0, 0, 1);
            if (!mesh.normals.empty()) {
                const glm::dvec3 ns = b0 * glm::dvec3(mesh.normals[i0]) +
                                      b1 * glm::dvec3(mesh.normals[i1]) +
                                      b2 * glm::dvec3(mesh.normals[i2]);
                const double nsLen = glm::length(ns);
                if (nsLen > 0 && std::isfinite(nsLen)) {
                    if (glm::dot(ng, ns) < 0) ng = -ng;
                    sp.ns = glm::vec3(ns / nsLen);
                } else {
                    if (meshFlip_[static_cast<size_t>(hit.mesh)]) ng = -ng;
                    sp.ns = glm::vec3(ng);
                }
            } else {
                if (meshFlip_[static_cast<size_t>(hit.mesh)]) ng = -ng;
                sp.ns = glm::vec3(ng);
            }
            sp.ng = glm::vec3(ng);
            if (!mesh.uvs.empty()) {
                sp.uv = glm::vec2(b0 * glm::dvec2(mesh.uvs[i0]) + b1 * glm::dvec2(mesh.uvs[i1]) +
                                  b2 * glm::dvec2(mesh.uvs[i2]));
            } else {
                sp.uv = glm::vec2(static_cast<float>(b1 + b2), static_cast<float>(b2));
            }
        }
        const size_t m = static_cast<size_t>(std::max(meshIndex, 0));
        sp.material = m < meshMaterial_.size() ? meshMaterial_[m] : default_.get();
        sp.areaLight = m < meshLight_.size() ? meshLight_[m] : nullptr;
        if (!sp.material->passThrough()) return true;
        // An interface between media: no surface here; continue beyond it, as far as the ray
        // had left to go.
        const float left = ray.tMax < kRayUnbounded ? ray.tMax - hit.t : kRayUnbounded;
        ray = spawn(sp, ray.direction);
        if (left < kRayUnbounded) {
            if (!(left > 0)) return false;
            ray.tMax = left;
        }
    }
    return false;
}

}  // namespace pbrt
