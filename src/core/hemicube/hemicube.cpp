#include "core/hemicube/hemicube.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "core/runtime/memory.h"

namespace pbrt {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInvPi = 1.0 / kPi;
// lookAtMatrix's test for up parallel to view (|cross(unit up, unit view)|).
constexpr double kParallelTolerance = 1e-12;

// Neumaier's compensated summation.
struct CompensatedSum {
    double sum = 0, compensation = 0;
    void add(double v) {
        double t = sum + v;
        if (std::abs(sum) >= std::abs(v))
            compensation += (sum - t) + v;
        else
            compensation += (v - t) + sum;
        sum = t;
    }
    double value() const { return sum + compensation; }
};

// Antiderivatives whose mixed second derivative d^2/dx dy is the integrand (docs/hemicube.md).
// Solid angle: (1 + x^2 + y^2)^(-3/2).
double solidAngleCorner(double x, double y) {
    return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0));
}
// Cosine about the face normal: (1 + x^2 + y^2)^-2.
double topCosineCorner(double x, double y) {
    double px = std::sqrt(1.0 + x * x), py = std::sqrt(1.0 + y * y);
    return 0.5 * (x / px * std::atan(y / px) + y / py * std::atan(x / py));
}
// Cosine about an in-plane axis u: u (1 + u^2 + a^2)^-2. The antiderivative is
//     H(u, a) = -atan(a / p) / (2 p),  p = sqrt(1 + u^2),
// but the difference H(u1, a) - H(u0, a) of two nearly equal values loses all relative precision
// for thin texels next to the horizon, where the integrand vanishes. This is that difference,
// -(1/2) (g(p1) - g(p0)) with g(p) = atan(a / p) / p, rearranged without cancellation (every
// term has the sign of a when u1 > u0 >= 0):
//     g(p0) - g(p1) = atan(a dp / (p0 p1 + a^2)) / p0 + atan(a / p1) dp / (p0 p1),
//     dp = p1 - p0 = (u1 - u0) (u1 + u0) / (p0 + p1).
// The rectangle is then (1/2) (sideCosineBand(a1) - sideCosineBand(a0)).
double sideCosineBand(double u0, double u1, double a) {
    double p0 = std::sqrt(1.0 + u0 * u0), p1 = std::sqrt(1.0 + u1 * u1);
    double dp = (u1 - u0) * (u1 + u0) / (p0 + p1);
    double p01 = p0 * p1;
    return std::atan(a * dp / (p01 + a * a)) / p0 + std::atan(a / p1) * dp / p01;
}

// Inclusion-exclusion over the corners, in one fixed order (so that the tables and the free
// functions give identical bits).
double rectFromCorners(double f00, double f10, double f01, double f11) {
    return (f11 - f01) - (f10 - f00);
}

// Corner coordinate k of an R x R face, in [-1, 1]: (2k - R) / R. Exactly antisymmetric:
// corner(R - k) == -corner(k).
double cornerCoordinate(int k, int resolution) {
    return static_cast<double>(2 * k - resolution) / resolution;
}

