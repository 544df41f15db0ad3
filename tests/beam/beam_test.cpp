// The exact (beam-traced) hemicube of src/beam, checked by independent means: the core's exact
// texel weights, Lambert's formula and the solid angle of the occluder computed in 3D without
// any cube face, closed forms (references.h), and invariances.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <string>

#include <glm/geometric.hpp>

#include "beam/beam_tracer.h"
#include "beam/polygon.h"
#include "core/hemicube/hemicube.h"
#include "support/references.h"

namespace pbrt::beam {
namespace {

constexpr double kPi = 3.14159265358979323846;

Polygon2 rect(double x0, double y0, double x1, double y1) {
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// Independent references in 3D, from the eye at the origin: the solid angle of a planar polygon
// (a fan of Van Oosterom-Strackee triangles on the 3D points) and Lambert's formula for its
// cosine integral about `axis`, both on the occluder itself rather than any projection.
double solidAngle3(const std::vector<Vec3>& p) {
    double sum = 0;
    for (size_t k = 1; k + 1 < p.size(); ++k) {
        const Vec3 &a = p[0], &b = p[k], &c = p[k + 1];
        const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
        sum += 2 * std::atan2(glm::dot(a, glm::cross(b, c)), la * lb * lc + glm::dot(a, b) * lc +
                                                                 glm::dot(a, c) * lb +
                                                                 glm::dot(b, c) * la);
    }
    return std::abs(sum);
}
double lambert3(const std::vector<Vec3>& p, const Vec3& axis) {
    double sum = 0;
    for (size_t k = 0; k < p.size(); ++k) {
        const Vec3 a = glm::normalize(p[k]), b = glm::normalize(p[(k + 1) % p.size()]);
        const Vec3 n = glm::cross(a, b);
        sum += std::atan2(glm::length(n), glm::dot(a, b)) * glm::dot(axis, glm::normalize(n));
    }
    return std::abs(0.5 * sum);
}

TriangleMesh meshOf(const std::vector<Vec3>& points, const std::vector<uint32_t>& indices) {
    TriangleMesh m;
    for (const Vec3& p : points) m.positions.emplace_back(p);
    m.indices = indices;
    m.sourceVertexCount = points.size();
    return m;
}

HemicubeFrame localFrame(const Vec3& origin, double spin) {
    HemicubeFrame f =
        *HemicubeFrame::fromView(origin, Vec3(0, 0, 1), Vec3(std::cos(spin), std::sin(spin), 0));
    return f;
}

double sumOfTexels(const ExactHemicube& h, bool cosine) {
    const int R = h.resolution;
    const std::shared_ptr<const HemicubeWeights> held = sharedHemicubeWeights(R);
    const HemicubeWeights& w = *held;
    double sum = 0;
    for (size_t f = 0; f < h.visible.size(); ++f) {
        const CubeFace face = *cubeFaceFromIndex(static_cast<int>(f));
        for (int j = 0; j < R; ++j)
            for (int i = 0; i < R; ++i) {
                const double v = h.visible[f][texelIndex(i, j, R)];
                sum += v * (cosine ? w.cosineWeight(face, i, j)
                                   : (h.global ? w.solidAngle(face, i, j)
                                               : w.localSolidAngle(face, i, j)));
            }
    }
    return cosine ? sum : sum / (h.global ? 4 * kPi : 2 * kPi);
}

// ---------------------------------------------------------------------------------------------
// Polygon integrals against the core's exact texel weights.

TEST(BeamPolygon, SolidAngleOfRectanglesMatchesTheCore) {
    const double cases[][4] = {{-1, -1, 1, 1}, {0.25, -0.5, 0.75, 0.125}, {-1, -1, -0.99, -0.98}};
    for (const auto& c : cases) {
        const double want = planeRectSolidAngle(c[0], c[1], c[2], c[3]);
        EXPECT_NEAR(signedSolidAngle(rect(c[0], c[1], c[2], c[3])), want, 1e-15 * (1 + want));
        Polygon2 reversed = rect(c[0], c[1], c[2], c[3]);
        std::reverse(reversed.begin(), reversed.end());
        EXPECT_NEAR(signedSolidAngle(reversed), -want, 1e-15 * (1 + want));
    }
    EXPECT_NEAR(signedSolidAngle(rect(-1, -1, 1, 1)), 4 * kPi / 6, 1e-15);
}

TEST(BeamPolygon, LambertMatchesTheCoreCosineIntegrals) {
    // About the face's own axis (the +Z face of a local frame).
    EXPECT_NEAR(signedProjectedSolidAngle(rect(-0.3, 0.1, 0.6, 0.9), Vec3(0, 0, 1)),
                planeRectCosineIntegral(-0.3, 0.1, 0.6, 0.9), 1e-15);
    // About an axis in the face plane (a side face): u along x.
    EXPECT_NEAR(signedProjectedSolidAngle(rect(0.2, -0.4, 0.7, 0.5), Vec3(1, 0, 0)),
                sidePlaneRectCosineIntegral(0.2, -0.4, 0.7, 0.5), 1e-15);
    // Hemicube: the five local faces' cosine integrals add up to pi.
    double sum = 0;
    for (int f = 0; f < kLocalFaceCount; ++f) {
        const CubeFaceBasis b = cubeFaceBasis(*cubeFaceFromIndex(f));
        const Vec3 axis(b.sAxis.z, b.tAxis.z, b.forward.z);
        Polygon2 upper = rect(-1, -1, 1, 1);
        Polygon2 clipped;
        clipHalfPlane(upper, axis.x, axis.y, axis.z, clipped);
        sum += signedProjectedSolidAngle(clipped, axis);
    }
    EXPECT_NEAR(sum, kPi, 1e-14);
}

TEST(BeamPolygon, SplittingKeepsEveryIntegral) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 50; ++trial) {
        Polygon2 p;  // a random star-shaped polygon (non-convex)
        const int n = 5 + trial % 9;
        for (int k = 0; k < n; ++k) {
            const double a = 2 * kPi * k / n, r = 0.2 + 0.7 * (u(rng) + 1) / 2;
            p.push_back({0.1 + r * std::cos(a), -0.05 + r * std::sin(a)});
        }
        const double at = 0.6 * u(rng);
        Polygon2 below, above;
        splitAxis(p, trial % 2, at, below, above);
        EXPECT_NEAR(signedArea(below) + signedArea(above), signedArea(p), 1e-15);
        EXPECT_NEAR(signedSolidAngle(below) + signedSolidAngle(above), signedSolidAngle(p), 1e-15);
        const Vec3 axis = glm::normalize(Vec3(u(rng), u(rng), 2));
        EXPECT_NEAR(signedProjectedSolidAngle(below, axis) + signedProjectedSolidAngle(above, axis),
                    signedProjectedSolidAngle(p, axis), 1e-15);
        for (const Point2& q : below) EXPECT_LE((trial % 2 ? q.y : q.x), at);
        for (const Point2& q : above) EXPECT_GE((trial % 2 ? q.y : q.x), at);
    }
}

// ---------------------------------------------------------------------------------------------
// Whole hemicubes.

// A quadrilateral occluder straddling several faces (and the horizon), at every resolution: the
// frame's totals equal the occluder's own solid angle and Lambert's formula computed in 3D,
// and summed over the texels the per-texel coverage gives the same.
TEST(BeamTracer, CoverageOfAPolygonMatchesItsSolidAngleAndLambert) {
    // A planar trapezoid from z = -0.5 to z = 2; above the horizon it is a, b, c, d.
    // Dyadic coordinates: the mesh's float positions hold them exactly.
    const Vec3 a(0.375, -1.25, 0), b(1.75, 0.25, 0), d(-0.625, -0.25, 2);
    const Vec3 c = d + 0.75 * (b - a);
    const Vec3 a2 = a + (a - d) * 0.25, b2 = b + (b - c) * 0.25;  // z = -0.5, on the same lines
    const std::vector<Vec3> above = {a, b, c, d};
    Geometry g;
    g.meshes.push_back(meshOf({a2, b2, c, d}, {0, 1, 2, 0, 2, 3}));
    BeamTracer tracer(g, {});
    const double wantSolid = solidAngle3(above), wantCosine = lambert3(above, Vec3(0, 0, 1));
    for (int R : {2, 4, 6, 16, 50, 128}) {
        for (double spin : {0.0, 0.3, 1.1}) {
            ExactHemicube h = tracer.trace(localFrame(Vec3(0.0), spin), R, Vec3(0, 0, 1));
            EXPECT_NEAR(h.visibleFraction, 1 - wantSolid / (2 * kPi), 1e-13) << R;
            EXPECT_NEAR(h.cosineWeightedVisible, 1 - wantCosine / kPi, 1e-13) << R;
            EXPECT_NEAR(sumOfTexels(h, false), 1 - wantSolid / (2 * kPi), 1e-12) << R;
            EXPECT_GT(h.partialTexels, 0);
        }
    }
}

TEST(BeamTracer, OverlapsCountOnce) {
    // Two identical squares, one shifted: the union, not the sum.
    const double h = 1;
    Geometry g;
    g.meshes.push_back(meshOf({{-0.5, -0.5, h}, {0.5, -0.5, h}, {0.5, 0.5, h}, {-0.5, 0.5, h}},
                              {0, 1, 2, 0, 2, 3, 0, 2, 1}));  // a two-sided copy of a triangle
    g.meshes.push_back(
        meshOf({{0, -0.5, 2 * h}, {1, -0.5, 2 * h}, {1, 0.5, 2 * h}, {0, 0.5, 2 * h}},
               {0, 1, 2, 0, 2, 3}));
    BeamTracer tracer(g, {});
    // The union, seen from the origin: the near square plus the part of the far one (which
    // projects to x in [0, 0.5], y in [-0.25, 0.25] at h) outside it: nothing. So just the near.
    const std::vector<Vec3> near = {{-0.5, -0.5, h}, {0.5, -0.5, h}, {0.5, 0.5, h}, {-0.5, 0.5, h}};
    ExactHemicube e = tracer.trace(localFrame(Vec3(0.0), 0.2), 32, Vec3(0, 0, 1));
    EXPECT_NEAR(e.visibleFraction, 1 - solidAngle3(near) / (2 * kPi), 1e-13);
    EXPECT_NEAR(e.cosineWeightedVisible, 1 - lambert3(near, Vec3(0, 0, 1)) / kPi, 1e-13);
}

// Each texel of the +Z face holds its own piece of a scalene triangle at z = 1: its covered
// fraction is the solid angle of the triangle clipped to the texel (computed here in 3D) over
// the core's texel solid angle. A transposed, mirrored or shifted texel index fails this.
TEST(BeamTracer, EachTexelHoldsItsPieceOfAScaleneTriangle) {
    // World x, y at z = 1; dyadic, so that the mesh's floats hold them exactly.
    const Polygon2 triangle = {{-0.6875, -0.3125}, {0.8125, -0.5625}, {0.09375, 0.875}};
    Geometry g;
    std::vector<Vec3> points;
    for (const Point2& p : triangle) points.emplace_back(p.x, p.y, 1);
    g.meshes.push_back(meshOf(points, {0, 1, 2}));
    // view +z, up +y: the frame is the world's axes; +Z face direction (sc, -tc, 1).
    const HemicubeFrame frame = *HemicubeFrame::fromView(Vec3(0.0), Vec3(0, 0, 1), Vec3(0, 1, 0));
    const int R = 12;
    const ExactHemicube h = BeamTracer(g, {}).trace(frame, R, Vec3(0, 0, 1));
    const int top = cubeFaceIndex(CubeFace::PosZ);
    int partial = 0;
    for (int j = 0; j < R; ++j)
        for (int i = 0; i < R; ++i) {
            const double sc0 = -1 + 2.0 * i / R, sc1 = -1 + 2.0 * (i + 1) / R;
            const double tc0 = -1 + 2.0 * j / R, tc1 = -1 + 2.0 * (j + 1) / R;
            // World x = sc, y = -tc.
            const Polygon2 piece = clipRect(triangle, sc0, -tc1, sc1, -tc0);
            std::vector<Vec3> lifted;
            for (const Point2& p : piece) lifted.emplace_back(p.x, p.y, 1);
            const double want = lifted.size() >= 3
                                    ? solidAngle3(lifted) / planeRectSolidAngle(sc0, tc0, sc1, tc1)
                                    : 0.0;
            EXPECT_NEAR(1 - h.visible[top][texelIndex(i, j, R)], want, 1e-12) << i << "," << j;
            partial += want > 1e-9 && want < 1 - 1e-9;
        }
    EXPECT_GT(partial, 10);
}

TEST(BeamTracer, TexelsWhollyInsideOrOutsideAreExact) {
    // An axis-aligned square on the +Z face covering texels exactly: R = 8, the square spans
    // face coordinates [-0.5, 0.5]^2 at height 1: texels 2..5 are covered exactly, others not.
    Geometry g;
    g.meshes.push_back(meshOf({{-0.5, -0.5, 1}, {0.5, -0.5, 1}, {0.5, 0.5, 1}, {-0.5, 0.5, 1}},
                              {0, 1, 2, 0, 2, 3}));
    BeamTracer tracer(g, {});
    HemicubeFrame frame = *HemicubeFrame::fromView(Vec3(0.0), Vec3(0, 0, 1), Vec3(0, 1, 0));
    ExactHemicube h = tracer.trace(frame, 8, Vec3(0, 0, 1));
    const int top = cubeFaceIndex(CubeFace::PosZ);
    for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) {
            const bool inside = i >= 2 && i < 6 && j >= 2 && j < 6;
            EXPECT_EQ(h.visible[top][texelIndex(i, j, 8)], inside ? 0.0 : 1.0) << i << "," << j;
        }
    EXPECT_EQ(h.partialTexels, 0);
}

