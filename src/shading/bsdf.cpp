#include "shading/bsdf.h"

#include <algorithm>
#include <cmath>

namespace pbrt {

namespace {
inline float cosTheta(const glm::vec3& w) {
    return w.z;
}
inline float cos2Theta(const glm::vec3& w) {
    return w.z * w.z;
}
inline float sin2Theta(const glm::vec3& w) {
    return std::max(0.0f, 1 - cos2Theta(w));
}
inline float tan2Theta(const glm::vec3& w) {
    return sin2Theta(w) / cos2Theta(w);
}
inline bool sameHemisphere(const glm::vec3& a, const glm::vec3& b) {
    return a.z * b.z > 0;
}
}  // namespace

float fresnelDielectric(float cosI, float eta) {
    cosI = std::clamp(cosI, -1.0f, 1.0f);
    if (cosI < 0) {
        eta = 1 / eta;
        cosI = -cosI;
    }
    const float sin2I = 1 - cosI * cosI;
    const float sin2T = sin2I / (eta * eta);
    if (sin2T >= 1) return 1;  // total internal reflection
    const float cosT = std::sqrt(std::max(0.0f, 1 - sin2T));
    const float parallel = (eta * cosI - cosT) / (eta * cosI + cosT);
    const float perpendicular = (cosI - eta * cosT) / (cosI + eta * cosT);
    return 0.5f * (parallel * parallel + perpendicular * perpendicular);
}

RGB fresnelConductor(float cosI, const RGB& eta, const RGB& k) {
    cosI = std::clamp(std::abs(cosI), 0.0f, 1.0f);
    const float cos2 = cosI * cosI, sin2 = 1 - cos2;
    RGB out;
    for (int c = 0; c < 3; ++c) {
        const float n2 = eta[c] * eta[c], k2 = k[c] * k[c];
        const float t0 = n2 - k2 - sin2;
        const float a2b2 = std::sqrt(std::max(0.0f, t0 * t0 + 4 * n2 * k2));
        const float t1 = a2b2 + cos2;
        const float a = std::sqrt(std::max(0.0f, 0.5f * (a2b2 + t0)));
        const float t2 = 2 * cosI * a;
        const float rs = (t1 - t2) / (t1 + t2);
        const float t3 = cos2 * a2b2 + sin2 * sin2;
        const float t4 = t2 * sin2;
        const float rp = rs * (t3 - t4) / (t3 + t4);
        out[c] = 0.5f * (rp + rs);
    }
    return out;
}

float TrowbridgeReitz::D(const glm::vec3& wh) const {
    const float c2 = cos2Theta(wh);
    if (c2 <= 0) return 0;
    const float t2 = tan2Theta(wh);
    if (!std::isfinite(t2)) return 0;
    const float a2 = alpha * alpha;
    const float e = 1 + t2 / a2;
    return 1 / (kPi * a2 * c2 * c2 * e * e);
}

float TrowbridgeReitz::lambda(const glm::vec3& w) const {
    const float t2 = tan2Theta(w);
    if (!std::isfinite(t2)) return 0;
    return (-1 + std::sqrt(1 + alpha * alpha * t2)) / 2;
}

glm::vec3 TrowbridgeReitz::sampleWh(const glm::vec2& u) const {
    // tan^2(theta) = alpha^2 u / (1 - u) inverts the CDF of D(wh) cos(theta_h).
    const float t2 = alpha * alpha * u.x / std::max(1e-7f, 1 - u.x);
    const float c = 1 / std::sqrt(1 + t2);
    const float s = std::sqrt(std::max(0.0f, 1 - c * c));
    const float phi = 2 * kPi * u.y;
    return {s * std::cos(phi), s * std::sin(phi), c};
}

bool BSDF::hasNonSpecular() const {
    for (int i = 0; i < count_; ++i)
        if (!lobes_[i].specular()) return true;
    return false;
}

bool BSDF::hasSpecular() const {
    for (int i = 0; i < count_; ++i)
        if (lobes_[i].specular()) return true;
    return false;
}

RGB BSDF::lobeF(const Lobe& lobe, const glm::vec3& wo, const glm::vec3& wi) const {
    // Reflection lobes only (f() has checked that wo and wi are on one side of the geometric
    // surface). The lobe is mirrored to wo's side: surfaces are two-sided. Diffuse lobes do not
    // also ask for one side of the shading normal (as pbrt), so that interpolated normals do
    // not darken a smooth mesh's terminator; glossy ones do.
    glm::vec3 o = wo, i = wi;
    if (o.z < 0) {
        o.z = -o.z;
        i.z = -i.z;
    }
    if (lobe.kind == Lobe::Kind::Lambert) return lobe.color * kInvPi;
    if (lobe.kind != Lobe::Kind::OrenNayar && !sameHemisphere(wo, wi)) return RGB(0.0f);
    switch (lobe.kind) {
        case Lobe::Kind::OrenNayar: {
            const float sinI = std::sqrt(sin2Theta(i)), sinO = std::sqrt(sin2Theta(o));
            float maxCos = 0;
            if (sinI > 1e-4f && sinO > 1e-4f) {
                const float cosPhiI = i.x / sinI, sinPhiI = i.y / sinI;
                const float cosPhiO = o.x / sinO, sinPhiO = o.y / sinO;
                maxCos = std::max(0.0f, cosPhiI * cosPhiO + sinPhiI * sinPhiO);
            }
            float sinAlpha, tanBeta;
            if (std::abs(i.z) > std::abs(o.z)) {
                sinAlpha = sinO;
                tanBeta = sinI / std::abs(i.z);
            } else {
                sinAlpha = sinI;
                tanBeta = sinO / std::abs(o.z);
            }
            return lobe.color * kInvPi * (lobe.orenA + lobe.orenB * maxCos * sinAlpha * tanBeta);
        }
        case Lobe::Kind::MicrofacetDielectric:
        case Lobe::Kind::MicrofacetConductor: {
            const float cosO = o.z, cosI = i.z;
            if (cosO <= 0 || cosI <= 0) return RGB(0.0f);
            glm::vec3 wh = o + i;
            if (wh.x == 0 && wh.y == 0 && wh.z == 0) return RGB(0.0f);
            wh = glm::normalize(wh);
            const TrowbridgeReitz distribution{lobe.alpha};
            const float cosH = glm::dot(i, wh);
            const RGB fresnel = lobe.kind == Lobe::Kind::MicrofacetDielectric
                                    ? RGB(fresnelDielectric(cosH, lobe.eta.r))
                                    : fresnelConductor(cosH, lobe.eta, lobe.k);
            return lobe.color * fresnel *
                   (distribution.D(wh) * distribution.G(o, i) / (4 * cosO * cosI));
        }
        default:
            return RGB(0.0f);
    }
}

float BSDF::lobePdf(const Lobe& lobe, const glm::vec3& wo, const glm::vec3& wi) const {
    if (!sameHemisphere(wo, wi)) return 0;
    glm::vec3 o = wo, i = wi;
    if (o.z < 0) {
        o.z = -o.z;
        i.z = -i.z;
    }
    switch (lobe.kind) {
        case Lobe::Kind::Lambert:
        case Lobe::Kind::OrenNayar:
            return i.z * kInvPi;
        case Lobe::Kind::MicrofacetDielectric:
        case Lobe::Kind::MicrofacetConductor: {
            glm::vec3 wh = o + i;
            if (wh.x == 0 && wh.y == 0 && wh.z == 0) return 0;
            wh = glm::normalize(wh);
            const TrowbridgeReitz distribution{lobe.alpha};
            const float d = glm::dot(o, wh);
            if (d <= 0) return 0;
            return distribution.D(wh) * std::abs(wh.z) / (4 * d);
        }
        default:
            return 0;
    }
}

bool BSDF::lobeSample(const Lobe& lobe, const glm::vec3& wo, const glm::vec2& u, float uExtra,
                      BSDFSample* out) const {
    const float side = wo.z < 0 ? -1.0f : 1.0f;
    glm::vec3 o = wo;
    o.z *= side;
    glm::vec3 i;
    switch (lobe.kind) {
        case Lobe::Kind::Lambert:
        case Lobe::Kind::OrenNayar:
            i = cosineHemisphere(u);
            break;
        case Lobe::Kind::MicrofacetDielectric:
        case Lobe::Kind::MicrofacetConductor: {
            const glm::vec3 wh = TrowbridgeReitz{lobe.alpha}.sampleWh(u);
            i = -o + 2 * glm::dot(o, wh) * wh;
            if (i.z <= 0) return false;
            break;
        }
        case Lobe::Kind::SpecularReflection:
        case Lobe::Kind::SpecularConductor: {
            i = glm::vec3(-o.x, -o.y, o.z);
            const float c = std::max(i.z, 1e-7f);
            const RGB fresnel = lobe.kind == Lobe::Kind::SpecularConductor
                                    ? fresnelConductor(c, lobe.eta, lobe.k)
                                    : RGB(1.0f);
            out->wi = frame_.toWorld(glm::vec3(i.x, i.y, i.z * side));
            out->f = lobe.color * fresnel / c;
            out->pdf = 1;
            out->specular = true;
            out->transmission = false;
            return true;
        }
        case Lobe::Kind::SpecularDielectric: {
            // Entering if wo is on the outside (the geometric normal's side).
            const glm::vec3 woWorld = frame_.toWorld(wo);
            const bool entering = glm::dot(woWorld, ng_) > 0;
            const float eta = entering ? lobe.eta.r : 1 / lobe.eta.r;  // inside / outside of wo
            const float cosO = std::abs(wo.z);
            const float fresnel = fresnelDielectric(cosO, eta);
            if (uExtra < fresnel) {
                i = glm::vec3(-o.x, -o.y, o.z);
                out->wi = frame_.toWorld(glm::vec3(i.x, i.y, i.z * side));
                out->f = lobe.color * fresnel / std::max(cosO, 1e-7f);
                out->pdf = fresnel;
                out->transmission = false;
            } else {
                const float sin2T = (1 - cosO * cosO) / (eta * eta);
                if (sin2T >= 1) return false;
                const float cosT = std::sqrt(1 - sin2T);
                // Refracted direction on the far side of wo's hemisphere.
                i = glm::vec3(-o.x / eta, -o.y / eta, -cosT);
                out->wi = frame_.toWorld(glm::vec3(i.x, i.y, i.z * side));
                // Radiance is scaled by (eta_i / eta_t)^2 crossing the interface.
                out->f = lobe.color2 * (1 - fresnel) / (eta * eta) / std::max(cosT, 1e-7f);
                out->pdf = 1 - fresnel;
                out->transmission = true;
            }
            out->specular = true;
            return out->pdf > 0;
        }
    }
    out->wi = frame_.toWorld(glm::vec3(i.x, i.y, i.z * side));
    out->specular = false;
    out->transmission = false;
    return true;
}

RGB BSDF::f(const glm::vec3& woWorld, const glm::vec3& wiWorld) const {
    // Reflection only (no non-specular transmission lobes here): both on one side of ng.
    if (glm::dot(woWorld, ng_) * glm::dot(wiWorld, ng_) <= 0) return RGB(0.0f);
    const glm::vec3 wo = frame_.toLocal(woWorld), wi = frame_.toLocal(wiWorld);
    RGB sum(0.0f);
    for (int i = 0; i < count_; ++i)
        if (!lobes_[i].specular()) sum += lobeF(lobes_[i], wo, wi);
    return sum;
}

float BSDF::pdf(const glm::vec3& woWorld, const glm::vec3& wiWorld) const {
    const glm::vec3 wo = frame_.toLocal(woWorld), wi = frame_.toLocal(wiWorld);
    float sum = 0;
    int n = 0;
    for (int i = 0; i < count_; ++i) {
        if (lobes_[i].specular()) continue;
        sum += lobePdf(lobes_[i], wo, wi);
        ++n;
    }
    return n > 0 ? sum / static_cast<float>(n) : 0.0f;
}

bool BSDF::sample(const glm::vec3& woWorld, float uLobe, const glm::vec2& u, bool nonSpecularOnly,
                  BSDFSample* out) const {
    int candidates[kMaxLobes], n = 0;
    for (int i = 0; i < count_; ++i)
        if (!(nonSpecularOnly && lobes_[i].specular())) candidates[n++] = i;
    if (n == 0) return false;
    const int pick = std::min(static_cast<int>(uLobe * static_cast<float>(n)), n - 1);
    // The rest of uLobe, rescaled: the glass lobe's reflect-or-refract choice.
    const float uExtra =
        std::min(uLobe * static_cast<float>(n) - static_cast<float>(pick), 0.99999994f);
    const Lobe& lobe = lobes_[candidates[pick]];
    const glm::vec3 wo = frame_.toLocal(woWorld);
    if (wo.z == 0) return false;
    if (!lobeSample(lobe, wo, u, uExtra, out)) return false;
    if (lobe.specular()) {
        out->pdf /= static_cast<float>(n);
        return true;
    }
    // A sampled direction on the wrong side of the geometric surface carries nothing.
    out->f = f(woWorld, out->wi);
    out->pdf = 0;
    int nonSpecular = 0;
    const glm::vec3 wi = frame_.toLocal(out->wi);
    for (int i = 0; i < n; ++i) {
        const Lobe& l = lobes_[candidates[i]];
        if (l.specular()) continue;
        out->pdf += lobePdf(l, wo, wi);
        ++nonSpecular;
    }
    out->pdf /= static_cast<float>(n);
    (void)nonSpecular;
    return out->pdf > 0;
}

}  // namespace pbrt
