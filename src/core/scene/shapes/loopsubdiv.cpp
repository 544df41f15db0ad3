// loopsubdiv: Loop subdivision of a triangle mesh, pushed to the limit surface.
//
//   loopsubdiv  integer levels (v4) / integer nlevels (v2)   default 3, >= 0
//               point3 P                                   required
//               integer indices                            required (optional for 3 vertices)
//
// Each level splits every triangle into four. Vertex rules (Loop 1987, with Warren's weights):
//   interior vertex of valence n:  (1 - n beta) v + beta * sum(neighbours),
//                                  beta = 3/16 for n = 3, else 3 / (8 n)
//   boundary vertex:               3/4 v + 1/8 (b0 + b1), b0 and b1 its boundary neighbours
//   interior edge (a, b), opposite vertices c, d:  3/8 (a + b) + 1/8 (c + d)
//   boundary edge (a, b):                          1/2 (a + b)
// After the last level every vertex moves to its limit position:
//   interior: (1 - n gamma) v + gamma * sum(neighbours), gamma = 1 / (n + 3 / (8 beta))
//   boundary: (b0 + 4 v + b1) / 6 (the limit of the cubic B-spline the boundary rules refine;
//             pbrt uses 1/5 3/5 1/5, which is not invariant under the rules above)
// and gets the limit normal, the cross product of the two limit tangents of its ordered
// one-ring (interior: the cos / sin masks; boundary: Hoppe et al. 1994's masks), oriented like
// the triangles around it.
//
// Output: vertices 0..N-1 are the N input vertices (at their limit positions), in input order
// (sourceVertexCount = N); then, level by level, the new edge vertices. Triangles keep the
// input orientation.
//
// Special cases: a vertex with more than two boundary edges (two fans meeting at a point) or no
// edges keeps its position; where the one-ring cannot be ordered (such vertices, inconsistently
// oriented neighbours) the normal is the area-weighted average of the incident triangles'
// normals. An edge shared by more than two triangles (non-manifold) has no Loop rule: the shape
// is then built as its control mesh, without subdivision, with a warning.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "core/scene/shapes/shape_builders.h"

namespace pbrt::shapes {

namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
constexpr size_t kMaxTriangles = size_t(1) << 27;  // 134M triangles: ~1.6 GB of indices

inline uint32_t nextInFace(uint32_t h) {
    return h % 3 == 2 ? h - 2 : h + 1;
}
inline uint32_t prevInFace(uint32_t h) {
    return h % 3 == 0 ? h + 2 : h - 1;
}

// Edge adjacency of one level. Half-edge h = 3 f + k runs from faces[h] to
// faces[nextInFace(h)].
struct Adjacency {
    std::vector<uint32_t> edgeOfHalf;  // per half-edge
    std::vector<uint32_t> twin;        // per half-edge: the other half-edge of its edge, or kNone
    std::vector<uint32_t> edgeHalf;    // per edge: one of its half-edges
    // A non-manifold edge, if one was found (then the rest is incomplete).
    bool nonManifold = false;
    uint32_t badA = 0, badB = 0, badCount = 0;