bool isFiniteVec(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool isZeroVec(const Vec3& v) {
    return v.x == 0 && v.y == 0 && v.z == 0;
}

// Normalizes a finite, non-zero vector without overflow or underflow in its length.
Vec3 safeNormalize(const Vec3& v) {
    double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    Vec3 scaled = v / m;
    return scaled / glm::length(scaled);
}

std::string formatVec(const Vec3& v) {
    std::ostringstream out;
    out.precision(9);
    out << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return out.str();
}

std::string checkPosition(const Vec3& position) {
    if (!isFiniteVec(position))
        return "hemicube position " + formatVec(position) + " is not finite";
    return "";
}

std::string checkDirection(const Vec3& v, const char* what) {
    if (!isFiniteVec(v))
        return std::string("hemicube ") + what + " " + formatVec(v) + " is not finite";
    if (isZeroVec(v)) return std::string("hemicube ") + what + " is zero";
    return "";
}

// "" or why up cannot orient a frame looking along view (view already checked).
std::string checkUp(const Vec3& view, const Vec3& up) {
    if (!isFiniteVec(up)) return "hemicube up vector " + formatVec(up) + " is not finite";
    if (isZeroVec(up)) return "hemicube up vector is zero";
    double len = glm::length(glm::cross(safeNormalize(up), safeNormalize(view)));
    if (!(len > kParallelTolerance))
        return "hemicube up vector " + formatVec(up) + " is parallel to the view direction " +
               formatVec(view);
    return "";
}

std::optional<HemicubeFrame> fail(std::string* error, const std::string& message) {
    if (error) *error = message;
    return std::nullopt;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Faces.

std::optional<CubeFace> cubeFaceFromIndex(int index) {
    if (index < 0 || index >= kCubeFaceCount) return std::nullopt;
    return static_cast<CubeFace>(index);
}

const char* cubeFaceName(CubeFace face) {
    switch (face) {
        case CubeFace::PosX:
            return "+X";
        case CubeFace::NegX:
            return "-X";
        case CubeFace::PosY:
            return "+Y";
        case CubeFace::NegY:
            return "-Y";
        case CubeFace::PosZ:
            return "+Z";
        case CubeFace::NegZ:
            return "-Z";
    }
    return "?";
}

std::optional<CubeFace> parseCubeFace(std::string_view name) {
    for (CubeFace face : kAllCubeFaces)
        if (name == cubeFaceName(face)) return face;
    return std::nullopt;
}

CubeFaceBasis cubeFaceBasis(CubeFace face) {
    // Read off cubeFacePlaneDirection: forward = d(0, 0), sAxis = d(1, 0) - d(0, 0), ...
    switch (face) {
        case CubeFace::PosX:
            return {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}};
        case CubeFace::NegX:
            return {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}};
        case CubeFace::PosY:
            return {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}};
        case CubeFace::NegY:
            return {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}};
        case CubeFace::PosZ:
            return {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}};
        case CubeFace::NegZ:
            return {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}};
    }
    return {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}};
}

// ---------------------------------------------------------------------------------------------
// Resolution.

std::string validateHemicubeResolution(int64_t resolution) {
    std::string r = std::to_string(resolution);
    if (resolution <= 0)
        return "hemicube resolution " + r + " must be positive (an even number of texels >= 2)";
    if (resolution % 2 != 0)
        return "hemicube resolution " + r +
               " is odd: it must be even so that the horizon falls on a texel edge";
    if (resolution > kMaxHemicubeResolution)
        return "hemicube resolution " + r + " is too large (at most " +
               std::to_string(kMaxHemicubeResolution) + " texels per face side)";
    return "";
}

// ---------------------------------------------------------------------------------------------
// Directions.

Vec3 cubeFacePlaneDirection(CubeFace face, double sc, double tc) {
    switch (face) {
        case CubeFace::PosX:
            return {1.0, -tc, -sc};
        case CubeFace::NegX:
            return {-1.0, -tc, sc};
        case CubeFace::PosY:
            return {sc, 1.0, tc};
        case CubeFace::NegY:
            return {sc, -1.0, -tc};
        case CubeFace::PosZ:
            return {sc, -tc, 1.0};
        case CubeFace::NegZ:
            return {-sc, -tc, -1.0};
    }
    return {sc, -tc, 1.0};
}

Vec3 cubeFaceDirection(CubeFace face, double s, double t) {
    return cubeFacePlaneDirection(face, 2.0 * s - 1.0, 2.0 * t - 1.0);
}

Vec3 texelCenterDirection(CubeFace face, int i, int j, int resolution) {
    // 2 (i + 0.5) / R - 1 = (2i + 1 - R) / R, exact in the numerator.
    double sc = static_cast<double>(2 * i + 1 - resolution) / resolution;
    double tc = static_cast<double>(2 * j + 1 - resolution) / resolution;
    return cubeFacePlaneDirection(face, sc, tc);
}