TEST(BeamTracer, ClosedFormsAtAnyResolution) {
    struct Case {
        const char* name;
        Geometry geometry;
        Vec3 eye;
        reference::UnoccludedFraction want;
        double tolerance;
    };
    std::vector<Case> cases;
    auto disk = [](double r, double h) {
        Geometry g;
        Quadric q;
        q.kind = Quadric::Kind::Disk;
        q.radius = r;
        q.height = 0;
        q.objectToWorld = translateMatrix(Vec3(0, 0, h));
        q.worldToObject = translateMatrix(Vec3(0, 0, -h));
        g.quadrics.push_back(q);
        return g;
    };
    auto sphere = [](double r, const Vec3& c) {
        Geometry g;
        Quadric q;
        q.radius = r;
        q.zMin = -r;
        q.zMax = r;
        q.objectToWorld = translateMatrix(c);
        q.worldToObject = translateMatrix(-c);
        g.quadrics.push_back(q);
        return g;
    };
    for (double h : {0.5, 1.0, 2.0})
        cases.push_back({"disk", disk(1, h), Vec3(0.0), reference::coaxialDisk(1, h), 1e-12});
    for (double d : {1.0, 2.0, 4.0})
        cases.push_back({"sphere", sphere(0.5, Vec3(0, 0, d)), Vec3(0.0),
                         reference::sphereAbove(0.5, d), 1e-12});
    const double L = 1 << 16;
    for (double wall : {0.5, 1.5}) {
        Geometry g;
        g.meshes.push_back(meshOf({{1, -L, -wall}, {1, L, -wall}, {1, L, wall}, {1, -L, wall}},
                                  {0, 1, 2, 0, 2, 3}));
        cases.push_back({"low wall", g, Vec3(0.0), reference::lowWall(1, wall), 1e-9});
    }
    for (double degrees : {60.0, 120.0}) {
        const double b = degrees * kPi / 180, s = std::sin(b / 2), c = std::cos(b / 2);
        Geometry g;
        g.meshes.push_back(meshOf({{0, -L, 0},
                                   {0, L, 0},
                                   {s * L, L, c * L},
                                   {s * L, -L, c * L},
                                   {-s * L, L, c * L},
                                   {-s * L, -L, c * L}},
                                  {0, 1, 2, 0, 2, 3, 1, 0, 5, 1, 5, 4}));
        cases.push_back({"v-groove", g, Vec3(0, 0, 1.0 / 1024), reference::vGroove(b), 1e-7});
    }
    std::map<std::string, double> worst;
    for (int R : {2, 8, 30, 64, 256}) {
        for (const Case& c : cases) {
            BeamTracer tracer(c.geometry, {});
            ExactHemicube e = tracer.trace(localFrame(c.eye, 0.7), R, Vec3(0, 0, 1));
            double& w = worst[c.name];
            w = std::max({w, std::abs(e.cosineWeightedVisible - c.want.cosineWeighted),
                          std::abs(e.visibleFraction - c.want.unweighted)});
            EXPECT_NEAR(e.cosineWeightedVisible, c.want.cosineWeighted, c.tolerance)
                << c.name << " R " << R;
            EXPECT_NEAR(e.visibleFraction, c.want.unweighted, c.tolerance) << c.name << " R " << R;
            EXPECT_NEAR(sumOfTexels(e, false), c.want.unweighted, c.tolerance + 1e-12)
                << c.name << " R " << R;
        }
    }
    for (const auto& [name, error] : worst)
        std::printf("closed form %-10s largest |error| %.3g\n", name.c_str(), error);
}