    size_t edgeCount() const { return edgeHalf.size(); }
};

// Scratch buffers reused across levels (no per-vertex allocation).
struct Scratch {
    std::vector<uint32_t> offsets;
    std::vector<uint64_t> entries;
};

void buildAdjacency(const std::vector<uint32_t>& faces, size_t vertexCount, Scratch& scratch,
                    Adjacency& adj) {
    const size_t halfCount = faces.size();
    std::vector<uint32_t>& offsets = scratch.offsets;
    std::vector<uint64_t>& entries = scratch.entries;
    offsets.assign(vertexCount + 1, 0);
    for (uint32_t h = 0; h < halfCount; ++h) {
        uint32_t a = faces[h], b = faces[nextInFace(h)];
        ++offsets[std::min(a, b) + 1];
    }
    for (size_t v = 0; v < vertexCount; ++v) offsets[v + 1] += offsets[v];
    entries.resize(halfCount);
    {
        // Bucket each half-edge under its lower vertex, keyed by (higher vertex, half-edge).
        std::vector<uint32_t>& cursor = adj.edgeOfHalf;  // borrowed as the fill cursor
        cursor.assign(offsets.begin(), offsets.end() - 1);
        for (uint32_t h = 0; h < halfCount; ++h) {
            uint32_t a = faces[h], b = faces[nextInFace(h)];
            uint32_t lo = std::min(a, b), hi = std::max(a, b);
            entries[cursor[lo]++] = (uint64_t(hi) << 32) | h;
        }
    }
    adj.edgeOfHalf.assign(halfCount, kNone);
    adj.twin.assign(halfCount, kNone);
    adj.edgeHalf.clear();
    adj.edgeHalf.reserve(halfCount / 2 + vertexCount);
    adj.nonManifold = false;
    for (size_t v = 0; v < vertexCount; ++v) {
        uint64_t* begin = entries.data() + offsets[v];
        uint64_t* end = entries.data() + offsets[v + 1];
        if (end - begin > 1) std::sort(begin, end);
        for (uint64_t* group = begin; group != end;) {
            uint64_t* groupEnd = group + 1;
            while (groupEnd != end && (*groupEnd >> 32) == (*group >> 32)) ++groupEnd;
            const size_t count = size_t(groupEnd - group);
            if (count > 2) {
                adj.nonManifold = true;
                adj.badA = uint32_t(v);
                adj.badB = uint32_t(*group >> 32);
                adj.badCount = uint32_t(count);
                return;
            }
            const uint32_t edge = uint32_t(adj.edgeHalf.size());
            const uint32_t h0 = uint32_t(*group & 0xffffffffu);
            adj.edgeHalf.push_back(h0);
            adj.edgeOfHalf[h0] = edge;
            if (count == 2) {
                const uint32_t h1 = uint32_t(group[1] & 0xffffffffu);
                adj.edgeOfHalf[h1] = edge;
                adj.twin[h0] = h1;
                adj.twin[h1] = h0;
            }
            group = groupEnd;
        }
    }
}

// Per-vertex sums over the edges: valence, neighbour sum, boundary edge count and the (first
// two) boundary neighbours.
struct VertexStars {
    std::vector<uint32_t> valence, boundaryCount, boundary0, boundary1;
    std::vector<glm::dvec3> neighbourSum;
};

void computeStars(const std::vector<uint32_t>& faces, const std::vector<glm::dvec3>& positions,
                  const Adjacency& adj, VertexStars& stars) {
    const size_t n = positions.size();
    stars.valence.assign(n, 0);
    stars.boundaryCount.assign(n, 0);
    stars.boundary0.assign(n, kNone);
    stars.boundary1.assign(n, kNone);
    stars.neighbourSum.assign(n, glm::dvec3(0.0));
    for (uint32_t h : adj.edgeHalf) {
        const uint32_t a = faces[h], b = faces[nextInFace(h)];
        ++stars.valence[a];
        ++stars.valence[b];
        stars.neighbourSum[a] += positions[b];
        stars.neighbourSum[b] += positions[a];
        if (adj.twin[h] == kNone) {
            for (auto [v, other] : {std::pair{a, b}, std::pair{b, a}}) {
                uint32_t k = stars.boundaryCount[v]++;
                if (k == 0) stars.boundary0[v] = other;
                if (k == 1) stars.boundary1[v] = other;
            }
        }
    }
}

inline double loopBeta(uint32_t valence) {
    return valence == 3 ? 3.0 / 16.0 : 3.0 / (8.0 * valence);
}

inline double loopGamma(uint32_t valence) {
    return 1.0 / (valence + 3.0 / (8.0 * loopBeta(valence)));
}

// One level: positions and faces are replaced by the refined ones.
void subdivideOnce(std::vector<glm::dvec3>& positions, std::vector<uint32_t>& faces,
                   const Adjacency& adj, const VertexStars& stars) {
    const size_t vertexCount = positions.size();
    const size_t edgeCount = adj.edgeCount();
    std::vector<glm::dvec3> refined(vertexCount + edgeCount);
    for (size_t v = 0; v < vertexCount; ++v) {
        const glm::dvec3& p = positions[v];
        const uint32_t n = stars.valence[v];
        if (stars.boundaryCount[v] == 0 && n > 0) {
            const double beta = loopBeta(n);
            refined[v] = (1.0 - n * beta) * p + beta * stars.neighbourSum[v];
        } else if (stars.boundaryCount[v] == 2) {
            refined[v] =
                0.75 * p + 0.125 * (positions[stars.boundary0[v]] + positions[stars.boundary1[v]]);
        } else {
            refined[v] = p;  // isolated, or several fans meeting at the vertex: kept (a corner)
        }
    }
    for (size_t e = 0; e < edgeCount; ++e) {
        const uint32_t h = adj.edgeHalf[e];
        const glm::dvec3& a = positions[faces[h]];
        const glm::dvec3& b = positions[faces[nextInFace(h)]];
        const uint32_t t = adj.twin[h];
        if (t == kNone) {
            refined[vertexCount + e] = 0.5 * (a + b);
        } else {
            const glm::dvec3& c = positions[faces[prevInFace(h)]];
            const glm::dvec3& d = positions[faces[prevInFace(t)]];
            refined[vertexCount + e] = 0.375 * (a + b) + 0.125 * (c + d);
        }
    }
    std::vector<uint32_t> refinedFaces(faces.size() * 4);
    const uint32_t base = uint32_t(vertexCount);
    for (size_t f = 0; f < faces.size() / 3; ++f) {
        const uint32_t a = faces[3 * f], b = faces[3 * f + 1], c = faces[3 * f + 2];
        const uint32_t ab = base + adj.edgeOfHalf[3 * f];
        const uint32_t bc = base + adj.edgeOfHalf[3 * f + 1];
        const uint32_t ca = base + adj.edgeOfHalf[3 * f + 2];
        uint32_t* out = &refinedFaces[12 * f];
        const uint32_t children[12] = {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca};
        std::copy(children, children + 12, out);
    }
    positions.swap(refined);
    faces.swap(refinedFaces);
}

// Limit positions and normals of the final level (object space).
void pushToLimit(std::vector<glm::dvec3>& positions, std::vector<glm::dvec3>& normals,
                 const std::vector<uint32_t>& faces, const Adjacency& adj, const VertexStars& stars,
                 size_t* undefinedNormals) {
    const size_t vertexCount = positions.size();

    // Area-weighted face normals: the orientation reference and the fallback.
    std::vector<glm::dvec3> faceSum(vertexCount, glm::dvec3(0.0));
    for (size_t f = 0; f < faces.size(); f += 3) {
        const glm::dvec3& a = positions[faces[f]];
        glm::dvec3 n = glm::cross(positions[faces[f + 1]] - a, positions[faces[f + 2]] - a);
        for (int k = 0; k < 3; ++k) faceSum[faces[f + k]] += n;
    }

    // One outgoing half-edge per vertex; for a boundary vertex the one whose edge is on the
    // boundary, so that walking counter-clockwise covers its whole fan.
    std::vector<uint32_t> start(vertexCount, kNone);
    for (uint32_t h = 0; h < faces.size(); ++h) {
        const uint32_t v = faces[h];
        if (start[v] == kNone || adj.twin[h] == kNone) start[v] = h;
    }

    std::vector<glm::dvec3> ring;
    ring.reserve(64);
    std::vector<std::vector<glm::dvec2>> trig;  // per valence: cos, sin of 2 pi i / n
    normals.assign(vertexCount, glm::dvec3(0.0));
    *undefinedNormals = 0;
    for (size_t v = 0; v < vertexCount; ++v) {
        const uint32_t n = stars.valence[v];
        const bool interior = stars.boundaryCount[v] == 0 && n > 0;
        const bool boundary = stars.boundaryCount[v] == 2;

        // Ordered one-ring, counter-clockwise about the face normals.
        bool ordered = (interior || boundary) && start[v] != kNone;
        ring.clear();
        if (ordered) {
            uint32_t h = start[v];
            for (;;) {
                ring.push_back(positions[faces[nextInFace(h)]]);
                const uint32_t incoming = prevInFace(h);
                const uint32_t t = adj.twin[incoming];
                if (t == kNone) {
                    if (boundary) ring.push_back(positions[faces[incoming]]);
                    break;
                }
                if (faces[t] != v) {  // neighbour face wound the other way
                    ordered = false;
                    break;
                }
                h = t;
                if (h == start[v] || ring.size() > n) break;
            }
            ordered = ordered && ring.size() == n &&
                      (boundary ? adj.twin[start[v]] == kNone : h == start[v]);
        }

        glm::dvec3 normal(0.0);
        if (ordered) {
            glm::dvec3 s(0.0), t(0.0);
            const glm::dvec3& p = positions[v];
            if (interior) {
                if (trig.size() <= n) trig.resize(n + 1);
                std::vector<glm::dvec2>& table = trig[n];
                if (table.empty()) {
                    table.resize(n);
                    for (uint32_t i = 0; i < n; ++i)
                        table[i] = {std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n)};
                }
                for (uint32_t i = 0; i < n; ++i) {
                    s += table[i].x * ring[i];
                    t += table[i].y * ring[i];
                }
            } else {
                s = ring[n - 1] - ring[0];
                if (n == 2) {
                    t = ring[0] + ring[1] - 2.0 * p;
                } else if (n == 3) {
                    t = ring[1] - p;
                } else if (n == 4) {
                    t = -ring[0] + 2.0 * ring[1] + 2.0 * ring[2] - ring[3] - 2.0 * p;
                } else {
                    const double theta = M_PI / (n - 1);
                    t = std::sin(theta) * (ring[0] + ring[n - 1]);
                    for (uint32_t i = 1; i + 1 < n; ++i)
                        t += (2 * std::cos(theta) - 2) * std::sin(i * theta) * ring[i];
                }
            }
            normal = glm::cross(s, t);
            if (glm::dot(normal, faceSum[v]) < 0) normal = -normal;
        }
        const double length = glm::length(normal);
        if (!(length > 0) || !std::isfinite(length)) normal = faceSum[v];
        if (!(glm::length(normal) > 0) || !std::isfinite(glm::length(normal))) {
            normal = glm::dvec3(0, 0, 1);
            ++*undefinedNormals;
        }
        normals[v] = glm::normalize(normal);
    }