std::optional<CubeFaceCoord> directionToCubeFace(const Vec3& d) {
    if (!isFiniteVec(d) || isZeroVec(d)) return std::nullopt;
    double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
    CubeFace face;
    double sc, tc, ma;
    if (ax >= ay && ax >= az) {
        ma = ax;
        if (d.x > 0) {
            face = CubeFace::PosX, sc = -d.z, tc = -d.y;
        } else {
            face = CubeFace::NegX, sc = d.z, tc = -d.y;
        }
    } else if (ay >= az) {
        ma = ay;
        if (d.y > 0) {
            face = CubeFace::PosY, sc = d.x, tc = d.z;
        } else {
            face = CubeFace::NegY, sc = d.x, tc = -d.z;
        }
    } else {
        ma = az;
        if (d.z > 0) {
            face = CubeFace::PosZ, sc = d.x, tc = -d.y;
        } else {
            face = CubeFace::NegZ, sc = -d.x, tc = -d.y;
        }
    }
    // |sc|, |tc| <= ma, so the quotients lie in [-1, 1] exactly.
    double s = 0.5 * (sc / ma + 1.0), t = 0.5 * (tc / ma + 1.0);
    return CubeFaceCoord{face, std::clamp(s, 0.0, 1.0), std::clamp(t, 0.0, 1.0)};
}

std::optional<CubeTexel> directionToTexel(const Vec3& direction, int resolution) {
    if (resolution <= 0) return std::nullopt;
    std::optional<CubeFaceCoord> c = directionToCubeFace(direction);
    if (!c) return std::nullopt;
    int i = std::clamp(static_cast<int>(std::floor(c->s * resolution)), 0, resolution - 1);
    int j = std::clamp(static_cast<int>(std::floor(c->t * resolution)), 0, resolution - 1);
    return CubeTexel{c->face, i, j};
}

// ---------------------------------------------------------------------------------------------
// Horizon.

TexelRange localTexelRange(CubeFace face, int resolution) {
    int r = resolution, h = resolution / 2;
    switch (face) {
        case CubeFace::PosX:
            return {0, h, 0, r};  // z = -sc > 0: s < 1/2
        case CubeFace::NegX:
            return {h, r, 0, r};  // z = sc > 0: s > 1/2
        case CubeFace::PosY:
            return {0, r, h, r};  // z = tc > 0: t > 1/2
        case CubeFace::NegY:
            return {0, r, 0, h};  // z = -tc > 0: t < 1/2
        case CubeFace::PosZ:
            return {0, r, 0, r};  // z = 1
        case CubeFace::NegZ:
            return {0, 0, 0, 0};  // z = -1
    }
    return {};
}

TexelRange fullTexelRange(int resolution) {
    return {0, resolution, 0, resolution};
}

bool aboveHorizon(CubeFace face, int i, int j, int resolution) {
    return localTexelRange(face, resolution).contains(i, j);
}

// ---------------------------------------------------------------------------------------------
// Weights.

double planeRectSolidAngle(double x0, double y0, double x1, double y1) {
    return rectFromCorners(solidAngleCorner(x0, y0), solidAngleCorner(x1, y0),
                           solidAngleCorner(x0, y1), solidAngleCorner(x1, y1));
}

double planeRectCosineIntegral(double x0, double y0, double x1, double y1) {
    return rectFromCorners(topCosineCorner(x0, y0), topCosineCorner(x1, y0),
                           topCosineCorner(x0, y1), topCosineCorner(x1, y1));
}

double sidePlaneRectCosineIntegral(double u0, double a0, double u1, double a1) {
    return 0.5 * (sideCosineBand(u0, u1, a1) - sideCosineBand(u0, u1, a0));
}

double texelSolidAngle(int i, int j, int resolution) {
    return planeRectSolidAngle(cornerCoordinate(i, resolution), cornerCoordinate(j, resolution),
                               cornerCoordinate(i + 1, resolution),
                               cornerCoordinate(j + 1, resolution));
}

