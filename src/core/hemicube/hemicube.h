// The one definition of the hemicube and cube map: face order, per-face axes, texel centres,
// the horizon, exact per-texel weights and the frame the faces are expressed in. Cameras, GL
// integrators, films, tools and tests all use these; nothing else defines a face or a texel.
// docs/hemicube.md is the reference page (formulas, derivations, how they were verified).
//
// Faces follow the OpenGL cube-map order and orientation, in the frame's own axes:
//     index  face  direction of face coordinates (sc, tc) in [-1, 1]^2 (not normalized)
//       0     +X   ( 1, -tc, -sc)
//       1     -X   (-1, -tc,  sc)
//       2     +Y   (sc,   1,  tc)
//       3     -Y   (sc,  -1, -tc)
//       4     +Z   (sc, -tc,   1)
//       5     -Z   (-sc, -tc, -1)
// Texel (i, j) of an R x R face is column i, row j (0 <= i, j < R), centred at
// s = (i + 0.5) / R, t = (j + 0.5) / R, with sc = 2s - 1, tc = 2t - 1. Face arrays are
// row-major, row 0 first: texel (i, j) is at index j * R + i (texelIndex).
//
// A local frame (hemicube above a vertex: +z = view direction = normal) uses the +Z face whole
// and the upper halves (z > 0) of the four side faces; -Z is never used. R is even, so the
// horizon z = 0 falls on a texel edge and no texel straddles it:
//     +X: columns i <  R/2      -X: columns i >= R/2
//     +Y: rows    j >= R/2      -Y: rows    j <  R/2      +Z: all      -Z: none
// A global frame (cube map, world axes) uses all six faces.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/transform.h"

