// src/scene/track.cpp: evaluating animation tracks at a frame.
#include "src/scene/track.h"

#include <qjulia/interpolation.h>

#include <algorithm>
#include <cmath>

namespace qjulia::scene {

const std::vector<std::string>& interpolationNames() {
    static const std::vector<std::string> names{"step", "linear", "smooth", "catmull-rom", "slerp"};
    return names;
}

namespace {

// ---- Centripetal Catmull-Rom -----------------------------------------------------------------

double distance(const std::vector<double>& a, const std::vector<double>& b) {
    double sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(sum);
}

std::vector<double> mix(const std::vector<double>& a, const std::vector<double>& b, double ta,
                        double tb, double t) {
    std::vector<double> out(a.size());
    const double span = tb - ta;
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = ((tb - t) * a[i] + (t - ta) * b[i]) / span;
    return out;
}

// The segment from p1 to p2 at u in [0, 1], with neighbours p0 and p3.
std::vector<double> catmullRom(const std::vector<double>& p0, const std::vector<double>& p1,
                               const std::vector<double>& p2, const std::vector<double>& p3,
                               double u) {
    // Coincident keys would give a zero knot interval; a floor keeps the pyramid defined, and the
    // segment then degenerates gracefully toward linear.
    auto knot = [](const std::vector<double>& a, const std::vector<double>& b) {
        return std::max(std::sqrt(distance(a, b)), 1e-9);
    };
    const double t0 = 0, t1 = t0 + knot(p0, p1), t2 = t1 + knot(p1, p2), t3 = t2 + knot(p2, p3);
    const double t = t1 + u * (t2 - t1);
    const auto a1 = mix(p0, p1, t0, t1, t), a2 = mix(p1, p2, t1, t2, t),
               a3 = mix(p2, p3, t2, t3, t);
    const auto b1 = mix(a1, a2, t0, t2, t), b2 = mix(a2, a3, t1, t3, t);
    return mix(b1, b2, t1, t2, t);
}

// The end segments need a phantom neighbour: the reflection of the next key through the end key.
std::vector<double> reflect(const std::vector<double>& end, const std::vector<double>& inner) {
    std::vector<double> out(end.size());
    for (std::size_t i = 0; i < end.size(); ++i) out[i] = 2 * end[i] - inner[i];
    return out;
}

// ---- Orientation ------------------------------------------------------------------------------

std::vector<double> evaluateRotation(const Track& track, double frame) {
    std::vector<double> times;
    std::vector<Quaternion<double>> keys;
    for (const Keyframe& k : track.keys) {
        times.push_back(k.frame);
        keys.push_back({k.value[0], k.value[1], k.value[2], k.value[3]});
    }
    const Quaternion<double> q = QuaternionSpline<double>(times, keys).evaluate(frame);
    return {q.w, q.x, q.y, q.z};
}

}  // namespace

// ---- Evaluation ------------------------------------------------------------------------------

std::vector<double> evaluate(const Track& track, double frame) {
    const std::vector<Keyframe>& keys = track.keys;
    if (track.mode == Interpolation::Slerp) return evaluateRotation(track, frame);
    if (frame <= keys.front().frame) return keys.front().value;
    if (frame >= keys.back().frame) return keys.back().value;
    std::size_t i = 0;
    while (frame >= keys[i + 1].frame) ++i;
    const Keyframe &from = keys[i], &to = keys[i + 1];
    if (frame == from.frame) return from.value;  // keys are hit exactly, in every mode
    double u = (frame - from.frame) / (to.frame - from.frame);
    switch (track.mode) {
        case Interpolation::Step:
            return from.value;
        case Interpolation::Smooth:
            u = u * u * (3 - 2 * u);
            [[fallthrough]];
        case Interpolation::Linear: {
            std::vector<double> out(from.value.size());
            for (std::size_t c = 0; c < out.size(); ++c)
                out[c] = from.value[c] + u * (to.value[c] - from.value[c]);
            return out;
        }
        case Interpolation::CatmullRom: {
            const std::vector<double> before =
                i > 0 ? keys[i - 1].value : reflect(from.value, to.value);
            const std::vector<double> after =
                i + 2 < keys.size() ? keys[i + 2].value : reflect(to.value, from.value);
            return catmullRom(before, from.value, to.value, after, u);
        }
        case Interpolation::Slerp:
            break;
    }
    return from.value;
}

}  // namespace qjulia::scene