TEST(BeamTracer, InsideASphereSeesNothingAndEdgeOnTrianglesNothing) {
    Geometry g;
    Quadric q;
    q.radius = 2;
    q.zMin = -2;
    q.zMax = 2;
    g.quadrics.push_back(q);
    ExactHemicube inside =
        BeamTracer(g, {}).trace(localFrame(Vec3(0.5, 0, 0), 0), 8, Vec3(0, 0, 1));
    EXPECT_EQ(inside.visibleFraction, 0);
    EXPECT_EQ(inside.cosineWeightedVisible, 0);
    for (const auto& face : inside.visible)
        for (double v : face) EXPECT_EQ(v, 0);
    // A fan of triangles around the eye in a plane through it (a mesh vertex's own ring).
    Geometry fan;
    fan.meshes.push_back(
        meshOf({{0, 0, 0}, {1, 0, 0.3}, {0, 1, 0.3}, {-1, 0, -0.3}}, {0, 1, 2, 0, 2, 3}));
    ExactHemicube ring = BeamTracer(fan, {}).trace(localFrame(Vec3(0.0), 0), 16, Vec3(0, 0, 1));
    EXPECT_EQ(ring.visibleFraction, 1);
    EXPECT_EQ(ring.cosineWeightedVisible, 1);
}

