// src/explore/c_plane.cpp
#include "src/explore/c_plane.h"

#include <qjulia/kernels.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace qjulia::explore {

namespace {

double& component(Quaterniond& q, int axis) {
    return axis == 0 ? q.w : axis == 1 ? q.x : axis == 2 ? q.y : q.z;
}

double componentOf(const Quaterniond& q, int axis) {
    return axis == 0 ? q.w : axis == 1 ? q.x : axis == 2 ? q.y : q.z;
}

Quaterniond unit(int axis) {
    Quaterniond q{0, 0, 0, 0};
    component(q, axis) = 1;
    return q;
}

}  // namespace

bool parsePlane(const std::string& name, int& axisA, int& axisB) {
    static const std::string axes = "wxyz";
    if (name.size() != 2) return false;
    const auto a = axes.find(name[0]), b = axes.find(name[1]);
    if (a == std::string::npos || b == std::string::npos || a == b) return false;
    axisA = int(a);
    axisB = int(b);
    return true;
}

Quaterniond cOfPixel(const CPlaneView& view, double px, double py) {
    Quaterniond c = view.c;
    const double step = view.span / view.size;
    component(c, view.axisA) = view.centerA + (px - 0.5 * view.size) * step;
    component(c, view.axisB) = view.centerB + (0.5 * view.size - py) * step;
    return c;
}

util::Framebuffer cPlaneImage(const CPlaneView& view) {
    // The Mandelbrot formula on the slice q = origin + u e_A + v e_B: the plane through c.
    FractalParams<double> params;
    params.formula = FractalFormula::Mandelbrot;
    params.power = view.power;
    params.bailout = view.bailout;
    params.maxIterations = view.iterations;
    Quaterniond origin = view.c;
    component(origin, view.axisA) = 0;
    component(origin, view.axisB) = 0;
    int third = 0;
    while (third == view.axisA || third == view.axisB) ++third;
    params.slice.origin = origin;
    params.slice.basis[0] = unit(view.axisA);
    params.slice.basis[1] = unit(view.axisB);
    params.slice.basis[2] = unit(third);
    const PreparedFractal<double> fractal = prepareFractal(params);

    const std::size_t count = std::size_t(view.size) * view.size;
    std::vector<double> x(count), y(count), z(count, 0.0), smooth(count), distance(count);
    std::vector<int32_t> iterations(count);
    for (int py = 0; py < view.size; ++py)
        for (int px = 0; px < view.size; ++px) {
            const Quaterniond c = cOfPixel(view, px + 0.5, py + 0.5);
            x[std::size_t(py) * view.size + px] = componentOf(c, view.axisA);
            y[std::size_t(py) * view.size + px] = componentOf(c, view.axisB);
        }
    DistanceOutputs<double> outputs;
    outputs.distance = distance.data();
    outputs.iterations = iterations.data();
    outputs.smoothIterations = smooth.data();
    evaluateDistance(fractal, x.data(), y.data(), z.data(), count, outputs, Kernel::automatic());

    util::Framebuffer image;
    image.width = image.height = view.size;
    image.rgba.resize(count * 4);
    for (std::size_t i = 0; i < count; ++i) {
        float r = 0.01f, g = 0.012f, b = 0.02f;  // inside: near black
        if (iterations[i] <= view.iterations) {
            // Dark far out, brightening toward the boundary, where the count climbs.
            const double t = smooth[i] / (view.iterations + 1);
            r = float(std::min(1.0, 2.2 * t));
            g = float(std::min(1.0, 1.3 * t));
            b = float(0.01 + 0.5 * t * (1 - t));
        }
        image.rgba[4 * i + 0] = r;
        image.rgba[4 * i + 1] = g;
        image.rgba[4 * i + 2] = b;
        image.rgba[4 * i + 3] = 1;
    }
    return image;
}

}  // namespace qjulia::explore