    std::vector<glm::dvec3> limit(vertexCount);
    for (size_t v = 0; v < vertexCount; ++v) {
        const glm::dvec3& p = positions[v];
        const uint32_t n = stars.valence[v];
        if (stars.boundaryCount[v] == 0 && n > 0) {
            const double gamma = loopGamma(n);
            limit[v] = (1.0 - n * gamma) * p + gamma * stars.neighbourSum[v];
        } else if (stars.boundaryCount[v] == 2) {
            limit[v] =
                (positions[stars.boundary0[v]] + 4.0 * p + positions[stars.boundary1[v]]) / 6.0;
        } else {
            limit[v] = p;
        }
    }
    positions.swap(limit);
}

}  // namespace

void buildLoopSubdiv(const BuildContext& ctx, Geometry& out) {
    const ShapeDesc& shape = ctx.shape;
    const ParamSet& params = shape.params;
    markIgnoredCommon(params);
    const char* levelsName = params.has("levels") ? "levels" : "nlevels";
    if (params.has("levels")) params.markUsed("nlevels");
    const int levels = params.getInt(levelsName, 3);
    if (levels < 0)
        throwSceneError(paramLocation(shape, levelsName), "'integer " + std::string(levelsName) +
                                                              "' is " + std::to_string(levels) +
                                                              "; it must be >= 0");

    std::vector<glm::dvec3> positions = readPositions(shape);
    const size_t sourceCount = positions.size();
    std::vector<uint32_t> faces = readIndices(shape, sourceCount, 3);
    const SourceLocation indicesLoc = paramLocation(shape, "indices");
    for (size_t f = 0; f < faces.size(); f += 3) {
        const uint32_t a = faces[f], b = faces[f + 1], c = faces[f + 2];
        if (a == b || b == c || c == a)
            throwSceneError(indicesLoc, "triangle " + std::to_string(f / 3) + " (" +
                                            std::to_string(a) + " " + std::to_string(b) + " " +
                                            std::to_string(c) +
                                            ") of shape 'loopsubdiv' uses a vertex twice");
    }
    {
        size_t triangles = faces.size() / 3;
        for (int l = 0; l < levels; ++l) {
            triangles *= 4;
            if (triangles > kMaxTriangles)
                throwSceneError(paramLocation(shape, levelsName),
                                std::to_string(levels) + " levels of subdivision of " +
                                    std::to_string(faces.size() / 3) +
                                    " triangles would make more than " +
                                    std::to_string(kMaxTriangles) + " triangles");
        }
    }

    Scratch scratch;
    Adjacency adj;
    VertexStars stars;
    buildAdjacency(faces, positions.size(), scratch, adj);
    if (adj.nonManifold) {
        ctx.diag.warning(shape.location,
                         "shape 'loopsubdiv': edge (" + std::to_string(adj.badA) + ", " +
                             std::to_string(adj.badB) + ") is shared by " +
                             std::to_string(adj.badCount) +
                             " triangles (not a manifold); the control mesh is rendered "
                             "without subdivision");
        TriangleMesh mesh;
        mesh.origin = ctx.origin;
        storeWorldPositions(positions, ctx.toWorld, paramLocation(shape, "P"), mesh);
        mesh.indices = std::move(faces);
        mesh.sourceVertexCount = sourceCount;
        out.meshes.push_back(std::move(mesh));
        return;
    }
    for (int l = 0; l < levels; ++l) {
        computeStars(faces, positions, adj, stars);
        subdivideOnce(positions, faces, adj, stars);
        buildAdjacency(faces, positions.size(), scratch, adj);
    }
    computeStars(faces, positions, adj, stars);
    std::vector<glm::dvec3> normals;
    size_t undefinedNormals = 0;
    pushToLimit(positions, normals, faces, adj, stars, &undefinedNormals);
    if (undefinedNormals > 0)
        ctx.diag.warning(shape.location, "shape 'loopsubdiv': " + std::to_string(undefinedNormals) +
                                             " vertices have no defined normal (no triangle "
                                             "with area around them); (0, 0, 1) is used");

    TriangleMesh mesh;
    mesh.origin = ctx.origin;
    storeWorldPositions(positions, ctx.toWorld, paramLocation(shape, "P"), mesh);
    invertShapeTransform(shape, ctx.toWorld);
    storeWorldNormals(normals, ctx.toWorld, shape.location, mesh);
    mesh.indices = std::move(faces);
    mesh.sourceVertexCount = sourceCount;
    out.meshes.push_back(std::move(mesh));
}

}  // namespace pbrt::shapes