namespace pbrt {

// ---------------------------------------------------------------------------------------------
// Faces.

enum class CubeFace : int { PosX = 0, NegX = 1, PosY = 2, NegY = 3, PosZ = 4, NegZ = 5 };
constexpr int kCubeFaceCount = 6;
constexpr int kLocalFaceCount = 5;  // a local hemicube: every face but -Z
constexpr CubeFace kAllCubeFaces[kCubeFaceCount] = {CubeFace::PosX, CubeFace::NegX, CubeFace::PosY,
                                                    CubeFace::NegY, CubeFace::PosZ, CubeFace::NegZ};

constexpr int cubeFaceIndex(CubeFace face) {
    return static_cast<int>(face);
}
// The face of index 0..5; nullopt for any other index.
std::optional<CubeFace> cubeFaceFromIndex(int index);
// "+X", "-X", "+Y", "-Y", "+Z", "-Z".
const char* cubeFaceName(CubeFace face);
// Inverse of cubeFaceName (exact spelling); nullopt otherwise.
std::optional<CubeFace> parseCubeFace(std::string_view name);
// Whether a local hemicube uses the face at all (every face but -Z).
constexpr bool isLocalFace(CubeFace face) {
    return face != CubeFace::NegZ;
}

// A face's axes in its frame: direction(sc, tc) = forward + sc * sAxis + tc * tAxis.
// (sAxis, tAxis, -forward) is a right-handed rotation for every face, so a rasterizer can use
// view-matrix rows sAxis, tAxis, -forward (NDC x = sc, NDC y = tc, no winding flip); window
// pixel (i, j) as glReadPixels returns it (row 0 = bottom) is then texel (i, j).
struct CubeFaceBasis {
    Vec3 forward, sAxis, tAxis;
};
CubeFaceBasis cubeFaceBasis(CubeFace face);

// ---------------------------------------------------------------------------------------------
// Resolution.

constexpr int kMaxHemicubeResolution = 8192;
// "" when R is a valid per-face resolution (even, 2 <= R <= kMaxHemicubeResolution);
// otherwise a message saying what is wrong, e.g. "hemicube resolution 7 is odd: ...".
std::string validateHemicubeResolution(int64_t resolution);

constexpr int64_t texelIndex(int i, int j, int resolution) {
    return static_cast<int64_t>(j) * resolution + i;
}
// Texels a local hemicube computes (R^2 + 4 * R^2 / 2 = 3 R^2) and a global cube map (6 R^2).
constexpr int64_t localTexelCount(int resolution) {
    return 3 * static_cast<int64_t>(resolution) * resolution;
}
constexpr int64_t globalTexelCount(int resolution) {
    return 6 * static_cast<int64_t>(resolution) * resolution;
}

// ---------------------------------------------------------------------------------------------
// Directions (in the frame's axes, not normalized; the major component is exactly +-1).

// The direction through face coordinates sc, tc in [-1, 1] (the table above).
Vec3 cubeFacePlaneDirection(CubeFace face, double sc, double tc);
// The direction through continuous face coordinates s, t in [0, 1].
Vec3 cubeFaceDirection(CubeFace face, double s, double t);
// The direction through the centre of texel (i, j) of an R x R face.
Vec3 texelCenterDirection(CubeFace face, int i, int j, int resolution);
// Face coordinate of the centre of column (or row) i: (i + 0.5) / R.
constexpr double texelCenterCoordinate(int i, int resolution) {
    return (i + 0.5) / resolution;
}

struct CubeFaceCoord {
    CubeFace face;
    double s, t;  // in [0, 1]
};
struct CubeTexel {
    CubeFace face;
    int i, j;  // column, row
};

// The face a direction selects and where it pierces it, as OpenGL's cube-map lookup does: the
// component of largest magnitude picks the axis, its sign the face. Ties (a direction on a
// face edge or cube corner; the GL specification leaves them to the implementation) are
// resolved as Mesa does: x wins over y and z, y wins over z. Only the major component's sign
// matters, and it is never zero. nullopt for a zero or non-finite direction. The direction
// need not be normalized.
std::optional<CubeFaceCoord> directionToCubeFace(const Vec3& direction);
// The texel containing the direction: i = floor(s R), j = floor(t R), clamped to [0, R-1]
// (s = 1 belongs to column R-1). A direction exactly on the horizon (z = 0) lands on the
// texel edge and may fall on either side of it. nullopt as above, or for an invalid R.
std::optional<CubeTexel> directionToTexel(const Vec3& direction, int resolution);

// ---------------------------------------------------------------------------------------------
// The horizon of a local hemicube.

// Whether texel (i, j) of an R x R face lies above the local frame's horizon (z > 0 over the
// whole texel; see the table at the top). -Z: never.
bool aboveHorizon(CubeFace face, int i, int j, int resolution);

// A rectangle of texels [i0, i1) x [j0, j1); empty when i0 == i1 or j0 == j1.
struct TexelRange {
    int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
    bool empty() const { return i0 >= i1 || j0 >= j1; }
    int64_t count() const { return empty() ? 0 : static_cast<int64_t>(i1 - i0) * (j1 - j0); }
    bool contains(int i, int j) const { return i >= i0 && i < i1 && j >= j0 && j < j1; }
};
// The texels of a face a local hemicube computes (exactly those aboveHorizon accepts).
TexelRange localTexelRange(CubeFace face, int resolution);
// All R x R texels of a face (a global cube map).
TexelRange fullTexelRange(int resolution);

// ---------------------------------------------------------------------------------------------
// Exact weights (double precision; see docs/hemicube.md for the derivations).

// Solid angle of the rectangle [x0, x1] x [y0, y1] of a face plane at unit distance:
// the inclusion-exclusion sum of atan2(x y, sqrt(x^2 + y^2 + 1)) over its corners.
double planeRectSolidAngle(double x0, double y0, double x1, double y1);
// Integral of cos(theta) d(omega) about the face normal over that rectangle (the +Z face of a
// local frame): the integral of (1 + x^2 + y^2)^-2 dx dy. Not normalized.
double planeRectCosineIntegral(double x0, double y0, double x1, double y1);
// Integral of cos(theta) d(omega) about an axis lying in a side face's plane, over the rectangle
// u in [u0, u1], a in [a0, a1]; u is the in-plane coordinate along that axis (the local frame's
// +z), a the other one: the integral of u (1 + u^2 + a^2)^-2 du da. Not normalized; negative
// where u < 0. Evaluated in a form without cancellation across u (docs/hemicube.md), so thin
// texels at the horizon keep their relative precision.
double sidePlaneRectCosineIntegral(double u0, double a0, double u1, double a1);

// Solid angle (steradians) of texel (i, j); the same for every face.
double texelSolidAngle(int i, int j, int resolution);
// Cosine weight about the local frame's +z, normalized by pi: the five local faces' weights sum
// to 1. 0 for below-horizon texels and for -Z.
double texelCosineWeight(CubeFace face, int i, int j, int resolution);

// Bytes a HemicubeWeights table of resolution R takes while it is built: the 7 R^2 doubles it
// keeps and the (R+1)^2-corner grids it is computed from (2 (R+1)^2 + R/2 (R+1) doubles).
uint64_t hemicubeWeightsBytes(int resolution);

// Per-face weight tables of one resolution, computed once (from the corner antiderivatives on
// the (R+1)^2 texel-corner grid) and immutable afterwards: safe to read from any number of
// threads. Arrays are row-major (index j * R + i). Memory: 7 R^2 doubles (R = 512: 14.7 MB).
class HemicubeWeights {
  public:
    // Throws std::invalid_argument with validateHemicubeResolution's message, or, before
    // allocating, when hemicubeWeightsBytes(R) exceeds the machine's physical memory (R = 8192
    // needs 4.75 GiB), with the resolution and the memory needed.
    explicit HemicubeWeights(int resolution);