namespace {

// The side-face texel of a local frame as (u-index k from the horizon, a-index m) in the shared
// side layout, where u in [corner(h + k), corner(h + k + 1)] runs along the frame's +z and
// a in [corner(m), corner(m + 1)]; see docs/hemicube.md. False below the horizon, on +Z, -Z.
bool sideTexel(CubeFace face, int i, int j, int resolution, int* k, int* m) {
    if (face == CubeFace::PosZ || face == CubeFace::NegZ) return false;
    if (!aboveHorizon(face, i, j, resolution)) return false;
    int r = resolution, h = resolution / 2;
    switch (face) {
        case CubeFace::PosX:
            // u = -sc, a = -tc
            *k = h - 1 - i, *m = r - 1 - j;
            break;
        case CubeFace::NegX:
            // u = sc, a = -tc
            *k = i - h, *m = r - 1 - j;
            break;
        case CubeFace::PosY:
            // u = tc, a = sc
            *k = j - h, *m = i;
            break;
        case CubeFace::NegY:
            // u = -tc, a = sc
            *k = h - 1 - j, *m = i;
            break;
        default:
            return false;
    }
    return true;
}

}  // namespace

double texelCosineWeight(CubeFace face, int i, int j, int resolution) {
    if (face == CubeFace::PosZ) {
        if (!aboveHorizon(face, i, j, resolution)) return 0;
        return kInvPi * planeRectCosineIntegral(cornerCoordinate(i, resolution),
                                                cornerCoordinate(j, resolution),
                                                cornerCoordinate(i + 1, resolution),
                                                cornerCoordinate(j + 1, resolution));
    }
    int k, m;
    if (!sideTexel(face, i, j, resolution, &k, &m)) return 0;
    int h = resolution / 2;
    return kInvPi * sidePlaneRectCosineIntegral(cornerCoordinate(h + k, resolution),
                                                cornerCoordinate(m, resolution),
                                                cornerCoordinate(h + k + 1, resolution),
                                                cornerCoordinate(m + 1, resolution));
}

uint64_t hemicubeWeightsBytes(int resolution) {
    const uint64_t r = resolution > 0 ? static_cast<uint64_t>(resolution) : 0, n = r + 1;
    return (7 * r * r + 2 * n * n + r / 2 * n) * sizeof(double);
}

