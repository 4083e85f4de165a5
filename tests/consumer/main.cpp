// tests/consumer/main.cpp: uses the installed algebra and kernels as a user's program would (as
// README shows), and checks what they return; exit 0 only when every check holds.
#include <qjulia/interpolation.h>
#include <qjulia/kernels.h>
#include <qjulia/rotation.h>

#include <cmath>
#include <cstdio>
#include <vector>

int main() {
    using namespace qjulia;
    int failures = 0;
    auto check = [&](bool ok, const char* what) {
        if (!ok) std::fprintf(stderr, "consumer: %s failed\n", what), ++failures;
    };

    // A quarter turn about z, halfway by SLERP, turns x by 45 degrees.
    const Quaternion<double> quarter = fromAxisAngle(Vec3<double>{0, 0, 1}, std::acos(-1.0) / 2);
    const Vec3<double> turned =
        rotate(slerp(Quaternion<double>{1, 0, 0, 0}, quarter, 0.5), {1, 0, 0});
    check(
        std::abs(turned.x - std::sqrt(0.5)) < 1e-12 && std::abs(turned.y - std::sqrt(0.5)) < 1e-12,
        "slerp and rotate");

    // The classic Julia set: a point far outside has a positive estimate, the origin of the
    // classic c is inside (estimate 0), on every kernel this CPU offers and the scalar one.
    const PreparedFractal<float> fractal = prepareFractal(FractalParams<float>{});
    const std::vector<float> x{1.4f, 0.0f}, y{0.0f, 0.0f}, z{0.0f, 0.0f};
    std::vector<float> de(2, -1);
    DistanceOutputs<float> out;
    out.distance = de.data();
    std::vector<Kernel> kernels = availableSimdKernels();
    kernels.push_back(Kernel::scalar());
    for (Kernel kernel : kernels) {
        de.assign(2, -1);
        evaluateDistance(fractal, x.data(), y.data(), z.data(), x.size(), out, kernel);
        check(de[0] > 0.01f && de[0] < 1.4f, "distance outside");
        check(de[1] == 0.0f, "distance inside");
    }
    std::printf("consumer: %zu kernels, %d failures\n", kernels.size(), failures);
    return failures == 0 ? 0 : 1;
}