    int resolution() const { return resolution_; }

    // Solid angle of each texel of a face (steradians); the six faces sum to 4 pi. Every face
    // returns the same array (the solid angle depends on the texel's face coordinates only).
    const std::vector<double>& solidAngles(CubeFace face) const;
    double solidAngle(CubeFace face, int i, int j) const;
    // The solid angle where the texel is above the horizon, else 0: the local hemicube's texels
    // sum to 2 pi.
    double localSolidAngle(CubeFace face, int i, int j) const;

    // Cosine weight about the local frame's +z, normalized by pi; 0 below the horizon and on -Z.
    // The five local faces sum to 1.
    const std::vector<double>& cosineWeights(CubeFace face) const;
    double cosineWeight(CubeFace face, int i, int j) const;

    // Compensated sums over a face: all texels' solid angle, the above-horizon texels' solid
    // angle, and the cosine weights.
    double faceSolidAngle(CubeFace face) const;
    double faceLocalSolidAngle(CubeFace face) const;
    double faceCosineWeight(CubeFace face) const;

  private:
    int resolution_;
    std::vector<double> solidAngle_;
    std::vector<double> cosine_[kCubeFaceCount];  // -Z: all zeros
    double faceSolid_ = 0;
    double faceLocalSolid_[kCubeFaceCount] = {};
    double faceCosine_[kCubeFaceCount] = {};
};

// A shared, lazily built table per resolution (thread-safe); kept while someone holds it.
// Throws std::invalid_argument for an invalid resolution.
std::shared_ptr<const HemicubeWeights> sharedHemicubeWeights(int resolution);

// ---------------------------------------------------------------------------------------------
// The frame the faces are expressed in.

// Face directions d map to world as x * d.x + y * d.y + z * d.z. Built by fromView, the frame is
// pbrt's camera frame of LookAt(origin, origin + view, up) (transform.h: x = normalize(cross(up,
// z)), y = cross(z, x), z = normalize(view)), so camera space == hemicube frame and
// frameToWorld() is the camera-to-world matrix. x, y, z are orthonormal and right-handed
// (cross(x, y) == z).
struct HemicubeFrame {
    Vec3 origin{0.0};
    Vec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
    bool local = true;  // true: hemicube (5 faces, upper halves); false: cube map (6 faces)

    // Local (camera-space) direction to world and back; not normalized.
    Vec3 toWorld(const Vec3& d) const { return x * d.x + y * d.y + z * d.z; }
    Vec3 toFrame(const Vec3& w) const;
    // Unit world direction through the centre of texel (i, j).
    Vec3 texelDirection(CubeFace face, int i, int j, int resolution) const;
    // Columns x, y, z, origin (the camera-to-world matrix; its inverse is lookAtMatrix's).
    Mat4 frameToWorld() const;

    // A local frame looking along `view` with `up` as pbrt's LookAt. nullopt (and *error set,
    // if given) for a non-finite position, a zero or non-finite view, a zero or non-finite up,
    // or up parallel to view (the test of lookAtMatrix: |cross(unit up, unit view)| <= 1e-12).
    static std::optional<HemicubeFrame> fromView(const Vec3& position, const Vec3& view,
                                                 const Vec3& up, std::string* error = nullptr);
    // A local frame from the normal alone: z = normalize(normal), (x, y) from orthonormalBasis
    // (transform.h). nullopt (and *error) for a non-finite position or a zero or non-finite
    // normal.
    static std::optional<HemicubeFrame> fromNormal(const Vec3& position, const Vec3& normal,
                                                   std::string* error = nullptr);
    // fromView, with the documented fallback: when up is zero, non-finite or parallel to view,
    // fromNormal(position, view) instead (and *usedFallback = true). Fails only for a bad
    // position or view.
    static std::optional<HemicubeFrame> fromViewOrNormal(const Vec3& position, const Vec3& view,
                                                         const Vec3& up,
                                                         std::string* error = nullptr,
                                                         bool* usedFallback = nullptr);
    // A global frame: world axes at `position` (local = false). nullopt for a non-finite
    // position.
    static std::optional<HemicubeFrame> global(const Vec3& position, std::string* error = nullptr);
};

// The checks fromView makes, on their own: "" when fine, else the message.
std::string validateHemicubeFrame(const Vec3& position, const Vec3& view, const Vec3& up);

}  // namespace pbrt