HemicubeWeights::HemicubeWeights(int resolution) : resolution_(resolution) {
    std::string problem = validateHemicubeResolution(resolution);
    if (problem.empty())
        problem =
            memoryProblem("the hemicube weight table of resolution " + std::to_string(resolution),
                          hemicubeWeightsBytes(resolution));
    if (!problem.empty()) throw std::invalid_argument(problem);
    const int r = resolution, h = resolution / 2, n = r + 1;
    const size_t texels = static_cast<size_t>(r) * r;

    std::vector<double> corner(n);
    for (int k = 0; k < n; ++k) corner[k] = cornerCoordinate(k, r);

    // Corner antiderivatives on the (R+1)^2 grid (index b * n + a for x = corner[a],
    // y = corner[b]); for the side faces, the cancellation-free u-bands below.
    std::vector<double> solidCorner(static_cast<size_t>(n) * n);
    std::vector<double> topCorner(static_cast<size_t>(n) * n);
    for (int b = 0; b < n; ++b)
        for (int a = 0; a < n; ++a) {
            solidCorner[static_cast<size_t>(b) * n + a] = solidAngleCorner(corner[a], corner[b]);
            topCorner[static_cast<size_t>(b) * n + a] = topCosineCorner(corner[a], corner[b]);
        }
    // sideBand[k * n + m]: sideCosineBand over u in [corner(h + k), corner(h + k + 1)]
    // (k = 0 .. h-1, from the horizon up) at a = corner(m) (m = 0 .. R).
    std::vector<double> sideBand(static_cast<size_t>(h) * n);
    for (int k = 0; k < h; ++k)
        for (int m = 0; m < n; ++m)
            sideBand[static_cast<size_t>(k) * n + m] =
                sideCosineBand(corner[h + k], corner[h + k + 1], corner[m]);
    // The rectangle [a, a+1] x [b, b+1] of a corner grid f[b * width + a], corners in the order
    // of the free functions (first coordinate along a).
    auto rect = [](const std::vector<double>& f, int width, int a, int b) {
        auto at = [&](int aa, int bb) { return f[static_cast<size_t>(bb) * width + aa]; };
        return rectFromCorners(at(a, b), at(a + 1, b), at(a, b + 1), at(a + 1, b + 1));
    };

    solidAngle_.resize(texels);
    for (CubeFace face : kAllCubeFaces) cosine_[cubeFaceIndex(face)].assign(texels, 0.0);
    std::vector<double>& top = cosine_[cubeFaceIndex(CubeFace::PosZ)];
    for (int j = 0; j < r; ++j)
        for (int i = 0; i < r; ++i) {
            size_t index = static_cast<size_t>(j) * r + i;
            solidAngle_[index] = rect(solidCorner, n, i, j);
            top[index] = kInvPi * rect(topCorner, n, i, j);
        }
    for (CubeFace face : {CubeFace::PosX, CubeFace::NegX, CubeFace::PosY, CubeFace::NegY}) {
        std::vector<double>& w = cosine_[cubeFaceIndex(face)];
        TexelRange range = localTexelRange(face, r);
        for (int j = range.j0; j < range.j1; ++j)
            for (int i = range.i0; i < range.i1; ++i) {
                int k = 0, m = 0;
                sideTexel(face, i, j, r, &k, &m);
                const double* band = &sideBand[static_cast<size_t>(k) * n];
                w[static_cast<size_t>(j) * r + i] = kInvPi * (0.5 * (band[m + 1] - band[m]));
            }
    }

    CompensatedSum all;
    for (double v : solidAngle_) all.add(v);
    faceSolid_ = all.value();
    for (CubeFace face : kAllCubeFaces) {
        int f = cubeFaceIndex(face);
        CompensatedSum local, cosine;
        TexelRange range = localTexelRange(face, r);
        for (int j = range.j0; j < range.j1; ++j)
            for (int i = range.i0; i < range.i1; ++i)
                local.add(solidAngle_[static_cast<size_t>(j) * r + i]);
        for (double v : cosine_[f]) cosine.add(v);
        faceLocalSolid_[f] = local.value();
        faceCosine_[f] = cosine.value();
    }
}

const std::vector<double>& HemicubeWeights::solidAngles(CubeFace) const {
    return solidAngle_;
}

double HemicubeWeights::solidAngle(CubeFace, int i, int j) const {
    return solidAngle_[static_cast<size_t>(j) * resolution_ + i];
}

double HemicubeWeights::localSolidAngle(CubeFace face, int i, int j) const {
    return aboveHorizon(face, i, j, resolution_) ? solidAngle(face, i, j) : 0.0;
}

const std::vector<double>& HemicubeWeights::cosineWeights(CubeFace face) const {
    return cosine_[cubeFaceIndex(face)];
}

double HemicubeWeights::cosineWeight(CubeFace face, int i, int j) const {
    return cosine_[cubeFaceIndex(face)][static_cast<size_t>(j) * resolution_ + i];
}

double HemicubeWeights::faceSolidAngle(CubeFace) const {
    return faceSolid_;
}

double HemicubeWeights::faceLocalSolidAngle(CubeFace face) const {
    return faceLocalSolid_[cubeFaceIndex(face)];
}

double HemicubeWeights::faceCosineWeight(CubeFace face) const {
    return faceCosine_[cubeFaceIndex(face)];
}