TEST(BeamTracer, GlobalFramesCoverTheSphere) {
    // A cube around the eye, open at one face: the open face's solid angle is visible.
    Geometry g;
    const double s = 1;
    std::vector<Vec3> p = {{-s, -s, -s}, {s, -s, -s}, {s, s, -s}, {-s, s, -s},
                           {-s, -s, s},  {s, -s, s},  {s, s, s},  {-s, s, s}};
    // Five faces: all but +z.
    g.meshes.push_back(meshOf(p, {0, 1, 2, 0, 2, 3, 0, 1, 5, 0, 5, 4, 1, 2, 6,
                                  1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7}));
    BeamTracer tracer(g, {});
    HemicubeFrame frame = *HemicubeFrame::global(Vec3(0.1, -0.2, 0.05));
    for (int R : {2, 16}) {
        ExactHemicube h = tracer.trace(frame, R, Vec3(0, 0, 1));
        const std::vector<Vec3> top = {Vec3(-s, -s, s) - frame.origin,
                                       Vec3(s, -s, s) - frame.origin, Vec3(s, s, s) - frame.origin,
                                       Vec3(-s, s, s) - frame.origin};
        EXPECT_NEAR(h.visibleFraction, solidAngle3(top) / (4 * kPi), 1e-13);
        EXPECT_NEAR(h.cosineWeightedVisible, lambert3(top, Vec3(0, 0, 1)) / kPi, 1e-13);
        EXPECT_NEAR(sumOfTexels(h, false), solidAngle3(top) / (4 * kPi), 1e-12);
        // The cosine about another view (every direction through the opening is within 90
        // degrees of it), and about one that cuts through the opening (clamped: Lambert's
        // formula of the part of the opening above the plane normal to the view).
        const Vec3 tilted = glm::normalize(Vec3(0.2, 0.1, 1));
        EXPECT_NEAR(tracer.trace(frame, R, tilted).cosineWeightedVisible,
                    lambert3(top, tilted) / kPi, 1e-13);
        const Vec3 sideways(1, 0, 0);
        const Vec3 e = frame.origin;  // the opening's part with x >= e.x
        const std::vector<Vec3> half = {Vec3(e.x, -s, s) - e, Vec3(s, -s, s) - e, Vec3(s, s, s) - e,
                                        Vec3(e.x, s, s) - e};
        EXPECT_NEAR(tracer.trace(frame, R, sideways).cosineWeightedVisible,
                    lambert3(half, sideways) / kPi, 1e-13);
    }
}

