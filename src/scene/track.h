// src/scene/track.h: one animated scene value, keyed at frames and interpolated between them.
//
// Scalars and vectors interpolate component by component: `step` holds the last key, `linear`,
// `smooth` (smoothstep ease, 3u^2 - 2u^3) and centripetal `catmull-rom` (Barry & Goldman's
// pyramid with knot spacing |P(i+1) - P(i)|^0.5, Yuksel et al. 2011). Orientation tracks are unit
// quaternions interpolated with SLERP between two keys (seed eq. 22) and squad through three or
// more (QuaternionSpline in interpolation.h). Before the first key and after the last, a track
// holds its end key.
#pragma once

#include <string>
#include <vector>

namespace qjulia::scene {

enum class Interpolation { Step, Linear, Smooth, CatmullRom, Slerp };

// The names the scene file uses, in enum order.
const std::vector<std::string>& interpolationNames();

struct Keyframe {
    double frame = 0;
    std::vector<double> value;  // 1 (scalar), 3 (vector) or 4 (quaternion) numbers
};

struct Track {
    std::string key;  // the scene key path it drives, e.g. fractal.c or light.0.intensity
    Interpolation mode = Interpolation::Linear;
    std::vector<Keyframe> keys;  // at strictly increasing frames, all of one size
};

// The track's value at `frame` (any real frame number).
std::vector<double> evaluate(const Track& track, double frame);

}  // namespace qjulia::scene
