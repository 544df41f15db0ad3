#include "beam/beam_tracer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <polyclipping/clipper.hpp>

#include "beam/occlusion_grid.h"
#include "beam/polygon.h"
#include "core/runtime/parallel.h"

namespace pbrt::beam {

namespace {

constexpr double kTwoPi = 2 * M_PI;

// Triangles whose plane passes this close to the eye (relative to their distance) are seen
// edge-on: they cover no solid angle, and projecting them would divide by nearly zero. The ring
// of triangles around a mesh vertex is among them when the eye is the vertex itself
// (normaloffset 0); with the sequence renderer's default offset the ring lies below the horizon
// or is clipped by it.
constexpr double kEdgeOnTolerance = 1e-12;

// A region whose covered area falls short of its own by at most this (in texels^2, whatever
// the region's size) is wholly covered; a texel covered to within this fraction is covered.
// Larger regions are halved until the rounding of their areas is below it.
constexpr double kFullTolerance = 1e-12;

std::string describe(const Quadric& q) {
    std::string where = q.origin.location.valid() ? q.origin.location.path() + ":" +
                                                        std::to_string(q.origin.location.line)
                                                  : std::string("a shape");
    return where + ": '" + q.origin.type + "'";
}

// The uniform scale of a similarity (rotation, uniform scale, translation); 0 otherwise.
double similarityScale(const Mat4& m) {
    const glm::dmat3 a(m);
    const glm::dmat3 g = glm::transpose(a) * a;
    const double s2 = (g[0][0] + g[1][1] + g[2][2]) / 3;
    if (!(s2 > 0)) return 0;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            if (std::abs(g[c][r] - (r == c ? s2 : 0.0)) > 1e-9 * s2) return 0;
    return std::sqrt(s2);
}

// Solid angle of the regular spherical n-gon whose vertices lie at angle beta from its centre.
double regularPolygonSolidAngle(double beta, int n) {
    const double phi = kTwoPi / n;
    const Vec3 a(0, 0, 1);
    const Vec3 b(std::sin(beta), 0, std::cos(beta));
    const Vec3 c(std::sin(beta) * std::cos(phi), std::sin(beta) * std::sin(phi), std::cos(beta));
    const double triple = glm::dot(a, glm::cross(b, c));
    const double denominator = 1 + glm::dot(a, b) + glm::dot(a, c) + glm::dot(b, c);
    return n * 2 * std::atan2(triple, denominator);
}

// Regions at most this many polygons go to Clipper together: a union's cost grows faster than
// its input (every scan line meets more edges), so crowded regions are halved first.
constexpr size_t kUnionBatch = 16;

// The occlusion grid has about this many cells along a face's side (an integer number per
// texel): fine enough that the far triangles of a finely tessellated mesh fall inside covered
// cells, coarse enough that drawing a near triangle across a face stays cheap.
constexpr int kOcclusionCellsPerFace = 512;
// Faces with fewer candidates than this unite them all: their union is cheap, and drawing the
// grid (and a quadric's outline of thousands of edges on it) would cost more than it saves.
constexpr size_t kCullingMinimumCandidates = 256;

// Whether the triangles (p, q, c) and (p, q, d) lie on opposite sides of their shared edge p-q,
// each clearly (sine of the angle at p above 1e-9): then their union covers both sides of it.
bool oppositeSides(const Point2& p, const Point2& q, const Point2& c, const Point2& d) {
    const double ex = q.x - p.x, ey = q.y - p.y;
    const double cx = c.x - p.x, cy = c.y - p.y, dx = d.x - p.x, dy = d.y - p.y;
    const double sc = ex * cy - ey * cx, sd = ex * dy - ey * dx;
    const double e = std::hypot(ex, ey);
    return std::abs(sc) > 1e-9 * e * std::hypot(cx, cy) &&
           std::abs(sd) > 1e-9 * e * std::hypot(dx, dy) && (sc > 0) != (sd > 0);
}

Polygon2 rect(double x0, double y0, double x1, double y1) {
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// A rectangle of texels [i0, i1) x [j0, j1) and the polygons (texel units) inside it: before
// the union, convex pieces of the projected occluders (they may overlap); after it, pieces of
// the union's contours, outer boundaries and holes (they do not).
struct Region {
    std::vector<Polygon2> pieces;
    int i0, i1, j0, j1;
};

// Splits every piece at the line x = at (axis 0) or y = at (axis 1), appending the non-empty
// parts below and above it.
void splitPieces(const std::vector<Polygon2>& pieces, int axis, double at,
                 std::vector<Polygon2>& lower, std::vector<Polygon2>& upper) {
    Polygon2 below, above;
    for (const Polygon2& p : pieces) {
        splitAxis(p, axis, at, below, above);
        if (!below.empty()) lower.push_back(below);
        if (!above.empty()) upper.push_back(above);
    }
}

// Whether one of the (convex) pieces covers a region of this area, to within kFullTolerance.
bool oneCovers(const std::vector<Polygon2>& pieces, double area) {
    for (const Polygon2& p : pieces)
        if (area - signedArea(p) <= kFullTolerance) return true;
    return false;
}

// Halves a region of more than one texel along the texel line nearest its middle, across its
// longer side, and pushes both halves.
void splitRegion(Region& region, std::vector<Region>& out) {
    const bool alongX = region.i1 - region.i0 >= region.j1 - region.j0;
    const int middle = alongX ? (region.i0 + region.i1) / 2 : (region.j0 + region.j1) / 2;
    Region lower{
        {}, region.i0, alongX ? middle : region.i1, region.j0, alongX ? region.j1 : middle};
    Region upper{
        {}, alongX ? middle : region.i0, region.i1, alongX ? region.j0 : middle, region.j1};
    splitPieces(region.pieces, alongX ? 0 : 1, middle, lower.pieces, upper.pieces);
    region.pieces.clear();
    out.push_back(std::move(lower));
    out.push_back(std::move(upper));
}

struct FaceWork {
    std::vector<uint32_t> candidates;
    std::vector<Polygon2> pieces;
    std::vector<Vec3> clipA, clipB;
};

}  // namespace

std::vector<Vec3> sphereOutline(const Vec3& centre, double radius, const Vec3& eye, int segments) {
    const Vec3 toCentre = centre - eye;
    const double d = glm::length(toCentre);
    if (!(d > radius) || segments < 3) return {};
    const double q = radius / d;
    const double cosAlpha = std::sqrt((1 - q) * (1 + q));
    const double target = kTwoPi * q * q / (1 + cosAlpha);  // 2 pi (1 - cos alpha), stably
    const double alpha = std::asin(q);
    // Between the inscribed n-gon (vertices on the cone) and the circumscribed one.
    double lo = alpha, hi = std::atan(std::tan(alpha) / std::cos(M_PI / segments));
    if (!(hi < M_PI / 2 - 1e-9)) return {};
    for (int k = 0; k < 200 && lo < hi; ++k) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (regularPolygonSolidAngle(mid, segments) < target ? lo : hi) = mid;
    }
    const double spread = std::tan(0.5 * (lo + hi));
    const Vec3 axis = toCentre / d;
    Vec3 u, v;
    orthonormalBasis(axis, &u, &v);
    std::vector<Vec3> outline(static_cast<size_t>(segments));
    for (int k = 0; k < segments; ++k) {
        const double phi = kTwoPi * k / segments;
        outline[k] = axis + spread * (std::cos(phi) * u + std::sin(phi) * v);
    }
    return outline;
}

namespace {
// Whether a quadric is kept exact (a whole sphere or disk under a similarity); the others are
// drawn from their tessellation.
bool keptExact(const Quadric& q) {
    const bool full = q.phiMax >= kTwoPi * (1 - 1e-12);
    const bool whole = q.kind == Quadric::Kind::Sphere ? q.zMin <= -q.radius && q.zMax >= q.radius
                                                       : q.innerRadius <= 0;
    return full && whole && q.radius > 0 && similarityScale(q.objectToWorld) > 0;
}
}  // namespace

BeamTracer::BeamTracer(const Geometry& geometry, const BeamOptions& options)
    : occlusionCulling_(options.occlusionCulling), quadricSegments_(options.quadricSegments) {
    if (quadricSegments_ < 3) throw std::invalid_argument("quadric segments must be at least 3");
    const int n = quadricSegments_;
    // A regular n-gon of this circumradius has the disk's area.
    const double diskScale = std::sqrt((kTwoPi / n) / std::sin(kTwoPi / n));
    std::vector<bool> exact(geometry.quadrics.size(), false);
    for (size_t k = 0; k < geometry.quadrics.size(); ++k) {
        const Quadric& q = geometry.quadrics[k];
        exact[k] = keptExact(q);
        if (!exact[k]) {
            approximations_.push_back(
                describe(q) +
                (similarityScale(q.objectToWorld) > 0
                     ? " is partial (zmin, zmax, phimax or innerradius)"
                     : " is scaled unevenly") +
                ": exact_visibility uses its tessellation, so its outline is a polygon's");
            continue;
        }
        const double scale = similarityScale(q.objectToWorld);
        if (q.kind == Quadric::Kind::Sphere) {
            spheres_.push_back({transformPoint(q.objectToWorld, Vec3(0.0)), q.radius * scale});
            continue;
        }
        std::vector<Vec3> outline(static_cast<size_t>(n));
        for (int k = 0; k < n; ++k) {
            const double phi = kTwoPi * k / n;
            const double r = q.radius * diskScale;
            outline[k] = transformPoint(q.objectToWorld,
                                        Vec3(r * std::cos(phi), r * std::sin(phi), q.height));
        }
        diskOutlines_.push_back(std::move(outline));
    }
    for (const TriangleMesh& mesh : geometry.meshes) {
        if (mesh.analytic >= 0 && static_cast<size_t>(mesh.analytic) < exact.size() &&
            exact[mesh.analytic])
            continue;  // the quadric's outline stands in for its tessellation
        triangles_.reserve(triangles_.size() + mesh.indices.size());
        for (uint32_t index : mesh.indices) triangles_.push_back(mesh.positions[index]);
    }
    bvh_ = TriangleBvh(triangles_);
    if (occlusionCulling_) buildAdjacency();
}

void BeamTracer::buildAdjacency() {
    // Vertices are welded by position, whatever mesh they come from: the projections of equal
    // positions are equal, so two triangles meet exactly along an edge they share.
    struct PositionHash {
        size_t operator()(const std::array<uint32_t, 3>& k) const {
            uint64_t h = 1469598103934665603ull;
            for (uint32_t v : k) h = (h ^ v) * 1099511628211ull;
            return static_cast<size_t>(h);
        }
    };
    std::unordered_map<std::array<uint32_t, 3>, uint32_t, PositionHash> ids;
    ids.reserve(triangles_.size() / 2);
    vertexIds_.resize(triangles_.size());
    for (size_t k = 0; k < triangles_.size(); ++k) {
        std::array<uint32_t, 3> key;
        for (int a = 0; a < 3; ++a) {
            const float v = triangles_[k][a] + 0.0f;  // -0 and +0 are one position
            std::memcpy(&key[a], &v, sizeof v);
        }
        vertexIds_[k] = ids.emplace(key, static_cast<uint32_t>(ids.size())).first->second;
    }
    // An edge joins two triangles when exactly two corners of two different triangles start it.
    std::vector<std::pair<uint64_t, uint32_t>> edges;
    edges.reserve(triangles_.size());
    for (size_t k = 0; k < triangles_.size(); ++k) {
        const size_t next = k - k % 3 + (k + 1) % 3;
        const uint64_t a = vertexIds_[k], b = vertexIds_[next];
        if (a == b) continue;
        edges.emplace_back(std::min(a, b) << 32 | std::max(a, b), static_cast<uint32_t>(k));
    }
    std::sort(edges.begin(), edges.end());
    neighbours_.assign(triangles_.size(), -1);
    for (size_t first = 0; first < edges.size();) {
        size_t last = first;
        while (last < edges.size() && edges[last].first == edges[first].first) ++last;
        const uint32_t c0 = edges[first].second,
                       c1 = edges[first + 1 < last ? first + 1 : first].second;
        if (last - first == 2 && c0 / 3 != c1 / 3) {
            neighbours_[c0] = static_cast<int32_t>(c1 / 3);
            neighbours_[c1] = static_cast<int32_t>(c0 / 3);
        }
        first = last;
    }
}

ExactHemicube BeamTracer::trace(const HemicubeFrame& frame, int resolution,
                                const Vec3& view) const {
    const int R = resolution;
    std::string problem = validateHemicubeResolution(R);
    if (!problem.empty()) throw std::invalid_argument(problem);
    std::shared_ptr<const HemicubeWeights> weights = sharedHemicubeWeights(R);
    ExactHemicube out;
    out.resolution = R;
    out.global = !frame.local;
    const int faceCount = frame.local ? kLocalFaceCount : kCubeFaceCount;
    out.visible.assign(faceCount, std::vector<double>(static_cast<size_t>(R) * R, 0.0));
    const Vec3 eye = frame.origin;

    // Inside a sphere nothing is visible.
    for (const Sphere& s : spheres_)
        if (glm::length(s.centre - eye) <= s.radius) {
            out.visibleFraction = out.cosineWeightedVisible = 0;
            return out;
        }
    // Outlines relative to the eye: the disks' and, from here, the spheres'.
    std::vector<std::vector<Vec3>> outlines;
    for (const std::vector<Vec3>& polygon : diskOutlines_) {
        std::vector<Vec3> relative(polygon.size());
        for (size_t k = 0; k < polygon.size(); ++k) relative[k] = polygon[k] - eye;
        outlines.push_back(std::move(relative));
    }
    for (const Sphere& s : spheres_) {
        std::vector<Vec3> outline = sphereOutline(s.centre, s.radius, eye, quadricSegments_);
        if (outline.empty())
            throw std::runtime_error(
                "exact_visibility: the eye at (" + std::to_string(eye.x) + ", " +
                std::to_string(eye.y) + ", " + std::to_string(eye.z) +
                ") is on the surface of a sphere (its cone of directions is a half-space to "
                "1e-9 rad), where the outline is no polygon");
        outlines.push_back(std::move(outline));
    }

    const double viewLength = glm::length(view);
    if (!frame.local && !(viewLength > 0 && std::isfinite(viewLength)))
        throw std::invalid_argument(
            "exact_visibility: a global frame's view is zero or not finite");
    const Vec3 axisInFrame = frame.local ? Vec3(0, 0, 1) : frame.toFrame(view / viewLength);
    // Integer coordinates: texel units times 2^bits, at most 2^61 (Clipper takes 2^62 - 1).
    int bits = 61;
    while ((int64_t(1) << (61 - bits)) < R) --bits;
    const double toInteger = std::ldexp(1.0, bits), toTexel = std::ldexp(1.0, -bits);

    std::vector<double> blockedSolid(faceCount, 0), blockedCosine(faceCount, 0);
    std::vector<int64_t> candidates(faceCount, 0), polygons(faceCount, 0), culled(faceCount, 0),
        unionVertices(faceCount, 0), partial(faceCount, 0);

    parallelFor(faceCount, [&](int64_t f) {
        const CubeFace face = *cubeFaceFromIndex(static_cast<int>(f));
        const CubeFaceBasis basis = cubeFaceBasis(face);
        const Vec3 forward = frame.toWorld(basis.forward), sAxis = frame.toWorld(basis.sAxis),
                   tAxis = frame.toWorld(basis.tAxis);
        Vec3 planes[5] = {forward - sAxis, forward + sAxis, forward - tAxis, forward + tAxis,
                          frame.z};
        const int planeCount = frame.local && face != CubeFace::PosZ ? 5 : 4;
        const TexelRange range = frame.local ? localTexelRange(face, R) : fullTexelRange(R);
        std::vector<double>& visible = out.visible[f];
        for (int j = range.j0; j < range.j1; ++j)
            for (int i = range.i0; i < range.i1; ++i) visible[texelIndex(i, j, R)] = 1;

        FaceWork work;
        std::optional<OcclusionGrid> grid;
        bvh_.query(eye, planes, planeCount, work.candidates);
        candidates[f] = static_cast<int64_t>(work.candidates.size());
        const double half = 0.5 * R;
        // The polygon (texel units, counter-clockwise) that a 3D polygon relative to the eye
        // covers on the face, clipped to the frustum and the texel range; false when empty.
        auto project = [&](const Vec3* polygon, size_t n, Polygon2& projected) {
            work.clipA.resize(n);
            for (size_t k = 0; k < n; ++k)
                work.clipA[k] = Vec3(glm::dot(sAxis, polygon[k]), glm::dot(tAxis, polygon[k]),
                                     glm::dot(forward, polygon[k]));
            for (int side = 0; side < 4; ++side) {
                clipFrustumSide(work.clipA, side, work.clipB);
                work.clipA.swap(work.clipB);
                if (work.clipA.empty()) return false;
            }
            projected.clear();
            projected.reserve(work.clipA.size());
            for (const Vec3& h : work.clipA) {
                if (!(h.z > 0)) return false;
                projected.push_back({(h.x / h.z + 1) * half, (h.y / h.z + 1) * half});
            }
            projected = clipRect(projected, range.i0, range.j0, range.i1, range.j1);
            const double area = signedArea(projected);
            if (!(area != 0)) return false;
            if (area < 0) std::reverse(projected.begin(), projected.end());
            return true;
        };
        // A triangle relative to the eye, or false when it is seen edge-on.
        auto relative = [&](uint32_t t, Vec3 corners[3]) {
            const size_t first = 3 * static_cast<size_t>(t);
            for (int k = 0; k < 3; ++k) corners[k] = Vec3(triangles_[first + k]) - eye;
        };
        auto facing = [&](uint32_t t, Vec3 corners[3]) {
            relative(t, corners);
            const Vec3 normal = glm::cross(corners[1] - corners[0], corners[2] - corners[0]);
            const double length = glm::length(normal);
            const double reach = std::max(
                {glm::length(corners[0]), glm::length(corners[1]), glm::length(corners[2])});
            return !(!(length > 0) ||
                     std::abs(glm::dot(normal, corners[0])) <= kEdgeOnTolerance * length * reach);
        };
        if (!occlusionCulling_ || work.candidates.size() < kCullingMinimumCandidates) {
            Polygon2 projected;
            for (uint32_t t : work.candidates) {
                Vec3 corners[3];
                if (facing(t, corners) && project(corners, 3, projected))
                    work.pieces.push_back(projected);
            }
            for (const std::vector<Vec3>& outline : outlines)
                if (project(outline.data(), outline.size(), projected))
                    work.pieces.push_back(projected);
        } else {
            // Nearest first, so that the far occluders find the near ones already drawn.
            grid.emplace(range.i0, range.i1, range.j0, range.j1,
                         std::max(1, (kOcclusionCellsPerFace + R - 1) / R));
            std::vector<std::pair<double, uint32_t>> order;
            order.reserve(work.candidates.size());
            for (uint32_t t : work.candidates) {
                Vec3 c[3];
                if (facing(t, c))
                    order.emplace_back(std::min({glm::dot(c[0], c[0]), glm::dot(c[1], c[1]),
                                                 glm::dot(c[2], c[2])}),
                                       t);
            }
            std::sort(order.begin(), order.end());
            auto onRangeBoundary = [&](const Point2& p, const Point2& q) {
                return (p.x == q.x && (p.x == range.i0 || p.x == range.i1)) ||
                       (p.y == q.y && (p.y == range.j0 || p.y == range.j1));
            };
            // A polygon drawn as it is, all of its edges open for good: a quadric's outline, or a
            // triangle cut by the frustum or the horizon (its edges are no longer the mesh's).
            auto keepOpen = [&](const Polygon2& p) {
                grid->addInterior(p);
                for (size_t k = 0; k < p.size(); ++k) {
                    const Point2 &a = p[k], &b = p[(k + 1) % p.size()];
                    if (!onRangeBoundary(a, b)) grid->addEdge(a, b, +1);
                }
            };
            Polygon2 projected;
            for (const std::vector<Vec3>& outline : outlines)
                if (project(outline.data(), outline.size(), projected)) {
                    keepOpen(projected);
                    work.pieces.push_back(projected);
                }
            auto onFace = [&](const Vec3& p) {
                const Vec3 h(glm::dot(sAxis, p), glm::dot(tAxis, p), glm::dot(forward, p));
                return Point2{(h.x / h.z + 1) * half, (h.y / h.z + 1) * half};
            };
            auto same = [](const Point2& a, const Point2& b) { return a.x == b.x && a.y == b.y; };
            std::vector<uint8_t> keptWhole(triangles_.size() / 3, 0);
            for (const auto& [distance, t] : order) {
                (void)distance;
                Vec3 c[3];
                relative(t, c);  // the order holds only triangles not seen edge-on
                if (!project(c, 3, projected)) continue;
                if (grid->covers(projected)) {
                    ++culled[f];
                    continue;
                }
                work.pieces.push_back(projected);
                const Point2 p[3] = {onFace(c[0]), onFace(c[1]), onFace(c[2])};
                const bool whole = projected.size() == 3 &&
                                   ((same(projected[0], p[0]) && same(projected[1], p[1]) &&
                                     same(projected[2], p[2])) ||
                                    (same(projected[0], p[2]) && same(projected[1], p[1]) &&
                                     same(projected[2], p[0])));
                if (!whole) {
                    keepOpen(projected);
                    continue;
                }
                grid->addInterior(projected);
                keptWhole[t] = 1;
                const size_t first = 3 * static_cast<size_t>(t);
                for (int k = 0; k < 3; ++k) {
                    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
                    // The same segment, in the same order, from either side of the edge.
                    const bool forwards = vertexIds_[first + k] < vertexIds_[first + k1];
                    const Point2& from = forwards ? p[k] : p[k1];
                    const Point2& to = forwards ? p[k1] : p[k];
                    const int32_t n = neighbours_[first + k];
                    bool closes = false;
                    if (n >= 0 && keptWhole[n]) {
                        // The neighbour's corner off the shared edge.
                        const size_t other = 3 * static_cast<size_t>(n);
                        for (int m = 0; m < 3; ++m) {
                            const uint32_t id = vertexIds_[other + m];
                            if (id != vertexIds_[first + k] && id != vertexIds_[first + k1]) {
                                const Point2 d = onFace(Vec3(triangles_[other + m]) - eye);
                                closes = oppositeSides(p[k], p[k1], p[k2], d);
                                break;
                            }
                        }
                    }
                    grid->addEdge(from, to, closes ? -1 : +1);
                }
            }
            grid->finish();
            polygons[f] = static_cast<int64_t>(work.pieces.size());
            // A piece inside texels the grid covers wholly changes none of the other texels,
            // and those texels are decided from the grid: it needs neither splitting nor a
            // union. (The frame's totals then come from the texels' pieces, phase 2 below.)
            size_t keep = 0;
            for (size_t k = 0; k < work.pieces.size(); ++k) {
                const Box2 box = boundingBox(work.pieces[k]);
                if (grid->rectCovered(std::floor(box.x0), std::floor(box.y0), std::ceil(box.x1),
                                      std::ceil(box.y1)))
                    continue;
                if (keep != k) work.pieces[keep] = std::move(work.pieces[k]);
                ++keep;
            }
            work.pieces.resize(keep);
        }
        if (!grid) polygons[f] = static_cast<int64_t>(work.pieces.size());
        if (work.pieces.empty() &&
            !(grid && grid->anyTexelCovered(range.i0, range.j0, range.i1, range.j1)))
            return;

        const double toFace = 2.0 / R;
        auto faceCoordinates = [&](const Polygon2& texels) {
            Polygon2 p(texels.size());
            for (size_t k = 0; k < texels.size(); ++k)
                p[k] = {texels[k].x * toFace - 1, texels[k].y * toFace - 1};
            return p;
        };
        const Vec3 axis(glm::dot(basis.sAxis, axisInFrame), glm::dot(basis.tAxis, axisInFrame),
                        glm::dot(basis.forward, axisInFrame));
        // The frame's totals, from covered polygons that do not overlap one another.
        Polygon2 clipped;
        auto addToTotals = [&](const Polygon2& texels) {
            const Polygon2 p = faceCoordinates(texels);
            blockedSolid[f] += signedSolidAngle(p);
            if (frame.local) {
                blockedCosine[f] += signedProjectedSolidAngle(p, axis);
            } else {
                clipHalfPlane(p, axis.x, axis.y, axis.z, clipped);
                blockedCosine[f] += signedProjectedSolidAngle(clipped, axis);
            }
        };
        auto coverWholly = [&](const Region& region) {
            for (int j = region.j0; j < region.j1; ++j)
                for (int i = region.i0; i < region.i1; ++i) visible[texelIndex(i, j, R)] = 0;
            addToTotals(rect(region.i0, region.j0, region.i1, region.j1));
        };

        // Phase 1: halve the face (along texel lines) while a region holds many polygons, so
        // that each union is small; a region one polygon covers is done.
        std::vector<Region> stack;
        stack.push_back({std::move(work.pieces), range.i0, range.i1, range.j0, range.j1});
        std::vector<Region> leaves;
        // Single texels crowded with polygons (a far, finely tessellated mesh) are halved
        // further, at exact binary fractions of the texel; their pieces' covered solid angles
        // add up in coveredSolid.
        struct Cell {
            std::vector<Polygon2> pieces;
            double x0, x1, y0, y1;
        };
        std::vector<Cell> cells;
        std::vector<double> coveredSolid;
        while (!stack.empty()) {
            Region region = std::move(stack.back());
            stack.pop_back();
            if (grid && grid->rectCovered(region.i0, region.j0, region.i1, region.j1)) {
                coverWholly(region);
                continue;
            }
            if (region.pieces.empty()) {
                // Its pieces were dropped as inside covered texels: find those texels.
                if (grid && (region.i1 - region.i0) * (region.j1 - region.j0) > 1 &&
                    grid->anyTexelCovered(region.i0, region.j0, region.i1, region.j1))
                    splitRegion(region, stack);
                continue;
            }
            const double full = double(region.i1 - region.i0) * (region.j1 - region.j0);
            if (oneCovers(region.pieces, full)) {
                coverWholly(region);
                continue;
            }
            if (region.pieces.size() <= kUnionBatch) {
                leaves.push_back(std::move(region));
                continue;
            }
            if (region.i1 - region.i0 == 1 && region.j1 - region.j0 == 1) {
                cells.push_back({std::move(region.pieces), double(region.i0), double(region.i1),
                                 double(region.j0), double(region.j1)});
                continue;
            }
            splitRegion(region, stack);
        }

        // The union of a region's pieces (Clipper), as outer contours and holes.
        ClipperLib::Paths paths, united;
        ClipperLib::Clipper clipper;  // one per face, cleared between unions: fewer allocations
        auto unite = [&](std::vector<Polygon2>& pieces) {
            if (pieces.size() <= 1) return std::move(pieces);
            paths.clear();
            double inputArea = 0;
            for (const Polygon2& piece : pieces) {
                ClipperLib::Path path;
                path.reserve(piece.size());
                for (const Point2& p : piece)
                    path.emplace_back(static_cast<ClipperLib::cInt>(std::llround(p.x * toInteger)),
                                      static_cast<ClipperLib::cInt>(std::llround(p.y * toInteger)));
                inputArea += std::abs(ClipperLib::Area(path));
                paths.push_back(std::move(path));
            }
            clipper.Clear();
            clipper.AddPaths(paths, ClipperLib::ptSubject, true);
            united.clear();
            // Clipper returns false both when it has nothing to do (no edge that is not
            // horizontal: pieces that rounding to its grid flattened) and when it failed (it
            // catches its own exceptions: an allocation, an intersection step). The first is an
            // empty union; the second would leave a region uncovered, a wrong map: stop.
            if (!clipper.Execute(ClipperLib::ctUnion, united, ClipperLib::pftNonZero,
                                 ClipperLib::pftNonZero)) {
                if (inputArea == 0) return std::vector<Polygon2>{};
                throw std::runtime_error("exact_visibility: the union of " +
                                         std::to_string(pieces.size()) +
                                         " polygons failed on face " + cubeFaceName(face));
            }
            std::vector<Polygon2> contours;
            contours.reserve(united.size());
            for (const ClipperLib::Path& path : united) {
                Polygon2 contour;
                contour.reserve(path.size());
                for (const ClipperLib::IntPoint& p : path)
                    contour.push_back(
                        {static_cast<double>(p.X) * toTexel, static_cast<double>(p.Y) * toTexel});
                contours.push_back(std::move(contour));
            }
            return contours;
        };

        // Sub-texel cells, down to 2^-8 of a texel.
        if (!cells.empty()) coveredSolid.assign(static_cast<size_t>(R) * R, 0.0);
        while (!cells.empty()) {
            Cell cell = std::move(cells.back());
            cells.pop_back();
            if (cell.pieces.empty()) continue;
            const int64_t t = texelIndex(static_cast<int>(std::floor(cell.x0)),
                                         static_cast<int>(std::floor(cell.y0)), R);
            const double width = cell.x1 - cell.x0, height = cell.y1 - cell.y0;
            if ((grid && grid->rectCovered(cell.x0, cell.y0, cell.x1, cell.y1)) ||
                oneCovers(cell.pieces, width * height)) {
                const Polygon2 whole = rect(cell.x0, cell.y0, cell.x1, cell.y1);
                coveredSolid[t] += signedSolidAngle(faceCoordinates(whole));
                addToTotals(whole);
                continue;
            }
            if (cell.pieces.size() <= kUnionBatch || width <= 1.0 / 256) {
                for (const Polygon2& contour : unite(cell.pieces)) {
                    unionVertices[f] += static_cast<int64_t>(contour.size());
                    coveredSolid[t] += signedSolidAngle(faceCoordinates(contour));
                    addToTotals(contour);
                }
                continue;
            }
            const bool alongX = width >= height;
            const double middle = alongX ? 0.5 * (cell.x0 + cell.x1) : 0.5 * (cell.y0 + cell.y1);
            Cell lower{{}, cell.x0, alongX ? middle : cell.x1, cell.y0, alongX ? cell.y1 : middle};
            Cell upper{{}, alongX ? middle : cell.x0, cell.x1, alongX ? cell.y0 : middle, cell.y1};
            splitPieces(cell.pieces, alongX ? 0 : 1, middle, lower.pieces, upper.pieces);
            cells.push_back(std::move(lower));
            cells.push_back(std::move(upper));
        }
        for (size_t t = 0; t < coveredSolid.size(); ++t) {
            if (!(coveredSolid[t] > 0)) continue;
            const int i = static_cast<int>(t % R), j = static_cast<int>(t / R);
            const double fraction =
                std::clamp(coveredSolid[t] / weights->solidAngle(face, i, j), 0.0, 1.0);
            visible[t] = fraction >= 1 - kFullTolerance ? 0 : 1 - fraction;
            partial[f] += visible[t] > 0;
        }

        // Phase 2: per leaf region, the union, its totals, then its texels.
        for (Region& leaf : leaves) {
            std::vector<Polygon2> contours = unite(leaf.pieces);
            for (const Polygon2& contour : contours) {
                unionVertices[f] += static_cast<int64_t>(contour.size());
                if (!grid) addToTotals(contour);
            }
            // Halve along texel lines down to single texels, each integrated in closed form.
            // With the grid, the union lacks the pieces inside the texels the grid covers, so
            // those are decided from the grid, and the totals are summed from the rest.
            stack.push_back({std::move(contours), leaf.i0, leaf.i1, leaf.j0, leaf.j1});
            while (!stack.empty()) {
                Region region = std::move(stack.back());
                stack.pop_back();
                if (grid && grid->rectCovered(region.i0, region.j0, region.i1, region.j1)) {
                    coverWholly(region);
                    continue;
                }
                double area = 0;
                for (const Polygon2& p : region.pieces) area += signedArea(p);
                const double full = double(region.i1 - region.i0) * (region.j1 - region.j0);
                if (!(area > 0)) {
                    if (grid && (region.i1 - region.i0) * (region.j1 - region.j0) > 1 &&
                        grid->anyTexelCovered(region.i0, region.j0, region.i1, region.j1))
                        splitRegion(region, stack);
                    continue;
                }
                // The union's contours do not overlap: their areas add up to the covered area.
                if (full - area <= kFullTolerance) {
                    for (int j = region.j0; j < region.j1; ++j)
                        for (int i = region.i0; i < region.i1; ++i)
                            visible[texelIndex(i, j, R)] = 0;
                    if (grid)
                        for (const Polygon2& p : region.pieces) addToTotals(p);
                    continue;
                }
                if (region.i1 - region.i0 == 1 && region.j1 - region.j0 == 1) {
                    if (grid)
                        for (const Polygon2& p : region.pieces) addToTotals(p);
                    double solid = 0;
                    for (const Polygon2& p : region.pieces)
                        solid += signedSolidAngle(faceCoordinates(p));
                    const double coveredFraction = std::clamp(
                        solid / weights->solidAngle(face, region.i0, region.j0), 0.0, 1.0);
                    const double v =
                        coveredFraction >= 1 - kFullTolerance ? 0 : 1 - coveredFraction;
                    visible[texelIndex(region.i0, region.j0, R)] = v;
                    partial[f] += v > 0 && v < 1;
                    continue;
                }
                splitRegion(region, stack);
            }
        }
    });

    double solid = 0, cosine = 0;
    for (int f = 0; f < faceCount; ++f) {
        solid += blockedSolid[f];
        cosine += blockedCosine[f];
        out.candidates += candidates[f];
        out.polygons += polygons[f];
        out.culled += culled[f];
        out.unionVertices += unionVertices[f];
        out.partialTexels += partial[f];
    }
    if (!std::isfinite(solid) || !std::isfinite(cosine))
        throw std::runtime_error("exact_visibility: the frame's covered solid angle is not finite");
    const double sphere = frame.local ? kTwoPi : 2 * kTwoPi;
    out.visibleFraction = std::clamp(1 - solid / sphere, 0.0, 1.0);
    out.cosineWeightedVisible = std::clamp(1 - cosine / M_PI, 0.0, 1.0);
    return out;
}

}  // namespace pbrt::beam
