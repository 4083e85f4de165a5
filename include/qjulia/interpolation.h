// qjulia/interpolation.h: spherical interpolation of rotations (seed §5) and keyframe splines.
//
// - Slerp(q1, q2; u) = q1 (q1^-1 q2)^u (eq. 21), and the closed form
//   q1 sin((1-u)θ)/sin θ + q2 sin(uθ)/sin θ with cos θ = q1.q2 (eq. 22). Both are computed here;
//   they agree, and eq. 22 is the one to use.
// - Squad (Shoemake 1985, the seed's ref. 4): a spline of slerps through timed keys, its angular
//   velocity continuous in time for any spacing of the keys.
#pragma once

#include <qjulia/error.h>
#include <qjulia/quaternion.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <tuple>
#include <utility>
#include <vector>

namespace qjulia {

// ---- Two-key interpolation -------------------------------------------------------------------

// Normalised linear interpolation: the fallback when the arc is too short for sin θ to divide.
template <typename T>
Quaternion<T> nlerp(const Quaternion<T>& q1, const Quaternion<T>& q2, T u) {
    return normalize(q1 * (T(1) - u) + q2 * u);
}

// Eq. 22 along the great arc from q1 to q2 as given, without choosing the shorter one. Squad needs
// this form: flipping a sign inside it would break the spline's continuity.
template <typename T>
Quaternion<T> slerpNoFlip(const Quaternion<T>& q1, const Quaternion<T>& q2, T u) {
    const T cosTheta = std::clamp(dot(q1, q2), T(-1), T(1));
    const T theta = std::acos(cosTheta);
    const T sinTheta = std::sin(theta);
    // Below this the weights lose more precision to the division than nlerp's chord error costs.
    constexpr T tiny = std::numeric_limits<T>::epsilon() > 1e-10 ? T(1e-3) : T(1e-6);
    if (sinTheta < tiny && cosTheta > 0) return nlerp(q1, q2, u);
    if (sinTheta < tiny) {
        // q2 = -q1, or nearly: every great circle through them is about as short; take the half
        // circle through a fixed perpendicular direction, so the result is deterministic, from q1
        // to -q1, and blend in the small offset q2 - (-q1) along the way, so that u = 1 ends at q2.
        const Quaternion<T> perpendicular{-q1.x, q1.w, -q1.z, q1.y};
        const T angle = u * std::numbers::pi_v<T>;
        return normalize(q1 * std::cos(angle) + perpendicular * std::sin(angle) + (q2 + q1) * u);
    }
    return q1 * (std::sin((T(1) - u) * theta) / sinTheta) + q2 * (std::sin(u * theta) / sinTheta);
}

// Eq. 22 along the shortest arc: q2 and -q2 are one rotation, so take the one nearer q1.
template <typename T>
Quaternion<T> slerp(const Quaternion<T>& q1, const Quaternion<T>& q2, T u) {
    return slerpNoFlip(q1, dot(q1, q2) < 0 ? -q2 : q2, u);
}

// Eq. 21, q1 (q1^-1 q2)^u, also along the shortest arc. Four products and a pow; kept as the
// definition that eq. 22 is tested against.
template <typename T>
Quaternion<T> slerpByPower(const Quaternion<T>& q1, const Quaternion<T>& q2, T u) {
    const Quaternion<T> target = dot(q1, q2) < 0 ? -q2 : q2;
    return q1 * pow(inverse(q1) * target, u);
}

// ---- Squad through keyframes -----------------------------------------------------------------

// Shoemake's inner control point for key q with neighbours `previous` and `next`:
// s = q exp(-(log(q^-1 next) + log(q^-1 previous)) / 4).
template <typename T>
Quaternion<T> squadControlPoint(const Quaternion<T>& previous, const Quaternion<T>& q,
                                const Quaternion<T>& next) {
    const Quaternion<T> qInverse = conjugate(q);
    const Quaternion<T> sum = log(qInverse * next) + log(qInverse * previous);
    return normalize(q * exp(sum * T(-0.25)));
}

// squad(q1, q2, s1, s2; u) = slerp(slerp(q1, q2; u), slerp(s1, s2; u); 2u(1 - u)).
template <typename T>
Quaternion<T> squad(const Quaternion<T>& q1, const Quaternion<T>& q2, const Quaternion<T>& s1,
                    const Quaternion<T>& s2, T u) {
    return slerpNoFlip(slerpNoFlip(q1, q2, u), slerpNoFlip(s1, s2, u), T(2) * u * (T(1) - u));
}

// The inner control points of key q for keys spaced unevenly in time: `previous` came hPrevious
// before it and `next` comes hNext after. Squad's velocity at a key is set by its control point,
// per unit of the segment's own parameter u, and u runs at 1/h in time; so one control point, as
// Shoemake's, gives a velocity in time that jumps at every key whose neighbouring intervals
// differ. Here the key's angular velocity ω (log space, in q's frame) is the chord from the
// previous key to the next over the time between them, and each side gets the control point
// that gives it ω, scaled by its own interval (Kochanek and Bartels' adjustment of the tangent
// for uneven spacing, which keeps the control points near the keys however uneven it is):
//   a = log(q^-1 next), b = log(q^-1 previous),  ω = (a - b) / (hPrevious + hNext),
//   incoming = q exp((-b - ω hPrevious) / 2),  outgoing = q exp((ω hNext - a) / 2).
// With equal intervals both are squadControlPoint's.
template <typename T>
std::pair<Quaternion<T>, Quaternion<T>> squadControlPoints(const Quaternion<T>& previous,
                                                           const Quaternion<T>& q,
                                                           const Quaternion<T>& next, T hPrevious,
                                                           T hNext) {
    const Quaternion<T> qInverse = conjugate(q);
    const Quaternion<T> a = log(qInverse * next), b = log(qInverse * previous);
    const Quaternion<T> omega = (a - b) / (hPrevious + hNext);
    const Quaternion<T> incoming = normalize(q * exp((-b - omega * hPrevious) * T(0.5)));
    const Quaternion<T> outgoing = normalize(q * exp((omega * hNext - a) * T(0.5)));
    return {incoming, outgoing};
}

// A rotation spline through keys at strictly increasing times: squad between neighbours, which
// passes through every key with an angular velocity continuous in time, however unevenly the keys
// are spaced (squadControlPoints). Before the first key and after the last it holds the end key.
template <typename T>
class QuaternionSpline {
  public:
    QuaternionSpline() = default;

