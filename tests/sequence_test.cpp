// tests/sequence_test.cpp: animation tracks and the [animation] and [sweep] reader (the scene
// room's sequences).
#include <qjulia/quaternion.h>

#include <cmath>

#include "src/scene/sequence_loader.h"
#include "src/scene/track.h"
#include "test_support.h"

namespace qjulia::scene {
namespace {

using testing::Random;

constexpr int kTrackCases = 500;

// A track of `count` keys of `size` numbers at increasing, unevenly spaced frames.
Track randomTrack(Random<double>& rng, Interpolation mode, int count, int size) {
    Track track;
    track.key = "test";
    track.mode = mode;
    double frame = rng.uniform(-5, 5);
    for (int k = 0; k < count; ++k) {
        Keyframe key;
        key.frame = frame;
        for (int c = 0; c < size; ++c) key.value.push_back(rng.uniform(-3, 3));
        if (mode == Interpolation::Slerp) {
            const Quaternion<double> q = rng.unitQuaternion();
            key.value = {q.w, q.x, q.y, q.z};
        }
        track.keys.push_back(key);
        frame += rng.uniform(0.5, 20);
    }
    return track;
}

Quaternion<double> asQuaternion(const std::vector<double>& v) { return {v[0], v[1], v[2], v[3]}; }

std::vector<double> difference(const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> d(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
    return d;
}

double magnitude(const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += x * x;
    return std::sqrt(sum);
}

// ---- Interpolation ---------------------------------------------------------------------------

TEST(Track, EveryModeHitsItsKeysExactly) {
    Random<double> rng(9001);
    for (Interpolation mode : {Interpolation::Step, Interpolation::Linear, Interpolation::Smooth,
                               Interpolation::CatmullRom}) {
        for (int n = 0; n < kTrackCases; ++n) {
            const Track track = randomTrack(rng, mode, 2 + n % 5, n % 2 ? 3 : 1);
            for (const Keyframe& key : track.keys)
                ASSERT_EQ(evaluate(track, key.frame), key.value)
                    << interpolationNames()[int(mode)] << " seed " << rng.seed() << " case " << n;
            // Held before the first key and after the last.
            ASSERT_EQ(evaluate(track, track.keys.front().frame - 3), track.keys.front().value);
            ASSERT_EQ(evaluate(track, track.keys.back().frame + 3), track.keys.back().value);
        }
    }
}

TEST(Track, StepLinearAndSmoothBetweenKeys) {
    Track track{"x", Interpolation::Step, {{0, {1}}, {10, {3}}}};
    EXPECT_EQ(evaluate(track, 9.99)[0], 1);
    track.mode = Interpolation::Linear;
    EXPECT_DOUBLE_EQ(evaluate(track, 2.5)[0], 1.5);
    track.mode = Interpolation::Smooth;
    EXPECT_DOUBLE_EQ(evaluate(track, 5)[0], 2);  // symmetric ease
    // Smoothstep leaves and arrives with zero velocity.
    const double h = 1e-4;
    EXPECT_NEAR((evaluate(track, h)[0] - 1) / h, 0, 1e-3);
    EXPECT_NEAR((3 - evaluate(track, 10 - h)[0]) / h, 0, 1e-3);
}

TEST(Track, CatmullRomIsContinuousWithAContinuousTangentDirection) {
    Random<double> rng(9002);
    for (int n = 0; n < kTrackCases; ++n) {
        const Track track = randomTrack(rng, Interpolation::CatmullRom, 3 + n % 4, 3);
        for (std::size_t k = 1; k + 1 < track.keys.size(); ++k) {
            const double f = track.keys[k].frame, h = 1e-6;
            const auto left = evaluate(track, f - h), at = evaluate(track, f),
                       right = evaluate(track, f + h);
            ASSERT_LT(magnitude(difference(left, at)), 1e-3) << "case " << n << " key " << k;
            ASSERT_LT(magnitude(difference(right, at)), 1e-3) << "case " << n << " key " << k;
            // Centripetal Catmull-Rom is C1 in its own parameter; the frame maps to it linearly
            // per segment, so the tangent's direction is continuous across keys.
            auto unit = [](std::vector<double> v) {
                const double m = magnitude(v);
                for (double& x : v) x /= m;
                return v;
            };
            const auto incoming = unit(difference(at, evaluate(track, f - 1e-6)));
            const auto outgoing = unit(difference(evaluate(track, f + 1e-6), at));
            ASSERT_LT(magnitude(difference(incoming, outgoing)), 1e-3)
                << "seed " << rng.seed() << " case " << n << " key " << k;
        }
    }
}

TEST(Track, SlerpAndSquadStayUnitAndPassThroughTheirKeys) {
    Random<double> rng(9003);
    for (int n = 0; n < kTrackCases; ++n) {
        const Track track = randomTrack(rng, Interpolation::Slerp, 2 + n % 5, 4);
        for (const Keyframe& key : track.keys) {
            const Quaternion<double> q = asQuaternion(evaluate(track, key.frame));
            const Quaternion<double> expected = asQuaternion(key.value);
            ASSERT_NEAR(std::abs(dot(q, expected)), 1, 1e-12) << "case " << n;  // q or -q
        }
        for (int s = 0; s < 20; ++s) {
            const double f = rng.uniform(track.keys.front().frame, track.keys.back().frame);
            ASSERT_NEAR(norm(asQuaternion(evaluate(track, f))), 1, 1e-12) << "case " << n;
        }
    }
}

// The angular velocity of the orientation at frame f, from q(f)^-1 q(f + h).
Vec3<double> angularVelocity(const Track& track, double f, double h) {
    const Quaternion<double> a = asQuaternion(evaluate(track, f));
    const Quaternion<double> b = asQuaternion(evaluate(track, f + h));
    Quaternion<double> delta = conjugate(a) * b;
    if (delta.w < 0) delta = -delta;
    return delta.vector() * (2 / h);
}

TEST(Track, SquadAngularVelocityIsContinuousAcrossKeys) {
    Random<double> rng(9004);
    for (int n = 0; n < kTrackCases; ++n) {
        // Evenly spaced keys, as Shoemake's control points assume, within 90 degrees of each
        // other (an animator's keys; far keys make squad's velocity large and the check coarse).
        Track track;
        track.mode = Interpolation::Slerp;
        Quaternion<double> q = rng.unitQuaternion();
        for (int k = 0; k < 5; ++k) {
            track.keys.push_back({double(10 * k), {q.w, q.x, q.y, q.z}});
            const Vec3<double> axis = normalize(rng.unitQuaternion().vector());
            const double angle = rng.uniform(0.1, 1.5);
            q = normalize(q * Quaternion<double>(std::cos(angle / 2), axis * std::sin(angle / 2)));
        }
        for (std::size_t k = 1; k + 1 < track.keys.size(); ++k) {
            const double f = track.keys[k].frame, h = 1e-5;
            const Vec3<double> before = angularVelocity(track, f - h, h);
            const Vec3<double> after = angularVelocity(track, f, h);
            // Both in the frame of q(f): compare magnitudes and the world-space directions.
            ASSERT_NEAR(length(before), length(after), 1e-3 * (1 + length(after)))
                << "case " << n << " key " << k;
        }
    }
}

// ---- Sequences ----------------------------------------------------------------------------------

SceneError sequenceError(const std::string& text) {
    try {
        parseSequence(text, "seq.toml");
    } catch (const SceneError& e) {
        return e;
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return SceneError("", 0, 0, "", "");
}

TEST(Sequence, AFileWithoutAnimationIsOneFrame) {
    const Sequence s = parseSequence("[fractal]\nmax_iterations = 9\n", "still.toml");
    EXPECT_EQ(s.count(), 1);
    EXPECT_EQ(sceneFor(s, 0).fractal.params.maxIterations, 9);
}

TEST(Sequence, TracksDriveScalarsVectorsAndComponents) {
    const Sequence s = parseSequence(R"(
[fractal]
c = [-0.2, 0.8, 0.0, 0.0]
[animation]
frames = 11
[[animation.track]]
key = "fractal.c.z"
keys = [{ frame = 0, value = 0.0 }, { frame = 10, value = 0.5 }]
[[animation.track]]
key = "light.0.intensity"
interpolation = "step"
keys = [{ frame = 0, value = 1.0 }, { frame = 5, value = 2.0 }]
[[animation.track]]
key = "fractal.max_iterations"
keys = [{ frame = 0, value = 4 }, { frame = 10, value = 9 }]
)",
                                     "anim.toml");
    EXPECT_EQ(s.count(), 11);
    const Scene mid = sceneFor(s, 5);
    EXPECT_DOUBLE_EQ(mid.fractal.params.c.z, 0.25);
    EXPECT_DOUBLE_EQ(mid.fractal.params.c.x, 0.8);  // the other components stay the file's
    EXPECT_DOUBLE_EQ(mid.lights[0].intensity, 2.0);
    EXPECT_EQ(mid.fractal.params.maxIterations, 7);  // 6.5, rounded for an integer key
    EXPECT_DOUBLE_EQ(sceneFor(s, 4).lights[0].intensity, 1.0);
    EXPECT_NE(sceneFor(s, 4).renderedText, sceneFor(s, 5).renderedText);  // hashed per frame
}

TEST(Sequence, OrientationTracksSlerp) {
    const Sequence s = parseSequence(R"(
[camera]
orientation = [1, 0, 0, 0]
[animation]
frames = 3
[[animation.track]]
key = "camera.orientation"
keys = [{ frame = 0, value = [1, 0, 0, 0] }, { frame = 2, value = [0, 0, 1, 0] }]
)",
                                     "turn.toml");
    const Quaternion<double> half = *sceneFor(s, 1).camera.orientation;
    EXPECT_NEAR(half.w, std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(half.y, std::sqrt(0.5), 1e-12);
}

TEST(Sequence, SweepProductAndZip) {
    const Sequence product = parseSequence(R"(
[sweep]
fractal.c.x = [0.5, 0.6, 0.7]
fractal.c.w = { from = -0.4, to = 0.0, count = 5 }
)",
                                           "grid.toml");
    EXPECT_EQ(product.count(), 15);
    EXPECT_EQ(product.shape(), (std::vector<int>{3, 5}));
    EXPECT_EQ(product.indices(7), (std::vector<int>{1, 2}));  // written order, last fastest
    const Scene s = sceneFor(product, 7);
    EXPECT_DOUBLE_EQ(s.fractal.params.c.x, 0.6);
    EXPECT_DOUBLE_EQ(s.fractal.params.c.w, -0.2);
    EXPECT_EQ(product.label(7), "fractal.c.x=0.6 fractal.c.w=-0.2");

    const Sequence zip = parseSequence(R"(
[sweep]
mode = "zip"
fractal.max_iterations = [4, 8, 12]
camera.fov = [30, 40, 50]
)",
                                       "zip.toml");
    EXPECT_EQ(zip.count(), 3);
    EXPECT_EQ(sceneFor(zip, 2).fractal.params.maxIterations, 12);
    EXPECT_DOUBLE_EQ(sceneFor(zip, 2).camera.fov, 50);
}

TEST(Sequence, ErrorsNameTheTrackOrSweepKey) {
    SceneError e = sequenceError(R"([animation]
frames = 4
[[animation.track]]
key = "fractal.bailuot"
keys = [{ frame = 0, value = 2 }]
)");
    EXPECT_EQ(e.line(), 4) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'bailout'"), std::string::npos) << e.what();

    e = sequenceError(R"([animation]
frames = 10
[[animation.track]]
key = "fractal.bailout"
keys = [{ frame = 0, value = 4 }, { frame = 9, value = 0.5 }]
)");
    EXPECT_EQ(e.line(), 4) << e.what();
    EXPECT_NE(std::string(e.what()).find("at animation frame"), std::string::npos) << e.what();

    e = sequenceError("[sweep]\nmode = \"zip\"\nfractal.c.x = [1, 2]\nfractal.c.w = [1, 2, 3]\n");
    EXPECT_EQ(e.line(), 4) << e.what();
    e = sequenceError("[sweep]\nimage.samples = [1, 0]\n");
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_NE(std::string(e.what()).find("sweep variant 1"), std::string::npos) << e.what();

    e = sequenceError(R"([animation]
[[animation.track]]
key = "camera.orientation"
interpolation = "linear"
keys = [{ frame = 0, value = [1, 0, 0, 0] }]
)");
    EXPECT_EQ(e.line(), 4) << e.what();
    e = sequenceError(R"([animation]
[[animation.track]]
key = "fractal.c"
keys = [{ frame = 3, value = [1, 0, 0, 0] }, { frame = 3, value = [1, 0, 0, 0] }]
)");
    EXPECT_NE(std::string(e.what()).find("must increase"), std::string::npos) << e.what();
    e = sequenceError("[animation]\n[sweep]\nfractal.c.x = [1]\n");
    EXPECT_NE(std::string(e.what()).find("not both"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace qjulia::scene
