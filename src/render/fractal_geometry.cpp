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

bool FractalGeometry::addRay(MarchRequest& request, const Vec3<double>& o, const Vec3<double>& d,
                             float tnear, float tfar, float epsBase, float epsSlope,
                             double& tPerObject) const {
    const double speed = length(d);  // Embree rays need not have unit directions
    if (!(speed > 0)) return false;
    const double scale = transform_.scale / speed;
    ObjectRay r;
    if (!clip(o, d / speed, double(tfar) * speed, r)) return false;
    const double t0 = std::max(r.t0, tnear / scale), t1 = r.t1;
    if (!(t1 > t0)) return false;
    // eps(t) = base + slope t in world distance is base / s + slope t' in object distance.
    request.add(r.origin, r.direction, t0, t1, epsBase / transform_.scale, epsSlope);
    tPerObject = scale;
    return true;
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
    thread_local std::vector<double> tPerObject;
    request.clear();
    request.placeHits = !packet.anyHit();
    lane.clear();
    tPerObject.clear();
    for (unsigned i = 0; i < n; ++i) {
        if (!packet.active(i, mask)) continue;
        const unsigned id = packet.id(i);
        const float epsBase = context->laneEpsBase ? context->laneEpsBase[id] : context->epsBase;
        const float epsSlope =
            context->laneEpsSlope ? context->laneEpsSlope[id] : context->epsSlope;
        double factor;
        if (!addRay(request, packet.origin(i), packet.direction(i), packet.tnear(i), packet.tfar(i),
                    epsBase, epsSlope, factor))
            continue;
        lane.push_back(i);
        tPerObject.push_back(factor);
    }
    if (lane.empty()) return;
    marcher_->march(request, result, context->stats);
    for (std::size_t k = 0; k < lane.size(); ++k) {
        if (!result.hit[k]) continue;
        const unsigned i = lane[k];
        if (!hitWithin(result.t[k], tPerObject[k], packet.tfar(i))) continue;
        const float t = float(result.t[k] * tPerObject[k]);
        packet.recordHit(i, t, {0, 0, 0});
    }
}

}  // namespace qjulia::render