// A random soup of triangles (overlapping, crossing the horizon and the faces' edges, some
// far, some small): the exact totals do not depend on the resolution or on the frame's spin
// about the normal, nor on duplicating the soup with reversed winding; the texels sum to the
// totals; every texel lies in [0, 1].
TEST(BeamTracer, RandomSoupsKeepTheirInvariants) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 4; ++trial) {
        std::vector<Vec3> points;
        std::vector<uint32_t> indices;
        for (int k = 0; k < 60; ++k) {
            const Vec3 centre(3 * u(rng), 3 * u(rng), 2 * u(rng) + 0.5);
            const double size = k % 10 == 0 ? 1e-3 : 0.8 * (u(rng) + 1.2);
            const double far = k % 15 == 0 ? 1e4 : 1;
            for (int v = 0; v < 3; ++v) {
                points.push_back(far * (centre + size * Vec3(u(rng), u(rng), u(rng))));
                indices.push_back(static_cast<uint32_t>(points.size() - 1));
            }
        }
        Geometry once, twice;
        once.meshes.push_back(meshOf(points, indices));
        twice = once;
        std::vector<uint32_t> reversed(indices.rbegin(), indices.rend());
        twice.meshes.push_back(meshOf(points, reversed));
        const BeamTracer a(once, {}), b(twice, {});
        const Vec3 eye(0.1 * u(rng), 0.1 * u(rng), 0);
        const ExactHemicube reference = a.trace(localFrame(eye, 0), 16, Vec3(0, 0, 1));
        EXPECT_GT(reference.partialTexels, 0);
        EXPECT_LT(reference.visibleFraction, 1);
        for (int R : {2, 8, 30, 64}) {
            for (double spin : {0.0, 0.37, 1.3}) {
                for (const BeamTracer* tracer : {&a, &b}) {
                    const ExactHemicube h = tracer->trace(localFrame(eye, spin), R, Vec3(0, 0, 1));
                    EXPECT_NEAR(h.visibleFraction, reference.visibleFraction, 1e-12) << R;
                    EXPECT_NEAR(h.cosineWeightedVisible, reference.cosineWeightedVisible, 1e-12)
                        << R;
                    EXPECT_NEAR(sumOfTexels(h, false), h.visibleFraction, 1e-12) << R;
                    for (const auto& face : h.visible)
                        for (double v : face) {
                            EXPECT_GE(v, 0);
                            EXPECT_LE(v, 1);
                        }
                }
            }
        }
    }
}

