// src/embree/reach.h: whether a ray, or a cone of rays from one point, can reach an infinite plane
// or a ball at all: the conservative tests that let the renderer skip occlusion rays which
// cannot be blocked (a floor's shadow rays toward a sun above it, its occlusion rays far from
// everything else).
//
// "Conservative" means false only when no ray can: every test is padded by far more than the
// float rounding of what Embree is given (origins and directions as floats), so a skipped ray is
// one Embree would have reported open.
#pragma once

#include <qjulia/vec.h>

#include <algorithm>
#include <cmath>

namespace qjulia::embree {

// Rays from `origin` in every direction within the half-angle of the unit `axis`, each over the
// stretch [0, tFar]: a soft light's shadow rays, or a hit's ambient-occlusion hemisphere. A lone
// ray is a cone of half-angle 0.
struct RayCone {
    Vec3<double> origin, axis;
    double cosHalfAngle = 1, sinHalfAngle = 0;
    double tFar = 0;

    static RayCone ray(const Vec3<double>& origin, const Vec3<double>& direction, double tFar) {
        return {origin, direction, 1, 0, tFar};
    }
    // halfAngle in radians, in [0, pi].
    static RayCone around(const Vec3<double>& origin, const Vec3<double>& axis, double halfAngle,
                          double tFar) {
        return {origin, axis, std::cos(halfAngle), std::sin(halfAngle), tFar};
    }
};

namespace reach {

// Slack on a unit direction's components: floats carry 6e-8 of relative error.
constexpr double kDirectionSlack = 1e-6;

// Slack on a position near `a` and `b`: the float rounding of their coordinates, many times over.
inline double positionSlack(const Vec3<double>& a, const Vec3<double>& b) {
    const double extent = std::max(
        {std::abs(a.x), std::abs(a.y), std::abs(a.z), std::abs(b.x), std::abs(b.y), std::abs(b.z)});
    return 1e-6 * (1 + extent);
}

// The range [low, high] of cos(angle to n) over the cone's directions, for a unit n.
inline void cosineRange(const RayCone& cone, const Vec3<double>& n, double& low, double& high) {
    const double c = std::clamp(dot(n, cone.axis), -1.0, 1.0), s = std::sqrt(1 - c * c);
    // The angle to n spans [theta - alpha, theta + alpha], clamped to [0, pi]; cos falls on it.
    low = cone.cosHalfAngle <= -c ? -1.0 : c * cone.cosHalfAngle - s * cone.sinHalfAngle;
    high = c >= cone.cosHalfAngle ? 1.0 : c * cone.cosHalfAngle + s * cone.sinHalfAngle;
}

// Whether some ray of the cone may meet the plane through `point` with unit normal `normal`.
inline bool coneMayCrossPlane(const RayCone& cone, const Vec3<double>& point,
                              const Vec3<double>& normal) {
    const double height = dot(normal, cone.origin - point);
    const double slack = positionSlack(cone.origin, point);
    double low, high;
    cosineRange(cone, normal, low, high);
    // Along a ray of the cone the height changes at a rate in [low, high]; over [0, tFar] it
    // sweeps [lowest, highest], and the ray meets the plane where that range holds 0.
    const double lowest = height + std::min(0.0, cone.tFar * (low - kDirectionSlack));
    const double highest = height + std::max(0.0, cone.tFar * (high + kDirectionSlack));
    return lowest <= slack && highest >= -slack;
}

// Whether some ray of the cone may enter the ball of `radius` around `centre`.
inline bool coneMayReachBall(const RayCone& cone, const Vec3<double>& centre, double radius) {
    const Vec3<double> toCentre = centre - cone.origin;
    const double distance = length(toCentre);
    const double padded = radius + positionSlack(cone.origin, centre);
    if (distance <= padded) return true;  // the origin is inside
    if (distance - padded > cone.tFar * (1 + kDirectionSlack)) return false;  // all stop short
    // The ball subtends a half-angle beta; a ray enters it within angle alpha + beta of the axis.
    const double sinBeta = padded / distance, cosBeta = std::sqrt(1 - sinBeta * sinBeta);
    if (cone.cosHalfAngle <= -cosBeta) return true;  // alpha + beta reaches pi: every direction
    const double cosSum = cone.cosHalfAngle * cosBeta - cone.sinHalfAngle * sinBeta;
    return dot(cone.axis, toCentre) / distance >= cosSum - kDirectionSlack;
}

// Whether the stretch [0, tFar] of the ray o + t d (d unit) may enter the ball: the cheap test
// for one ray, with no square root.
inline bool segmentMayEnterBall(const Vec3<double>& o, const Vec3<double>& d, double tFar,
                                const Vec3<double>& centre, double radius) {
    const Vec3<double> toCentre = centre - o;
    const double nearest = std::clamp(dot(toCentre, d), 0.0, tFar * (1 + kDirectionSlack));
    const double padded = radius + positionSlack(o, centre) + kDirectionSlack * nearest;
    return lengthSquared(toCentre - d * nearest) <= padded * padded;
}

}  // namespace reach

}  // namespace qjulia::embree
