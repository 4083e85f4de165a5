// src/render/tracing.cpp
#include "src/render/tracing.h"

#include <algorithm>
#include <limits>

#include "src/render/sphere_clip.h"

namespace qjulia::render {

namespace {

constexpr int kPacket = 16;  // Embree's widest packet; rtcIntersect16 and rtcOccluded16

// Whether any of rays [start, start + count) may reach a surface before its tFar (scene.h).
bool anyMayReachSurface(const Context& c, const std::vector<Vec3<double>>& origin,
                        const std::vector<Vec3<double>>& direction, const std::vector<double>& tFar,
                        std::size_t start, std::size_t count) {
    for (std::size_t i = start; i < start + count; ++i)
        if (c.embree->mayReachSurface(origin[i], direction[i], tFar[i])) return true;
    return false;
}

}  // namespace

void clipRaysToFractal(const FractalGeometry& f, const Vec3<double>* origin,
                       const Vec3<double>* direction, const double* tMax, std::size_t n,
                       MarchRequest& request, std::vector<uint32_t>& marched, StageScratch& scratch,
                       int64_t target) {
    const BoundingSphere<float>& bounds = f.sphere();
    const Transform& transform = f.transform();
    std::size_t kept = 0;
    if (!bounds.empty && n > 0) {
        if (!transform.isIdentity()) {
            // toObject and rotateFrame, without their test for the identity on every ray.
            scratch.objectOrigin.resize(n), scratch.objectDirection.resize(n);
            const Quaternion<double> rotation = transform.rotation;
            const Vec3<double> translate = transform.translate;
            const double scale = transform.scale;
            Vec3<double>* objectOrigin = scratch.objectOrigin.data();
            Vec3<double>* objectDirection = scratch.objectDirection.data();
            for (std::size_t i = 0; i < n; ++i) {
                objectOrigin[i] = rotateFrame(rotation, origin[i] - translate) / scale;
                objectDirection[i] = rotateFrame(rotation, direction[i]);
            }
            origin = objectOrigin, direction = objectDirection;
        }
        request.origin.resize(n), request.direction.resize(n);
        request.tNear.resize(n), request.tFar.resize(n);
        marched.resize(n);
        kept = clipRaysToSphere(origin, direction, tMax, n,
                                {bounds.center.x, bounds.center.y, bounds.center.z},
                                bounds.radius * kSphereMargin, transform.scale,
                                {request.origin.data(), request.direction.data(),
                                 request.tNear.data(), request.tFar.data(), marched.data()},
                                target);
    }
    request.origin.resize(kept), request.direction.resize(kept);
    request.tNear.resize(kept), request.tFar.resize(kept);
    marched.resize(kept);
}

void marchFractals(const Context& c, RaySet& r, KernelStats& stats,
                   const std::vector<PrimaryBeams>& beams, const PrimaryPixels& pixels,
                   StageScratch& scratch) {
    const bool glow = c.scene.render.glowColor != Vec3<double>{0, 0, 0};
    for (std::size_t fi = 0; fi < c.fractals.size(); ++fi) {
        const auto& f = c.fractals[fi];
        const Transform& transform = f->desc.transform;
        const PrimaryBeams* coned = fi < beams.size() ? &beams[fi] : nullptr;
        MarchRequest& request = scratch.request;
        MarchResult& result = scratch.result;
        std::vector<int32_t>& sharedSteps = scratch.sharedSteps;
        std::vector<uint32_t>& marched = scratch.marched;
        request.clear();
        clipRaysToFractal(f->geometry, r.origin.data(), r.direction.data(), r.t.data(), r.size(),
                          request, marched, scratch, c.kernel.target);
        const std::size_t kept = marched.size();
        request.epsBase.resize(kept), request.epsSlope.resize(kept);
        sharedSteps.assign(kept, 0);
        if (coned) request.fallback.assign(request.tNear.begin(), request.tNear.end());
        // The glow is the penumbra of a light glowWidth radians wide, seen along the ray.
        if (glow) request.softness.assign(kept, float(1 / c.scene.render.glowWidth));
        for (std::size_t k = 0; k < kept; ++k) {
            const uint32_t i = marched[k];
            if (coned) {
                const Beam& beam = coned->at(pixels.x[i], pixels.y[i]);
                if (beam.useful && request.tNear[k] >= beam.earliestEntry) {
                    request.tNear[k] = std::max(request.tNear[k], beam.t);
                    sharedSteps[k] = beam.steps;
                }
            }
            request.epsBase[k] = r.epsBase[i] / transform.scale;
            request.epsSlope[k] = r.epsSlope[i];
        }
        f->marcher.march(request, result, &stats);
        for (std::size_t k = 0; k < kept; ++k) {
            const uint32_t i = marched[k];
            r.steps[i] += result.steps[k] + sharedSteps[k];
            if (glow) r.openness[i] *= result.visibility[k];
            if (!result.hit[k]) continue;
            r.t[i] = result.t[k] * transform.scale;
            r.id[i] = f->id;
        }
    }
}

void traceEmbree(const Context& c, RaySet& r, unsigned mask, KernelStats& stats) {
    r.primitive.resize(r.size());
    r.barycentric.resize(r.size());
    for (std::size_t start = 0; start < r.size(); start += kPacket) {
        const std::size_t count = std::min<std::size_t>(kPacket, r.size() - start);
        if (mask == embree::kSurfaceMask &&
            !anyMayReachSurface(c, r.origin, r.direction, r.t, start, count))
            continue;
        alignas(64) int valid[kPacket];
        alignas(64) RTCRayHit16 packet;
        alignas(64) float epsBase[kPacket], epsSlope[kPacket];
        QueryContext context;
        context.stats = &stats;
        context.laneEpsBase = epsBase, context.laneEpsSlope = epsSlope;
        for (std::size_t j = 0; j < kPacket; ++j) {
            valid[j] = j < count ? -1 : 0;
            const std::size_t i = start + std::min(j, count - 1);
            packet.ray.org_x[j] = float(r.origin[i].x);
            packet.ray.org_y[j] = float(r.origin[i].y);
            packet.ray.org_z[j] = float(r.origin[i].z);
            packet.ray.dir_x[j] = float(r.direction[i].x);
            packet.ray.dir_y[j] = float(r.direction[i].y);
            packet.ray.dir_z[j] = float(r.direction[i].z);
            packet.ray.tnear[j] = 0;
            packet.ray.tfar[j] = float(r.t[i]);
            packet.ray.mask[j] = mask;
            packet.ray.time[j] = 0;
            packet.ray.id[j] = unsigned(j);
            packet.ray.flags[j] = 0;
            packet.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
            packet.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
            epsBase[j] = float(r.epsBase[i]), epsSlope[j] = float(r.epsSlope[i]);
        }
        rtcIntersect16(valid, c.embree->get(), &context.embree, &packet);
        for (std::size_t j = 0; j < count; ++j) {
            if (packet.hit.geomID[j] == RTC_INVALID_GEOMETRY_ID) continue;
            const std::size_t i = start + j;
            r.t[i] = packet.ray.tfar[j];
            r.id[i] = int(packet.hit.geomID[j]);
            r.normal[i] = {packet.hit.Ng_x[j], packet.hit.Ng_y[j], packet.hit.Ng_z[j]};
            r.primitive[i] = packet.hit.primID[j];
            r.barycentric[i] = {packet.hit.u[j], packet.hit.v[j]};
        }
    }
}

void occludedEmbree(const Context& c, OcclusionRays& rays, bool surfacesOnly, KernelStats& stats) {
    const std::size_t n = rays.origin.size();
    rays.blocked.assign(n, 0);
    for (std::size_t start = 0; start < n; start += kPacket) {
        const std::size_t count = std::min<std::size_t>(kPacket, n - start);
        if (surfacesOnly &&
            !anyMayReachSurface(c, rays.origin, rays.direction, rays.tFar, start, count))
            continue;
        alignas(64) int valid[kPacket];
        alignas(64) RTCRay16 packet;
        alignas(64) float epsBase[kPacket], epsSlope[kPacket] = {};
        QueryContext context;
        context.stats = &stats;
        context.laneEpsBase = epsBase, context.laneEpsSlope = epsSlope;
        for (std::size_t j = 0; j < kPacket; ++j) {
            valid[j] = j < count ? -1 : 0;
            const std::size_t i = start + std::min(j, count - 1);
            packet.org_x[j] = float(rays.origin[i].x);
            packet.org_y[j] = float(rays.origin[i].y);
            packet.org_z[j] = float(rays.origin[i].z);
            packet.dir_x[j] = float(rays.direction[i].x);
            packet.dir_y[j] = float(rays.direction[i].y);
            packet.dir_z[j] = float(rays.direction[i].z);
            packet.tnear[j] = 0;
            packet.tfar[j] = float(rays.tFar[i]);
            packet.mask[j] = rays.mask[i];
            packet.time[j] = 0;
            packet.id[j] = unsigned(j);
            packet.flags[j] = 0;
            epsBase[j] = float(rays.epsBase[i]);
        }
        rtcOccluded16(valid, c.embree->get(), &context.embree, &packet);
        for (std::size_t j = 0; j < count; ++j)
            rays.blocked[start + j] = packet.tfar[j] == -std::numeric_limits<float>::infinity();
    }
}

void countBlockedRays(const OcclusionRays& rays, const std::vector<uint32_t>& source, std::size_t n,
                      std::vector<int>& blocked) {
    blocked.assign(n, 0);
    for (std::size_t k = 0; k < source.size(); ++k) blocked[source[k]] += rays.blocked[k];
}

}  // namespace qjulia::render