// A height field of nx x ny cells over [x0, x1] x [y0, y1] at height z + bump(x, y): one mesh,
// its cells split into two triangles that share their edges.
TriangleMesh heightField(int nx, int ny, double x0, double x1, double y0, double y1,
                         const std::function<double(double, double)>& height) {
    std::vector<Vec3> points;
    std::vector<uint32_t> indices;
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
            const double x = x0 + (x1 - x0) * i / nx, y = y0 + (y1 - y0) * j / ny;
            points.emplace_back(x, y, height(x, y));
        }
    auto at = [&](int i, int j) { return static_cast<uint32_t>(j * (nx + 1) + i); };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            indices.insert(indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            indices.insert(indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return meshOf(points, indices);
}

// Traces a scene with and without occlusion culling from a few eyes near the origin, local and
// global, at several R: the same texels and totals to 1e-12. Returns the most triangles culled
// in one local frame at R = 32.
int64_t expectCullingChangesNothing(const Geometry& scene, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    BeamOptions without;
    without.occlusionCulling = false;
    const BeamTracer culled(scene, {}), whole(scene, without);
    int64_t most = 0;
    for (int trial = 0; trial < 3; ++trial) {
        const Vec3 eye(0.005 * u(rng), 0.005 * u(rng), 0.002 * u(rng));
        for (bool local : {true, false}) {
            HemicubeFrame frame = localFrame(eye, 0.3 * trial);
            frame.local = local;
            for (int R : {4, 16, 32}) {
                const ExactHemicube a = culled.trace(frame, R, Vec3(0.2, 0.1, 1));
                const ExactHemicube b = whole.trace(frame, R, Vec3(0.2, 0.1, 1));
                const std::string where = "trial " + std::to_string(trial) +
                                          (local ? " local" : " global") + " R " +
                                          std::to_string(R);
                EXPECT_EQ(b.culled, 0) << where;
                EXPECT_EQ(a.candidates, b.candidates) << where;
                EXPECT_NEAR(a.visibleFraction, b.visibleFraction, 1e-12) << where;
                EXPECT_NEAR(a.cosineWeightedVisible, b.cosineWeightedVisible, 1e-12) << where;
                double worst = 0;
                for (size_t f = 0; f < a.visible.size(); ++f)
                    for (size_t t = 0; t < a.visible[f].size(); ++t)
                        worst = std::max(worst, std::abs(a.visible[f][t] - b.visible[f][t]));
                EXPECT_LE(worst, 1e-12) << where;
                EXPECT_EQ(a.partialTexels, b.partialTexels) << where;
                if (local && R == 32) most = std::max(most, a.culled);
            }
        }
    }
    return most;
}

// Occlusion culling leaves out only what the union already holds: with and without it, every
// texel and both totals agree to rounding, on sheets that fold, bumps with silhouettes, a far
// layer behind a near one, a closed mesh, a quadric, local and global frames and several R. And
// it does cull: most of a far layer behind a flat near sheet is left out.
TEST(BeamTracer, OcclusionCullingKeepsEveryTexel) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    Geometry scene;
    // A flat near sheet, and a far layer behind it.
    scene.meshes.push_back(
        heightField(12, 12, -0.7, 0.7, -0.7, 0.7, [](double, double) { return 1.0; }));
    const size_t farTriangles = 2 * 40 * 40;
    scene.meshes.push_back(
        heightField(40, 40, -1.5, 1.5, -1.5, 1.5, [](double, double) { return 2.5; }));
    // A bumpy sheet beside it, steep enough to fold over itself as seen from the eye.
    scene.meshes.push_back(heightField(24, 8, 0.4, 2.4, -1.5, -0.3, [&](double x, double y) {
        return 1.2 + 0.35 * std::sin(9 * x) * std::cos(7 * y);
    }));
    // A sheet folded back onto itself along a shared edge (both halves on one side of it, the
    // edge at y = 0.8 on the face), against the open sky, and behind the edge a row of tiny
    // triangles that straddle it: below the edge only they cover anything.
    scene.meshes.push_back(
        meshOf({{-0.5, 0.8, 1.0}, {0.1, 0.8, 1.0}, {-0.2, 1.1, 1.0}, {-0.2, 0.95, 1.15}},
               {0, 1, 2, 1, 0, 3}));
    {
        std::vector<Vec3> points;
        std::vector<uint32_t> indices;
        for (int k = 0; k < 40; ++k) {
            const double x = -0.45 + 0.0125 * k, z = 1.1;
            for (const Vec3& p :
                 {Vec3(x - 0.002, 0.7985, 1), Vec3(x + 0.002, 0.7985, 1), Vec3(x, 0.8015, 1)}) {
                points.push_back(z * p);
                indices.push_back(static_cast<uint32_t>(points.size() - 1));
            }
        }
        scene.meshes.push_back(meshOf(points, indices));
    }
    // A closed mesh: an octahedron subdivided once, at random tilt.
    {
        std::vector<Vec3> points;
        std::vector<uint32_t> indices;
        const Vec3 centre(-1.2, -1.1, 1.8);
        const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const Vec3& a : axes) points.push_back(centre + 0.5 * a);
        const uint32_t faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                      {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
        for (const auto& f : faces) indices.insert(indices.end(), {f[0], f[1], f[2]});
        scene.meshes.push_back(meshOf(points, indices));
    }
    Quadric sphere;
    sphere.kind = Quadric::Kind::Sphere;
    sphere.radius = 0.3;
    sphere.objectToWorld = translateMatrix(Vec3(0.9, 1.0, 1.5));
    scene.quadrics.push_back(sphere);

    const int64_t culledFar = expectCullingChangesNothing(scene, rng);
    // The far layer lies behind the near sheet: all of it but its rim can be left out.
    std::printf("[ exact    ] occlusion culling left out %lld of %zu far-layer triangles\n",
                static_cast<long long>(culledFar), farTriangles);
    EXPECT_GT(culledFar, static_cast<int64_t>(farTriangles / 2));

    // A disk overhead that covers the whole top face and part of each side face, over a far
    // tessellated layer: faces and texels decided by the grid alone.
    Geometry overhead;
    Quadric disk;
    disk.kind = Quadric::Kind::Disk;
    disk.radius = 1;
    disk.objectToWorld = translateMatrix(Vec3(0, 0, 0.5));
    overhead.quadrics.push_back(disk);
    overhead.meshes.push_back(
        heightField(30, 30, -4, 4, -4, 4, [](double x, double y) { return 2 + 0.1 * x * y; }));
    EXPECT_GT(expectCullingChangesNothing(overhead, rng), 0);
}

