#include "media/equiangular.h"
#include <cmath>

namespace musa {

Equiangular::Equiangular(const Vec3f &o, const Vec3f &d, const Vec3f &c, float tMax) : tMax_(tMax) {
    // With delta the distance along the ray to the foot of the perpendicular from c, and
    // D the length of that perpendicular, t = delta + D tan(theta) for theta between
    // the angles of the segment's ends; theta is uniform.
    Vec3f oc = c - o;
    delta_ = dot(oc, d);
    // A ray through c itself would make the density a non-integrable 1 / (t - delta)^2:
    // a floor on D keeps it integrable (and the pdf consistent with the sampling).
    D_ = std::max(length(oc - d * delta_), 1e-5f * (1 + std::abs(delta_)));
    thetaA_ = std::atan2(-delta_, D_);
    thetaB_ = std::isfinite(tMax) ? std::atan2(tMax - delta_, D_) : 0.5f * kPi;
    valid_ = tMax > 0 && thetaB_ > thetaA_ && std::isfinite(D_) && std::isfinite(delta_);
}

bool Equiangular::sample(float u, float &t, float &pdfOut) const {
    if (!valid_) return false;
    float theta = thetaA_ + u * (thetaB_ - thetaA_);
    t = delta_ + D_ * std::tan(theta);
    if (!(t >= 0 && t < tMax_)) return false;
    pdfOut = pdf(t);
    return pdfOut > 0;
}

float Equiangular::pdf(float t) const {
    if (!valid_ || !(t >= 0 && t < tMax_)) return 0;
    float x = t - delta_;
    return D_ / ((thetaB_ - thetaA_) * (D_ * D_ + x * x));
}

}  // namespace musa