    // Throws MathError when the sizes differ, there are no keys, a key is zero, or the times do
    // not increase.
    QuaternionSpline(std::vector<T> times, std::vector<Quaternion<T>> keys)
        : times_(std::move(times)), keys_(std::move(keys)) {
        if (keys_.empty() || keys_.size() != times_.size())
            throw MathError("spline needs one time per key and at least one key");
        for (std::size_t i = 1; i < times_.size(); ++i)
            if (!(times_[i] > times_[i - 1])) throw MathError("spline key times must increase");
        for (std::size_t i = 0; i < keys_.size(); ++i) {
            keys_[i] = normalize(keys_[i]);
            // Neighbours on the same hemisphere, so that each segment takes the shorter arc.
            if (i > 0 && dot(keys_[i - 1], keys_[i]) < 0) keys_[i] = -keys_[i];
        }
        incoming_ = keys_;
        outgoing_ = keys_;
        for (std::size_t i = 1; i + 1 < keys_.size(); ++i)
            std::tie(incoming_[i], outgoing_[i]) =
                squadControlPoints(keys_[i - 1], keys_[i], keys_[i + 1], times_[i] - times_[i - 1],
                                   times_[i + 1] - times_[i]);
    }

    std::size_t size() const { return keys_.size(); }
    const std::vector<Quaternion<T>>& keys() const { return keys_; }

    Quaternion<T> evaluate(T time) const {
        if (keys_.size() == 1 || time <= times_.front()) return keys_.front();
        if (time >= times_.back()) return keys_.back();
        std::size_t i = 0;
        while (time >= times_[i + 1]) ++i;
        const T u = (time - times_[i]) / (times_[i + 1] - times_[i]);
        if (keys_.size() == 2) return slerpNoFlip(keys_[0], keys_[1], u);
        return squad(keys_[i], keys_[i + 1], outgoing_[i], incoming_[i + 1], u);
    }

  private:
    std::vector<T> times_;
    std::vector<Quaternion<T>> keys_;
    // Each key's control points toward the segment before it and the segment after it.
    std::vector<Quaternion<T>> incoming_, outgoing_;
};

}  // namespace qjulia