// Hard cases stay stable: a large triangle 1e-9 above the eye (almost a hemisphere of it), a
// sliver seen nearly edge-on, and the same scene scaled by 2^-40 and 2^40.
TEST(BeamTracer, NearAndGrazingOccludersAndScale) {
    const std::vector<Vec3> near = {{-5, -4, 1e-9}, {6, -3, 1e-9}, {0.5, 7, 1e-9}};
    const std::vector<Vec3> sliver = {{2, -1, 1e-7}, {2, 1, 1e-7}, {2.5, 0, 2e-7}};
    std::vector<ExactHemicube> unscaled;
    for (double scale : {1.0, std::ldexp(1.0, -40), std::ldexp(1.0, 40)}) {
        auto scaled = [scale](std::vector<Vec3> p) {
            for (Vec3& v : p) v *= scale;
            return p;
        };
        int which = 0;
        for (const auto& tri : {near, sliver}) {
            Geometry g;
            g.meshes.push_back(meshOf(scaled(tri), {0, 1, 2}));
            // The reference from the float positions the mesh holds.
            std::vector<Vec3> stored;
            for (const glm::vec3& p : g.meshes[0].positions) stored.emplace_back(p);
            const ExactHemicube h =
                BeamTracer(g, {}).trace(localFrame(Vec3(0.0), 0.2), 32, Vec3(0, 0, 1));
            const double solid = solidAngle3(stored);
            EXPECT_NEAR(h.visibleFraction, 1 - solid / (2 * kPi), 1e-12 + 1e-12 * solid);
            EXPECT_NEAR(h.cosineWeightedVisible, 1 - lambert3(stored, Vec3(0, 0, 1)) / kPi, 1e-12);
            // A power-of-two scale about the eye changes no bit anywhere.
            if (scale == 1.0) {
                unscaled.push_back(h);
            } else {
                const ExactHemicube& u = unscaled[which];
                EXPECT_EQ(h.visibleFraction, u.visibleFraction) << scale;
                EXPECT_EQ(h.cosineWeightedVisible, u.cosineWeightedVisible) << scale;
                EXPECT_EQ(h.visible, u.visible) << scale;
            }
            ++which;
        }
    }
}

// A far, finely tessellated patch crowds one texel with hundreds of disjoint triangles (a
// 16 x 16 grid of them in a corner of a coarse R = 2 texel): the texel is halved below texel size
// (some halves empty) and the union equals the sum of the triangles' own solid angles.
TEST(BeamTracer, CrowdedTexelsAreHalvedBelowATexel) {
    Geometry g;
    std::vector<Vec3> points;
    std::vector<uint32_t> indices;
    double solid = 0;
    const double step = 1.0 / 128;  // dyadic: exact in float
    for (int b = 0; b < 16; ++b)
        for (int a = 0; a < 16; ++a) {
            const double x = 0.125 + a * step, y = 0.125 + b * step;
            const std::vector<Vec3> tri = {
                {x, y, 1}, {x + 0.75 * step, y, 1}, {x, y + 0.5 * step, 1}};
            for (const Vec3& p : tri) {
                points.push_back(p);
                indices.push_back(static_cast<uint32_t>(points.size() - 1));
            }
            solid += solidAngle3(tri);
        }
    g.meshes.push_back(meshOf(points, indices));
    const BeamTracer tracer(g, {});
    for (int R : {2, 4, 64}) {
        const ExactHemicube h = tracer.trace(localFrame(Vec3(0.0), 0), R, Vec3(0, 0, 1));
        EXPECT_NEAR(h.visibleFraction, 1 - solid / (2 * kPi), 1e-14) << R;
        EXPECT_NEAR(sumOfTexels(h, false), 1 - solid / (2 * kPi), 1e-13) << R;
    }
}

