// src/scene/polygon.cpp
#include "src/scene/polygon.h"

#include <cmath>

namespace qjulia::scene {

namespace {

struct Point2 {
    double x, y;
};

double cross2(const Point2& o, const Point2& a, const Point2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Whether p lies inside or on triangle abc, which winds counter-clockwise.
bool inTriangle(const Point2& p, const Point2& a, const Point2& b, const Point2& c) {
    return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}

void addTriangle(uint32_t a, uint32_t b, uint32_t c, std::vector<std::array<uint32_t, 3>>& out) {
    if (a == b || b == c || a == c) return;  // no area
    out.push_back({a, b, c});
}

}  // namespace

void triangulatePolygon(const std::vector<Vec3<float>>& positions,
                        const std::vector<uint32_t>& polygon,
                        std::vector<std::array<uint32_t, 3>>& out) {
    const std::size_t n = polygon.size();
    if (n < 3) return;
    if (n == 3) return addTriangle(polygon[0], polygon[1], polygon[2], out);

    // Newell's normal: the polygon's orientation, robust to collinear and concave corners.
    Vec3<double> normal{0, 0, 0};
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3<float>& a = positions[polygon[i]];
        const Vec3<float>& b = positions[polygon[(i + 1) % n]];
        normal.x += (double(a.y) - b.y) * (double(a.z) + b.z);
        normal.y += (double(a.z) - b.z) * (double(a.x) + b.x);
        normal.z += (double(a.x) - b.x) * (double(a.y) + b.y);
    }
    // Project along the normal's largest axis, keeping the winding counter-clockwise.
    const double ax = std::abs(normal.x), ay = std::abs(normal.y), az = std::abs(normal.z);
    const int drop = ax >= ay && ax >= az ? 0 : ay >= az ? 1 : 2;
    const double sign = normal[drop] < 0 ? -1 : 1;
    std::vector<Point2> flat(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3<float>& p = positions[polygon[i]];
        const double u = drop == 0 ? p.y : drop == 1 ? p.z : p.x;
        const double v = drop == 0 ? p.z : drop == 1 ? p.x : p.y;
        flat[i] = {u, v * sign};
    }

    std::vector<std::size_t> remaining(n);
    for (std::size_t i = 0; i < n; ++i) remaining[i] = i;
    while (remaining.size() > 3) {
        const std::size_t m = remaining.size();
        bool clipped = false;
        for (std::size_t k = 0; k < m && !clipped; ++k) {
            const std::size_t ia = remaining[(k + m - 1) % m], ib = remaining[k],
                              ic = remaining[(k + 1) % m];
            const Point2 &a = flat[ia], &b = flat[ib], &c = flat[ic];
            if (cross2(a, b, c) <= 0) continue;  // a reflex (or flat) corner is no ear
            bool empty = true;
            for (std::size_t j = 0; j < m && empty; ++j) {
                const std::size_t ip = remaining[j];
                if (ip == ia || ip == ib || ip == ic) continue;
                const Point2& p = flat[ip];
                // A corner at the same place as the ear's own (a polygon touching itself)
                // does not block it.
                const bool shared = (p.x == a.x && p.y == a.y) || (p.x == b.x && p.y == b.y) ||
                                    (p.x == c.x && p.y == c.y);
                if (!shared && inTriangle(p, a, b, c)) empty = false;
            }
            if (!empty) continue;
            addTriangle(polygon[ia], polygon[ib], polygon[ic], out);
            remaining.erase(remaining.begin() + std::ptrdiff_t(k));
            clipped = true;
        }
        if (!clipped) break;  // crosses itself, or is flat: no ear left
    }
    for (std::size_t k = 1; k + 1 < remaining.size(); ++k)
        addTriangle(polygon[remaining[0]], polygon[remaining[k]], polygon[remaining[k + 1]], out);
}

}  // namespace qjulia::scene
