// sphere and disk: an analytic Quadric plus its tessellation (pbrt-v2 parameterization).
//
//   sphere  float radius 1        > 0
//           float zmin -radius    clipped to [-radius, radius]; zmin > zmax are swapped
//           float zmax radius
//           float phimax 360      degrees, clipped to [0, 360]; must be > 0
//   disk    float height 0        the plane z = height (object space)
//           float radius 1        > innerradius
//           float innerradius 0   >= 0
//           float phimax 360      degrees, clipped to [0, 360]; must be > 0
//
// The tessellation has its vertices on the true surface (so its triangles lie inside a
// sphere's surface, on a disk's plane). A full sphere is closed and watertight: the pole rings
// collapse to single vertices and the phi seam shares its vertices. Normals are the analytic
// outward normals (inward under ReverseOrientation), and triangle winding agrees with them in
// world space. sourceVertexCount is 0: no vertex corresponds to a source vertex.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "core/scene/shapes/shape_builders.h"

namespace pbrt::shapes {

namespace {

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

double readPhiMax(const ShapeDesc& shape) {
    double degrees = shape.params.getFloat("phimax", 360.0);
    if (!(degrees > 0))
        throwSceneError(paramLocation(shape, "phimax"),
                        "'float phimax' of shape '" + shape.type + "' is " + num(degrees) +
                            "; it must be greater than 0 (degrees)");
    if (degrees >= 360.0) return 2 * M_PI;  // exactly: a full quadric skips the phi test
    return degrees * (M_PI / 180.0);
}

double readPositive(const ShapeDesc& shape, const char* name, double fallback) {
    double v = shape.params.getFloat(name, fallback);
    if (!(v > 0) || !std::isfinite(v))
        throwSceneError(paramLocation(shape, name), "'float " + std::string(name) + "' of shape '" +
                                                        shape.type + "' is " + num(v) +
                                                        "; it must be finite and > 0");
    return v;
}

int proportionalCount(int full, double fraction, int minimum) {
    int n = static_cast<int>(std::ceil(std::max(full, 1) * fraction - 1e-9));
    return std::max(n, minimum);
}

// Appends the quadric, its tessellation (object-space positions and outward normals, triangles
// counter-clockwise seen from outside) and the links between them.
void emit(const BuildContext& ctx, Quadric quadric, const std::vector<glm::dvec3>& positions,
          const std::vector<glm::dvec3>& normals, std::vector<uint32_t> indices, Geometry& out) {
    quadric.origin = ctx.origin;
    quadric.objectToWorld = ctx.toWorld;
    quadric.worldToObject = invertShapeTransform(ctx.shape, ctx.toWorld);

    const bool flipNormals = ctx.shape.reverseOrientation;
    const bool flipWinding = flipNormals != swapsHandedness(ctx.toWorld);
    if (flipWinding)
        for (size_t i = 0; i < indices.size(); i += 3) std::swap(indices[i + 1], indices[i + 2]);

    TriangleMesh mesh;
    mesh.origin = ctx.origin;
    storeWorldPositions(positions, ctx.toWorld, ctx.shape.location, mesh);
    storeWorldNormals(normals, ctx.toWorld, ctx.shape.location, mesh);
    if (flipNormals)
        for (glm::vec3& n : mesh.normals) n = -n;
    mesh.indices = std::move(indices);
    mesh.sourceVertexCount = 0;
    mesh.analytic = static_cast<int>(out.quadrics.size());
    quadric.mesh = static_cast<int>(out.meshes.size());
    out.meshes.push_back(std::move(mesh));
    out.quadrics.push_back(std::move(quadric));
}

}  // namespace

void buildSphere(const BuildContext& ctx, Geometry& out) {
    const ShapeDesc& shape = ctx.shape;
    markIgnoredCommon(shape.params);
    const double r = readPositive(shape, "radius", 1.0);
    double z0 = shape.params.getFloat("zmin", -r);
    double z1 = shape.params.getFloat("zmax", r);
    if (!std::isfinite(z0) || !std::isfinite(z1))
        throwSceneError(paramLocation(shape, std::isfinite(z0) ? "zmax" : "zmin"),
                        "'zmin' and 'zmax' of shape 'sphere' must be finite");
    const double zMin = std::clamp(std::min(z0, z1), -r, r);
    const double zMax = std::clamp(std::max(z0, z1), -r, r);
    if (!(zMax > zMin))
        throwSceneError(paramLocation(shape, shape.params.has("zmin") ? "zmin" : "zmax"),
                        "'zmin' " + num(z0) + " and 'zmax' " + num(z1) +
                            " leave nothing of a sphere of radius " + num(r));
    const double phiMax = readPhiMax(shape);

    Quadric q;
    q.kind = Quadric::Kind::Sphere;
    q.radius = r;
    q.zMin = zMin;
    q.zMax = zMax;
    q.phiMax = phiMax;

    // Rows run from zMax (top) to zMin (bottom) in polar angle; a row at a pole is one vertex.
    const double thetaTop = std::acos(std::clamp(zMax / r, -1.0, 1.0));
    const double thetaBottom = std::acos(std::clamp(zMin / r, -1.0, 1.0));
    const bool fullPhi = phiMax >= 2 * M_PI;
    const bool topPole = zMax >= r, bottomPole = zMin <= -r;
    const int rings = proportionalCount(ctx.options.sphereRings, (thetaBottom - thetaTop) / M_PI,
                                        topPole && bottomPole ? 2 : 1);
    const int segments =
        proportionalCount(ctx.options.sphereSegments, phiMax / (2 * M_PI), fullPhi ? 3 : 1);
    const int columns = fullPhi ? segments : segments + 1;

    std::vector<glm::dvec3> positions, normals;
    std::vector<uint32_t> rowStart(rings + 2);
    for (int i = 0; i <= rings; ++i) {
        rowStart[i] = static_cast<uint32_t>(positions.size());
        double z, rho;
        if (i == 0) {
            z = zMax;
        } else if (i == rings) {
            z = zMin;
        } else {
            double theta = thetaTop + (thetaBottom - thetaTop) * i / rings;
            z = r * std::cos(theta);
        }
        rho = std::sqrt(std::max(0.0, r * r - z * z));
        bool pole = (i == 0 && topPole) || (i == rings && bottomPole);
        if (pole) {
            positions.push_back({0, 0, z});
            continue;
        }
        for (int j = 0; j < columns; ++j) {
            double phi = phiMax * j / segments;
            positions.push_back({rho * std::cos(phi), rho * std::sin(phi), z});
        }
    }
    rowStart[rings + 1] = static_cast<uint32_t>(positions.size());
    normals.reserve(positions.size());
    for (const glm::dvec3& p : positions) normals.push_back(p / r);

    auto vertex = [&](int row, int column) -> uint32_t {
        uint32_t count = rowStart[row + 1] - rowStart[row];
        if (count == 1) return rowStart[row];
        return rowStart[row] + static_cast<uint32_t>(column % columns);
    };
    std::vector<uint32_t> indices;
    for (int i = 0; i < rings; ++i) {
        const bool poleAbove = i == 0 && topPole;
        const bool poleBelow = i + 1 == rings && bottomPole;
        for (int j = 0; j < segments; ++j) {
            uint32_t a = vertex(i, j), b = vertex(i, j + 1);
            uint32_t c = vertex(i + 1, j), d = vertex(i + 1, j + 1);
            if (!poleAbove) indices.insert(indices.end(), {a, c, b});
            if (!poleBelow) indices.insert(indices.end(), {b, c, d});
        }
    }
    emit(ctx, q, positions, normals, std::move(indices), out);
}

void buildDisk(const BuildContext& ctx, Geometry& out) {
    const ShapeDesc& shape = ctx.shape;
    markIgnoredCommon(shape.params);
    const double height = shape.params.getFloat("height", 0.0);
    if (!std::isfinite(height))
        throwSceneError(paramLocation(shape, "height"),
                        "'float height' of shape 'disk' must be finite");
    const double r = readPositive(shape, "radius", 1.0);
    const double ri = shape.params.getFloat("innerradius", 0.0);
    if (!(ri >= 0) || !(ri < r))
        throwSceneError(paramLocation(shape, "innerradius"),
                        "'float innerradius' " + num(ri) +
                            " of shape 'disk' must be >= 0 and less than 'radius' " + num(r));
    const double phiMax = readPhiMax(shape);

    Quadric q;
    q.kind = Quadric::Kind::Disk;
    q.radius = r;
    q.innerRadius = ri;
    q.height = height;
    q.phiMax = phiMax;

    const bool fullPhi = phiMax >= 2 * M_PI;
    const int segments =
        proportionalCount(ctx.options.diskSegments, phiMax / (2 * M_PI), fullPhi ? 3 : 1);
    const int columns = fullPhi ? segments : segments + 1;

    std::vector<glm::dvec3> positions;
    std::vector<uint32_t> indices;
    auto ring = [&](double radius) {
        uint32_t start = static_cast<uint32_t>(positions.size());
        for (int j = 0; j < columns; ++j) {
            double phi = phiMax * j / segments;
            positions.push_back({radius * std::cos(phi), radius * std::sin(phi), height});
        }
        return start;
    };
    if (ri == 0) {
        positions.push_back({0, 0, height});
        uint32_t outer = ring(r);
        for (int j = 0; j < segments; ++j)
            indices.insert(indices.end(), {0u, outer + j % columns, outer + (j + 1) % columns});
    } else {
        uint32_t inner = ring(ri);
        uint32_t outer = ring(r);
        for (int j = 0; j < segments; ++j) {
            uint32_t i0 = inner + j % columns, i1 = inner + (j + 1) % columns;
            uint32_t o0 = outer + j % columns, o1 = outer + (j + 1) % columns;
            indices.insert(indices.end(), {i0, o0, o1, i0, o1, i1});
        }
    }
    std::vector<glm::dvec3> normals(positions.size(), glm::dvec3(0, 0, 1));
    emit(ctx, q, positions, normals, std::move(indices), out);
}

}  // namespace pbrt::shapes