// The outline of a quadric is a regular n-gon kept at the disk's area or the sphere's solid
// angle: what is left falls as n^-4 (16 times per doubling), a disk seen from its axis and a
// sphere tilted 40 degrees off the normal (whose solid angle is then exact at any n).
TEST(BeamTracer, QuadricOutlinesConvergeAsTheFourthPower) {
    const HemicubeFrame frame = *HemicubeFrame::fromView(Vec3(0.0), Vec3(0, 0, 1), Vec3(0, 1, 0));
    Geometry disk, sphere;
    Quadric d;
    d.kind = Quadric::Kind::Disk;
    d.radius = 1;
    d.objectToWorld = translateMatrix(Vec3(0, 0, 1));
    d.worldToObject = translateMatrix(Vec3(0, 0, -1));
    disk.quadrics.push_back(d);
    const double tilt = 40 * kPi / 180, q = 0.5 / 1.5;
    const Vec3 centre(1.5 * std::sin(tilt), 0, 1.5 * std::cos(tilt));
    Quadric s;
    s.radius = 0.5;
    s.zMin = -0.5;
    s.zMax = 0.5;
    s.objectToWorld = translateMatrix(centre);
    s.worldToObject = translateMatrix(-centre);
    sphere.quadrics.push_back(s);
    const reference::UnoccludedFraction diskWant = reference::coaxialDisk(1, 1);
    double previousDisk = 0, previousSphere = 0;
    for (int n : {32, 64, 128}) {
        BeamOptions options;
        options.quadricSegments = n;
        const ExactHemicube a = BeamTracer(disk, options).trace(frame, 16, Vec3(0, 0, 1));
        const ExactHemicube b = BeamTracer(sphere, options).trace(frame, 16, Vec3(0, 0, 1));
        const double diskError = std::abs(a.cosineWeightedVisible - diskWant.cosineWeighted);
        const double sphereError = std::abs(b.cosineWeightedVisible - (1 - q * q * std::cos(tilt)));
        EXPECT_NEAR(b.visibleFraction, std::sqrt(1 - q * q), 1e-14) << n;
        if (previousDisk > 0) {
            EXPECT_NEAR(previousDisk / diskError, 16, 1.5) << n;
            EXPECT_NEAR(previousSphere / sphereError, 16, 1.5) << n;
        }
        std::printf("quadric outline n = %3d: disk cosine error %.3g, tilted sphere %.3g\n", n,
                    diskError, sphereError);
        previousDisk = diskError;
        previousSphere = sphereError;
    }
    // The rows of docs/exact.md's table (bench/hard_cases.py reads them), printed and not
    // asserted: by 4096 sides what is left is rounding.
    for (int n : {16, 64, 256, 1024, 4096}) {
        BeamOptions options;
        options.quadricSegments = n;
        const ExactHemicube a = BeamTracer(disk, options).trace(frame, 16, Vec3(0, 0, 1));
        const ExactHemicube b = BeamTracer(sphere, options).trace(frame, 16, Vec3(0, 0, 1));
        std::printf(
            "[ exact    ] quadric outline table n = %d: disk cosine error %.3g, tilted "
            "sphere %.3g\n",
            n, std::abs(a.cosineWeightedVisible - diskWant.cosineWeighted),
            std::abs(b.cosineWeightedVisible - (1 - q * q * std::cos(tilt))));
    }
}

TEST(BeamTracer, SphereOutlineKeepsTheSolidAngle) {
    for (int n : {8, 64, 4096}) {
        std::vector<Vec3> outline = sphereOutline(Vec3(0.3, 0.2, 3), 1, Vec3(0.0), n);
        ASSERT_EQ(outline.size(), static_cast<size_t>(n));
        const double q = 1 / glm::length(Vec3(0.3, 0.2, 3));
        EXPECT_NEAR(solidAngle3(outline), 2 * kPi * (1 - std::sqrt(1 - q * q)), 1e-13) << n;
    }
    EXPECT_TRUE(sphereOutline(Vec3(0, 0, 1), 1, Vec3(0.0), 64).empty());  // on the surface
}

}  // namespace
}  // namespace pbrt::beam
