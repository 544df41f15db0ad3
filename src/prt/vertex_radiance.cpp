#include "prt/vertex_radiance.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "core/hemicube/hemicube.h"
#include "core/runtime/parallel.h"
#include "core/runtime/stats.h"
#include "core/vismap/vismap.h"
#include "prt/haar.h"
#include "prt/sh.h"
#include "prt/transfer.h"

namespace pbrt::prt {

std::vector<ParamSpec> relightParamSpecs() {
    return {
        {"integer", "lmax", "4",
         "spherical harmonics: bands 0..lmax, (lmax + 1)^2 coefficients (pbrt-v2); 1 to 11"},
        {"integer", "nsamples", "512",
         "visibility rays per vertex (pbrt-v2): hemicube resolution R = the smallest even R with "
         "3 R^2 >= nsamples"},
        {"integer", "resolution", "",
         "hemicube (sh) or cube map (haar) texels per face side; overrides nsamples (haar: a "
         "power of two)"},
        {"string", "basis", "sh",
         "'sh': diffuse shadowed transfer in spherical harmonics from local hemicubes; 'haar': "
         "Haar wavelets per face of global cube maps (all-frequency shadows)"},
        {"integer", "wavelets", "256", "haar: the lighting's largest coefficients kept"},
        {"float", "rotate", "0 0 0 1",
         "rotation of the environment: degrees and axis (as the Rotate directive)"},
        {"string", "orientation", "auto",
         "vertex normals: 'auto': where a normal's side sees under half of the sky, the other "
         "side is traced too and the side seeing more is kept (normals that point into a "
         "closed surface, as some of prt-teapot's); 'file': as the mesh gives them"},
        {"float", "normaloffset", "9.5367431640625e-07",
         "visibility rays start this far along the vertex normal, in units of the scene's "
         "largest coordinate"},
    };
}

RelightOptions relightOptions(const PluginParams& p) {
    RelightOptions o;
    const std::string basis = p.getString("basis");
    if (basis == "sh")
        o.basis = Basis::Sh;
    else if (basis == "haar")
        o.basis = Basis::Haar;
    else
        p.fail("basis", "'string basis' must be 'sh' or 'haar', not '" + basis + "'");
    const int lmax = p.getInt("lmax");
    if (lmax < 1 || lmax + 1 > kMaxShOrder)
        p.fail("lmax", "'integer lmax' must be between 1 and " + std::to_string(kMaxShOrder - 1) +
                           ", got " + std::to_string(lmax));
    o.order = lmax + 1;
    if (p.has("resolution")) {
        o.resolution = p.getInt("resolution");
    } else {
        const int n = p.getInt("nsamples");
        if (n < 1 || n > 3 * 4096 * 4096)
            p.fail("nsamples", "'integer nsamples' must be between 1 and 50331648");
        int r = 2;
        while (3 * r * r < n) r += 2;
        if (o.basis == Basis::Haar) {
            int power = 2;
            while (6 * power * power < 2 * n) power *= 2;  // half the cube faces the surface
            r = power;
        }
        o.resolution = r;
    }
    const std::string problem = validateHemicubeResolution(o.resolution);
    if (!problem.empty()) p.fail(p.has("resolution") ? "resolution" : "nsamples", problem);
    if (o.basis == Basis::Haar && (o.resolution & (o.resolution - 1)) != 0)
        p.fail("resolution", "'string basis' \"haar\" needs a power-of-two resolution, got " +
                                 std::to_string(o.resolution));
    const int wavelets = p.getInt("wavelets");
    if (wavelets < 1) p.fail("wavelets", "'integer wavelets' must be positive");
    o.wavelets = static_cast<size_t>(wavelets);
    const std::vector<double> rotate = p.getFloats("rotate");
    if (rotate.size() != 4)
        p.fail("rotate", "'float rotate' needs 4 values: degrees and an axis x y z");
    if (rotate[0] != 0) {
        const glm::dvec3 axis(rotate[1], rotate[2], rotate[3]);
        if (!(glm::length(axis) > 0)) p.fail("rotate", "'float rotate': the axis must not be 0");
        o.rotation = rotationMatrix(rotate[0], axis);
    }
    const std::string orientation = p.getString("orientation");
    if (orientation != "auto" && orientation != "file")
        p.fail("orientation",
               "'string orientation' must be 'auto' or 'file', not '" + orientation + "'");
    o.autoOrientation = orientation == "auto";
    o.normalOffset = p.getFloat("normaloffset");
    if (!(o.normalOffset >= 0) || !std::isfinite(o.normalOffset))
        p.fail("normaloffset", "'float normaloffset' must be a finite number >= 0");
    return o;
}

std::optional<Environment> environmentOf(const ShadingScene& shading) {
    for (const Light* light : shading.infiniteLights()) {
        std::optional<EnvironmentData> data = light->environment();
        if (!data) continue;
        Environment env;
        env.scale = glm::dvec3(data->scale);
        env.lightToWorld = data->lightToWorld;
        if (data->texels && !data->texels->empty()) {
            env.latlong.width = data->width;
            env.latlong.height = data->height;
            env.latlong.pixels = *data->texels;
        }
        return env;
    }
    return std::nullopt;
}

namespace {

double largestCoordinate(const Geometry& g) {
    const Bounds3 b = g.surfaceBounds();
    if (b.empty()) return 1;
    const glm::dvec3 e = glm::max(glm::abs(b.lower), glm::abs(b.upper));
    return std::max(e.x, std::max(e.y, e.z));
}

}  // namespace

RelightResult relightVertices(const Scene& scene, const ShadingScene& shading,
                              const Environment& environment, const RelightOptions& o) {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point start = Clock::now();
    const Geometry& g = scene.geometry();
    RelightResult out;
    out.radiance.resize(g.meshes.size());
    out.transfer.resize(g.meshes.size());
    out.albedo.resize(g.meshes.size());

    const double offset = o.normalOffset * largestCoordinate(g);
    const int R = o.resolution;
    std::atomic<int64_t> rays{0}, relit{0}, noNormal{0}, stored{0}, flippedCount{0};
    std::atomic<bool> noDiffuse{false};
    // One parallel loop over every vertex of every mesh (prt-teapot is 2,256 meshes of three
    // vertices: a loop per mesh would run one at a time).
    std::vector<std::vector<glm::dvec3>> allNormals(g.meshes.size());
    std::vector<int64_t> first(g.meshes.size() + 1, 0);
    for (size_t m = 0; m < g.meshes.size(); ++m) {
        const size_t n = g.meshes[m].positions.size();
        allNormals[m] = vertexNormals(g.meshes[m]);
        out.radiance[m].assign(n, glm::vec3(0.0f));
        out.albedo[m].assign(n, glm::vec3(0.0f));
        out.transfer[m].assign(n, VertexTransfer{});
        first[m + 1] = first[m] + static_cast<int64_t>(n);
    }
    {
        parallelFor(first.back(), [&](int64_t flat) {
            const size_t m = static_cast<size_t>(
                std::upper_bound(first.begin(), first.end(), flat) - first.begin() - 1);
            const int64_t v = flat - first[m];
            const TriangleMesh& mesh = g.meshes[m];
            const std::vector<glm::dvec3>& normals = allNormals[m];
            const Material& material = shading.materialOfMesh(static_cast<int>(m));
            const glm::dvec3 fileNormal = normals[static_cast<size_t>(v)];
            if (!(glm::length(fileNormal) > 0)) {
                ++noNormal;
                return;
            }
            const bool local = o.basis == Basis::Sh;
            // Visibility above the side of normal n: the map, and the fraction of traced
            // directions that see the sky.
            auto trace = [&](const glm::dvec3& n, Vismap* map) -> double {
                const glm::dvec3 origin =
                    glm::dvec3(mesh.positions[static_cast<size_t>(v)]) + n * offset;
                std::optional<HemicubeFrame> frame =
                    local ? HemicubeFrame::fromNormal(origin, n) : HemicubeFrame::global(origin);
                if (!frame) return -1;
                *map = makeVismap(local ? VismapFrameType::Local : VismapFrameType::Global,
                                  static_cast<uint32_t>(R), static_cast<uint32_t>(R));
                map->header.position = origin;
                map->header.view = local ? frame->z : n;
                map->header.up = local ? frame->y : glm::dvec3(0, 0, 1);
                map->header.frameIndex = v;
                thread_local std::vector<Ray> batch;
                thread_local std::vector<uint8_t> blocked;
                thread_local std::vector<int64_t> where;
                batch.clear();
                where.clear();
                const int faces = local ? kLocalFaceCount : kCubeFaceCount;
                for (int f = 0; f < faces; ++f) {
                    const CubeFace face = kAllCubeFaces[f];
                    const TexelRange range = local ? localTexelRange(face, R) : fullTexelRange(R);
                    for (int j = range.j0; j < range.j1; ++j)
                        for (int i = range.i0; i < range.i1; ++i) {
                            const glm::dvec3 d = frame->texelDirection(face, i, j, R);
                            // Below the surface a texel weighs nothing: not traced.
                            if (!local && glm::dot(d, n) <= 0) continue;
                            Ray r;
                            r.origin = glm::vec3(origin);
                            r.direction = glm::vec3(d);
                            batch.push_back(r);
                            where.push_back((static_cast<int64_t>(f) * R + j) * R + i);
                        }
                }
                blocked.assign(batch.size(), 0);
                if (!batch.empty())
                    scene.accelerator().occluded(batch.data(), batch.size(), blocked.data());
                rays += static_cast<int64_t>(batch.size());
                size_t open = 0;
                for (size_t k = 0; k < batch.size(); ++k) {
                    const int64_t w = where[k];
                    const int f = static_cast<int>(w / (static_cast<int64_t>(R) * R));
                    const int64_t texel = w % (static_cast<int64_t>(R) * R);
                    map->faces[static_cast<size_t>(f)][static_cast<size_t>(texel)] =
                        blocked[k] ? 0 : 1;
                    open += !blocked[k];
                }
                return batch.empty()
                           ? 0.0
                           : static_cast<double>(open) / static_cast<double>(batch.size());
            };
            glm::dvec3 n = fileNormal;
            Vismap map;
            double sky = trace(n, &map);
            if (sky < 0) {
                ++noNormal;
                return;
            }
            // A normal that points into a closed surface sees (almost) no sky: the other side
            // is tried, and the side that sees more is kept.
            if (o.autoOrientation && sky < 0.5) {
                Vismap flipped;
                const double other = trace(-n, &flipped);
                if (other > sky) {
                    n = -n;
                    map = std::move(flipped);
                    ++flippedCount;
                }
            }
            const std::vector<double> transfer =
                local ? shTransferFromVismap(map, o.order) : haarTransferFromVismap(map, n);
            VertexTransfer& kept = out.transfer[m][static_cast<size_t>(v)];
            for (size_t k = 0; k < transfer.size(); ++k)
                if (local || transfer[k] != 0) {
                    kept.index.push_back(static_cast<uint32_t>(k));
                    kept.value.push_back(static_cast<float>(transfer[k]));
                }
            stored += static_cast<int64_t>(kept.index.size());
            TextureContext at;
            at.p = mesh.positions[static_cast<size_t>(v)];
            if (!mesh.uvs.empty()) at.uv = mesh.uvs[static_cast<size_t>(v)];
            std::optional<RGB> albedo = material.diffuseReflectance(at);
            if (!albedo) {
                noDiffuse = true;
                albedo = RGB(0.5f);
            }
            out.albedo[m][static_cast<size_t>(v)] = *albedo;
            ++relit;
        });
    }
    out.vertices = relit;
    out.verticesWithoutNormal = noNormal;
    out.verticesFlipped = flippedCount;
    out.rays = rays;
    out.materialsWithoutDiffuse = noDiffuse;
    out.transferValuesPerVertex =
        relit > 0 ? static_cast<size_t>(stored / std::max<int64_t>(relit, 1)) : 0;
    Stats::instance().raysTraced += out.rays;
    out.transferSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    const Clock::time_point projectStart = Clock::now();
    out.lighting = lightingCoefficients(environment, o);
    const Clock::time_point relightStart = Clock::now();
    applyLighting(out, out.lighting);
    out.lightingSeconds = std::chrono::duration<double>(relightStart - projectStart).count();
    out.relightSeconds = std::chrono::duration<double>(Clock::now() - relightStart).count();
    return out;
}

RelitScene relightScene(const Scene& scene, const ShadingScene& shading,
                        const RelightOptions& options, const std::string& integrator,
                        const SourceLocation& where, Diagnostics& diag) {
    RelitScene out;
    std::optional<Environment> env = environmentOf(shading);
    if (!env) {
        diag.warning(where, integrator +
                                " relights by the scene's infinite light, and it has none: the "
                                "surfaces are black");
        env = Environment{};
        env->scale = glm::dvec3(0.0);
    }
    if (shading.lights().size() > shading.infiniteLights().size())
        diag.warningOnce("prt-lights", where,
                         integrator +
                             ": only the infinite light is part of the transfer; the "
                             "scene's other lights are left out");
    out.environment = *env;
    out.rotated = *env;
    out.rotated.lightToWorld = options.rotation * env->lightToWorld;
    out.relit = relightVertices(scene, shading, *env, options);
    const RelightResult& r = out.relit;
    if (r.verticesFlipped > 0)
        diag.warning(where, integrator + ": " + std::to_string(r.verticesFlipped) + " of " +
                                std::to_string(r.vertices) +
                                " vertex normals saw under half of the sky, and less than their "
                                "other side does, and were turned ('string orientation' "
                                "\"file\" keeps them as the mesh gives them)");
    if (r.materialsWithoutDiffuse)
        diag.warningOnce("prt-material", where,
                         integrator +
                             ": a material with no diffuse part is relit as a diffuse "
                             "reflectance of 0.5");
    Stats& stats = Stats::instance();
    auto seconds = [](double s) {
        char text[32];
        std::snprintf(text, sizeof text, "%.6f", s);
        return std::string(text);
    };
    stats.setValue("prt_vertices", std::to_string(r.vertices));
    stats.setValue("prt_vertices_flipped", std::to_string(r.verticesFlipped));
    stats.setValue("prt_transfer_values_per_vertex", std::to_string(r.transferValuesPerVertex));
    stats.setValue("prt_transfer_seconds", seconds(r.transferSeconds));
    stats.setValue("prt_lighting_projection_seconds", seconds(r.lightingSeconds));
    return out;
}

std::vector<glm::dvec3> lightingCoefficients(const Environment& environment,
                                             const RelightOptions& o) {
    Environment rotated = environment;
    rotated.lightToWorld = o.rotation * environment.lightToWorld;
    std::vector<glm::dvec3> lighting = o.basis == Basis::Sh
                                           ? shProjectEnvironment(rotated, o.order)
                                           : haarProjectEnvironment(rotated, o.resolution);
    if (o.basis == Basis::Haar) keepLargest(lighting, o.wavelets);
    return lighting;
}

void applyLighting(RelightResult& relit, const std::vector<glm::dvec3>& lighting) {
    std::vector<int64_t> first(relit.transfer.size() + 1, 0);
    for (size_t m = 0; m < relit.transfer.size(); ++m)
        first[m + 1] = first[m] + static_cast<int64_t>(relit.transfer[m].size());
    {
        parallelFor(first.back(), [&](int64_t flat) {
            const size_t m = static_cast<size_t>(
                std::upper_bound(first.begin(), first.end(), flat) - first.begin() - 1);
            const int64_t v = flat - first[m];
            std::vector<glm::vec3>& radiance = relit.radiance[m];
            const VertexTransfer& t = relit.transfer[m][static_cast<size_t>(v)];
            glm::dvec3 sum(0.0);
            for (size_t k = 0; k < t.index.size(); ++k)
                if (t.index[k] < lighting.size())
                    sum += static_cast<double>(t.value[k]) * lighting[t.index[k]];
            radiance[static_cast<size_t>(v)] =
                glm::vec3(glm::dvec3(relit.albedo[m][static_cast<size_t>(v)]) *
                          glm::max(sum, glm::dvec3(0.0)));
        });
    }
}

namespace {

// Closest hit of a ray with one triangle (double precision, no epsilon on t beyond > 0).
bool hitTriangle(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& p0,
                 const glm::dvec3& p1, const glm::dvec3& p2, double* t, double* b1, double* b2) {
    const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
    const glm::dvec3 pv = glm::cross(d, e2);
    const double det = glm::dot(e1, pv);
    if (det == 0) return false;
    const glm::dvec3 tv = o - p0;
    const double u = glm::dot(tv, pv) / det;
    if (u < 0 || u > 1) return false;
    const glm::dvec3 qv = glm::cross(tv, e1);
    const double v = glm::dot(d, qv) / det;
    if (v < 0 || u + v > 1) return false;
    const double tt = glm::dot(e2, qv) / det;
    if (!(tt > 0)) return false;
    *t = tt;
    *b1 = u;
    *b2 = v;
    return true;
}

}  // namespace

glm::vec3 radianceAt(const RelightResult& relit, const Geometry& geometry, const SurfacePoint& hit,
                     const Ray& ray) {
    if (hit.mesh < 0 || static_cast<size_t>(hit.mesh) >= relit.radiance.size())
        return glm::vec3(0.0f);
    const TriangleMesh& mesh = geometry.meshes[static_cast<size_t>(hit.mesh)];
    const std::vector<glm::vec3>& L = relit.radiance[static_cast<size_t>(hit.mesh)];
    auto interpolate = [&](size_t t, const glm::dvec3& b) {
        return glm::vec3(b.x * glm::dvec3(L[mesh.indices[3 * t]]) +
                         b.y * glm::dvec3(L[mesh.indices[3 * t + 1]]) +
                         b.z * glm::dvec3(L[mesh.indices[3 * t + 2]]));
    };
    if (hit.triangle >= 0) return interpolate(static_cast<size_t>(hit.triangle), hit.barycentric);
    // An exact sphere or disk: its tessellation lies just inside it; the triangle the ray
    // crosses there (the nearest), else the tessellation vertex nearest the hit.
    const glm::dvec3 o(ray.origin), d(ray.direction);
    double best = 1e300;
    size_t bestTriangle = SIZE_MAX;
    glm::dvec3 bestB(0.0);
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
        double tt, b1, b2;
        if (hitTriangle(o, d, glm::dvec3(mesh.positions[mesh.indices[3 * t]]),
                        glm::dvec3(mesh.positions[mesh.indices[3 * t + 1]]),
                        glm::dvec3(mesh.positions[mesh.indices[3 * t + 2]]), &tt, &b1, &b2) &&
            tt < best) {
            best = tt;
            bestTriangle = t;
            bestB = glm::dvec3(1 - b1 - b2, b1, b2);
        }
    }
    if (bestTriangle != SIZE_MAX) return interpolate(bestTriangle, bestB);
    double nearest = 1e300;
    glm::vec3 value(0.0f);
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const glm::vec3 e = mesh.positions[v] - hit.p;
        const double d2 = glm::dot(e, e);
        if (d2 < nearest) {
            nearest = d2;
            value = L[v];
        }
    }
    return value;
}

}  // namespace pbrt::prt
