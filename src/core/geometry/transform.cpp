#include "core/geometry/transform.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace pbrt {

Mat4 translateMatrix(const Vec3& d) {
    Mat4 m(1.0);
    m[3] = glm::dvec4(d, 1.0);
    return m;
}

Mat4 scaleMatrix(const Vec3& s) {
    Mat4 m(1.0);
    m[0][0] = s.x;
    m[1][1] = s.y;
    m[2][2] = s.z;
    return m;
}

Mat4 rotateMatrix(double degrees, const Vec3& axis) {
    double len = glm::length(axis);
    Vec3 a = len > 0 ? axis / len : Vec3(0, 0, 1);
    double theta = degrees * (M_PI / 180.0);
    double s = std::sin(theta), c = std::cos(theta);
    // Row-major r[row][col], then stored column-major.
    double r[3][3] = {
        {a.x * a.x + (1 - a.x * a.x) * c, a.x * a.y * (1 - c) - a.z * s,
         a.x * a.z * (1 - c) + a.y * s},
        {a.x * a.y * (1 - c) + a.z * s, a.y * a.y + (1 - a.y * a.y) * c,
         a.y * a.z * (1 - c) - a.x * s},
        {a.x * a.z * (1 - c) - a.y * s, a.y * a.z * (1 - c) + a.x * s,
         a.z * a.z + (1 - a.z * a.z) * c},
    };
    Mat4 m(1.0);
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) m[col][row] = r[row][col];
    return m;
}

bool lookAtMatrix(const Vec3& eye, const Vec3& look, const Vec3& up, Mat4* out,
                  Mat4* cameraToWorldOut) {
    Vec3 view = look - eye;
    double viewLength = glm::length(view);
    double upLength = glm::length(up);
    if (!(viewLength > 0) || !(upLength > 0)) return false;
    Vec3 dir = view / viewLength;
    Vec3 left = glm::cross(up / upLength, dir);
    double leftLength = glm::length(left);
    if (!(leftLength > 1e-12)) return false;
    left /= leftLength;
    // As HemicubeFrame::fromView: for an up nearly parallel to the view, the rounding of the
    // short cross product tilts `left` off `dir` by up to 1e-16 / leftLength; one more
    // Gram-Schmidt step keeps the camera frame orthonormal.
    if (leftLength < 0.5) left = glm::normalize(left - glm::dot(left, dir) * dir);
    Vec3 newUp = glm::cross(dir, left);
    Mat4 cameraToWorld(1.0);
    cameraToWorld[0] = glm::dvec4(left, 0);
    cameraToWorld[1] = glm::dvec4(newUp, 0);
    cameraToWorld[2] = glm::dvec4(dir, 0);
    cameraToWorld[3] = glm::dvec4(eye, 1);
    *out = glm::inverse(cameraToWorld);
    if (cameraToWorldOut) *cameraToWorldOut = cameraToWorld;
    return true;
}

Mat4 matrixFromPbrt(const double v[16]) {
    // pbrt: Matrix4x4(tr[0], tr[4], tr[8], tr[12], tr[1], ...) i.e. v[4*c + r] = m[r][c].
    Mat4 m;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m[c][r] = v[4 * c + r];
    return m;
}

Vec3 transformPoint(const Mat4& m, const Vec3& p) {
    glm::dvec4 h = m * glm::dvec4(p, 1.0);
    if (h.w == 1.0) return Vec3(h);
    return Vec3(h) / h.w;
}

Vec3 transformVector(const Mat4& m, const Vec3& v) {
    return Vec3(m * glm::dvec4(v, 0.0));
}

Vec3 transformNormal(const Mat4& inverse, const Vec3& n) {
    return glm::transpose(glm::dmat3(inverse)) * n;
}

bool isFinite(const Mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

bool swapsHandedness(const Mat4& m) {
    return glm::determinant(glm::dmat3(m)) < 0;
}

void orthonormalBasis(const Vec3& z, Vec3* x, Vec3* y) {
    double sign = std::copysign(1.0, z.z);
    double a = -1.0 / (sign + z.z);
    double b = z.x * z.y * a;
    *x = Vec3(1.0 + sign * z.x * z.x * a, sign * b, -sign * z.x);
    *y = Vec3(b, sign + z.y * z.y * a, -z.y);
}

}  // namespace pbrt
