// src/render/fractal_geometry.cpp: Embree's packets of rays marched to a fractal.
#include "src/render/fractal_geometry.h"

#include <cmath>
#include <vector>

namespace qjulia::render {

embree::Bounds FractalGeometry::bounds() const {
    if (bounds_.empty) return {{0, 0, 0}, {0, 0, 0}, true};
    const Vec3<double> c =
        toWorld(transform_, Vec3<double>{bounds_.center.x, bounds_.center.y, bounds_.center.z});
    // Like the renderer's own clip: a little beyond the sphere, so grazing surfaces are kept.
    const double r = bounds_.radius * kSphereMargin * transform_.scale;
    return {c - Vec3<double>{r, r, r}, c + Vec3<double>{r, r, r}, false, c, r};
}

void FractalGeometry::trace(const embree::RayPacket& packet, unsigned mask) const {
    const auto* context = reinterpret_cast<const QueryContext*>(packet.context());
    const unsigned n = packet.size();
    if (context->packetSizes && n <= 16) ++(*context->packetSizes)[n];

    // Per thread, and used only between here and the march below, which never calls back into
    // Embree: one callback at a time per thread.
    thread_local MarchRequest request;
    thread_local MarchResult result;
    thread_local std::vector<unsigned> lane;
    thread_local std::vector<double> worldPerObject;  // Embree t units per object distance
    request.clear();
    request.placeHits = !packet.anyHit();
    lane.clear();
    worldPerObject.clear();
    for (unsigned i = 0; i < n; ++i) {
        if (!packet.active(i, mask)) continue;
        const Vec3<double> d = packet.direction(i);
        const double speed = length(d);  // Embree rays need not have unit directions
        if (!(speed > 0)) continue;
        const double scale = transform_.scale / speed;
        ObjectRay r;
        if (!clip(packet.origin(i), d / speed, double(packet.tfar(i)) * speed, r)) continue;
        const double t0 = std::max(r.t0, packet.tnear(i) / scale), t1 = r.t1;
        if (!(t1 > t0)) continue;
        // eps(t) = base + slope t in world distance is base / s + slope t' in object distance.
        const unsigned id = packet.id(i);
        const float epsBase = context->laneEpsBase ? context->laneEpsBase[id] : context->epsBase;
        const float epsSlope =
            context->laneEpsSlope ? context->laneEpsSlope[id] : context->epsSlope;
        request.add(r.origin, r.direction, t0, t1, epsBase / transform_.scale, epsSlope);
        lane.push_back(i);
        worldPerObject.push_back(scale);
    }
    if (lane.empty()) return;
    marcher_->march(request, result, context->stats);
    for (std::size_t k = 0; k < lane.size(); ++k) {
        if (!result.hit[k]) continue;
        const unsigned i = lane[k];
        const float t = float(result.t[k] * worldPerObject[k]);
        if (!(t <= packet.tfar(i))) continue;
        packet.recordHit(i, t, {0, 0, 0});
    }
}

}  // namespace qjulia::render