std::shared_ptr<const HemicubeWeights> sharedHemicubeWeights(int resolution) {
    static std::mutex mutex;
    static std::map<int, std::weak_ptr<const HemicubeWeights>> cache;
    std::string problem = validateHemicubeResolution(resolution);
    if (!problem.empty()) throw std::invalid_argument(problem);
    std::lock_guard<std::mutex> lock(mutex);
    std::weak_ptr<const HemicubeWeights>& slot = cache[resolution];
    std::shared_ptr<const HemicubeWeights> weights = slot.lock();
    if (!weights) {
        weights = std::make_shared<const HemicubeWeights>(resolution);
        slot = weights;
    }
    return weights;
}

// ---------------------------------------------------------------------------------------------
// Frames.

Vec3 HemicubeFrame::toFrame(const Vec3& w) const {
    return {glm::dot(w, x), glm::dot(w, y), glm::dot(w, z)};
}

Vec3 HemicubeFrame::texelDirection(CubeFace face, int i, int j, int resolution) const {
    return glm::normalize(toWorld(texelCenterDirection(face, i, j, resolution)));
}

Mat4 HemicubeFrame::frameToWorld() const {
    Mat4 m(1.0);
    m[0] = glm::dvec4(x, 0);
    m[1] = glm::dvec4(y, 0);
    m[2] = glm::dvec4(z, 0);
    m[3] = glm::dvec4(origin, 1);
    return m;
}

std::string validateHemicubeFrame(const Vec3& position, const Vec3& view, const Vec3& up) {
    std::string problem = checkPosition(position);
    if (problem.empty()) problem = checkDirection(view, "view direction");
    if (problem.empty()) problem = checkUp(view, up);
    return problem;
}

std::optional<HemicubeFrame> HemicubeFrame::fromView(const Vec3& position, const Vec3& view,
                                                     const Vec3& up, std::string* error) {
    std::string problem = validateHemicubeFrame(position, view, up);
    if (!problem.empty()) return fail(error, problem);
    HemicubeFrame frame;
    frame.origin = position;
    frame.z = safeNormalize(view);
    const Vec3 side = glm::cross(safeNormalize(up), frame.z);
    frame.x = glm::normalize(side);
    // An up nearly parallel to the view (|side| down to the 1e-12 tolerance) leaves side's
    // rounding (~1e-16 absolute) in x, tilted off z by up to 1e-16 / |side| after normalizing
    // (6e-6 at |side| = 2e-11): one more Gram-Schmidt step keeps the frame orthonormal to
    // ~1e-16. Not needed (and not done, so those frames keep their bits) for |side| >= 1/2.
    if (glm::length(side) < 0.5)
        frame.x = glm::normalize(frame.x - glm::dot(frame.x, frame.z) * frame.z);
    frame.y = glm::cross(frame.z, frame.x);
    frame.local = true;
    return frame;
}

std::optional<HemicubeFrame> HemicubeFrame::fromNormal(const Vec3& position, const Vec3& normal,
                                                       std::string* error) {
    std::string problem = checkPosition(position);
    if (problem.empty()) problem = checkDirection(normal, "normal");
    if (!problem.empty()) return fail(error, problem);
    HemicubeFrame frame;
    frame.origin = position;
    frame.z = safeNormalize(normal);
    orthonormalBasis(frame.z, &frame.x, &frame.y);
    frame.local = true;
    return frame;
}

std::optional<HemicubeFrame> HemicubeFrame::fromViewOrNormal(const Vec3& position, const Vec3& view,
                                                             const Vec3& up, std::string* error,
                                                             bool* usedFallback) {
    if (usedFallback) *usedFallback = false;
    std::string problem = checkPosition(position);
    if (problem.empty()) problem = checkDirection(view, "view direction");
    if (!problem.empty()) return fail(error, problem);
    if (checkUp(view, up).empty()) return fromView(position, view, up, error);
    if (usedFallback) *usedFallback = true;
    return fromNormal(position, view, error);
}

std::optional<HemicubeFrame> HemicubeFrame::global(const Vec3& position, std::string* error) {
    std::string problem = checkPosition(position);
    if (!problem.empty()) return fail(error, problem);
    HemicubeFrame frame;
    frame.origin = position;
    frame.local = false;
    return frame;
}

}  // namespace pbrt
