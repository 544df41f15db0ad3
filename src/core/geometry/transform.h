// Transforms as pbrt defines them, on GLM double matrices (column-major, M * v).
//
// pbrt's scene files describe a left-handed world; LookAt builds the world-to-camera matrix
// exactly as pbrt-v2/v3 do (camera +x = normalize(cross(up, view)), +y = cross(view, x),
// +z = view), so images come out the same way round as pbrt's.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace pbrt {

using Mat4 = glm::dmat4;
using Vec3 = glm::dvec3;

Mat4 translateMatrix(const Vec3& delta);
Mat4 scaleMatrix(const Vec3& s);
// Rotation by angle (degrees) about axis (need not be unit), right-hand rule, as pbrt.
Mat4 rotateMatrix(double degrees, const Vec3& axis);
// World-to-camera. Returns false (and leaves out untouched) when up is parallel to the view
// direction or eye == look: the caller reports the error with its location.
bool lookAtMatrix(const Vec3& eye, const Vec3& look, const Vec3& up, Mat4* out,
                  Mat4* cameraToWorld = nullptr);

// A transform with its inverse. Each directive supplies its own exact inverse (translate by
// -d, the transposed rotation, LookAt's directly built camera-to-world) and products compose
// both, as pbrt keeps m and mInv: so the camera transform of a LookAt is exact, not an inverse
// of an inverse.
struct TransformPair {
    Mat4 m{1.0}, inverse{1.0};
    TransformPair operator*(const TransformPair& o) const { return {m * o.m, o.inverse * inverse}; }
    TransformPair inverted() const { return {inverse, m}; }
};
// The 16 numbers of pbrt's Transform/ConcatTransform, in file order (pbrt stores them
// transposed: the first four are the first column).
Mat4 matrixFromPbrt(const double v[16]);

Vec3 transformPoint(const Mat4& m, const Vec3& p);  // with homogeneous divide
Vec3 transformVector(const Mat4& m, const Vec3& v);
// Normals transform by the inverse transpose; pass the inverse of the point transform.
Vec3 transformNormal(const Mat4& inverse, const Vec3& n);

bool isFinite(const Mat4& m);
// True if the transform flips handedness (negative determinant of the 3x3 part).
bool swapsHandedness(const Mat4& m);

// A right-handed orthonormal basis (x, y) completing unit vector z; stable for all z
// (Duff et al. 2017). Used where only a direction is known.
void orthonormalBasis(const Vec3& z, Vec3* x, Vec3* y);

}  // namespace pbrt
