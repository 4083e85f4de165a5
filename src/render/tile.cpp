// src/render/tile.cpp: the stages of tile.h, over all of a tile's rays at once.
#include "src/render/tile.h"

#include <qjulia/rotation.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "src/render/beams.h"
#include "src/render/pixel_sums.h"
#include "src/render/shading.h"
#include "src/render/tile_scratch.h"

namespace qjulia::render {

namespace {

constexpr int kPacket = 16;  // Embree's widest packet; rtcIntersect16 and rtcOccluded16

// ---- Objects ---------------------------------------------------------------------------------

const FractalInstance* fractalOf(const Context& c, int id) {
    return std::size_t(id) < c.fractalOfId.size() ? c.fractalOfId[std::size_t(id)] : nullptr;
}

const MaterialDesc& materialOf(const Context& c, int id) {
    if (const FractalInstance* f = fractalOf(c, id)) return f->desc.material;
    return c.scene.objects[std::size_t(id - kFirstObjectId)].material;
}
bool hasSurfaces(const Context& c) { return c.embree && c.embree->hasSurfaces(); }

// ---- Stage 1: tracing ------------------------------------------------------------------------

// Where each primary ray's pixel is, for its block's cone (beams.h): ray i is pixel (x[i], y[i])
// of the image. Kept as coordinates: a division per ray to recover them from a tile index was a
// visible part of the per-ray set-up.
struct PrimaryPixels {
    const std::vector<int>& x;
    const std::vector<int>& y;
};

// The fractals by the wavefront marcher, each in its object space, for rays that have not hit
// anything nearer yet. With cones (one PrimaryBeams per fractal), each ray starts where its
// block's cone left it.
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
        marched.clear();
        sharedSteps.clear();
        for (std::size_t i = 0; i < r.size(); ++i) {
            ObjectRay o;
            if (!f->geometry.clip(r.origin[i], r.direction[i], r.t[i], o)) continue;
            int32_t coneSteps = 0;
            if (coned) {
                request.fallback.push_back(o.t0);
                const Beam& beam = coned->at(pixels.x[i], pixels.y[i]);
                if (beam.useful && o.t0 >= beam.earliestEntry) {
                    o.t0 = std::max(o.t0, beam.t);
                    coneSteps = beam.steps;
                }
            }
            request.add(o.origin, o.direction, o.t0, o.t1, r.epsBase[i] / transform.scale,
                        r.epsSlope[i]);
            sharedSteps.push_back(coneSteps);
            // The glow is the penumbra of a light glowWidth radians wide, seen along the ray.
            if (glow) request.softness.push_back(float(1 / c.scene.render.glowWidth));
            marched.push_back(uint32_t(i));
        }
        f->marcher.march(request, result, &stats);
        for (std::size_t k = 0; k < marched.size(); ++k) {
            const uint32_t i = marched[k];
            r.steps[i] += result.steps[k] + sharedSteps[k];
            if (glow) r.openness[i] *= result.visibility[k];
            if (!result.hit[k]) continue;
            r.t[i] = result.t[k] * transform.scale;
            r.id[i] = f->id;
        }
    }
}

// Whether any of rays [start, start + count) may reach a surface before its tFar (scene.h).
bool anyMayReachSurface(const Context& c, const std::vector<Vec3<double>>& origin,
                        const std::vector<Vec3<double>>& direction, const std::vector<double>& tFar,
                        std::size_t start, std::size_t count) {
    for (std::size_t i = start; i < start + count; ++i)
        if (c.embree->mayReachSurface(origin[i], direction[i], tFar[i])) return true;
    return false;
}

// Nearest hits through Embree for everything in `mask`, closer than what each ray hit already.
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

// surfacesOnly: every ray's mask is kSurfaceMask, so a packet that cannot reach a surface is open.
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

// For each of n hits, how many of its occlusion rays (ray k serves hit source[k]) got through.
void countOpenRays(const OcclusionRays& rays, const std::vector<uint32_t>& source, std::size_t n,
                   std::vector<int>& open) {
    open.assign(n, 0);
    for (std::size_t k = 0; k < source.size(); ++k) open[source[k]] += !rays.blocked[k];
}

// ---- Stage 2: normals and albedo -------------------------------------------------------------

// The colour inputs and normals of one fractal's hits, from one kernel call with every output.
void completeFractalHits(const Context& c, const FractalInstance& f, RaySet& r,
                         const std::vector<uint32_t>& hits, KernelStats& stats,
                         StageScratch& scratch) {
    const std::size_t h = hits.size();
    if (h == 0) return;
    auto [hx, hy, hz, de, smooth, trap, gx, gy, gz] =
        std::tie(scratch.hx, scratch.hy, scratch.hz, scratch.de, scratch.smooth, scratch.trap,
                 scratch.gx, scratch.gy, scratch.gz);
    std::vector<int32_t>& iterations = scratch.iterations;
    for (auto* v : {&hx, &hy, &hz, &de, &smooth, &trap, &gx, &gy, &gz}) v->resize(h);
    iterations.resize(h);
    const Transform& transform = f.desc.transform;
    for (std::size_t k = 0; k < h; ++k) {
        const Vec3<double> p = toObject(transform, r.point[hits[k]]);
        hx[k] = float(p.x), hy[k] = float(p.y), hz[k] = float(p.z);
    }
    DistanceOutputs<float> out;
    out.distance = de.data();
    out.iterations = iterations.data();
    out.smoothIterations = smooth.data();
    out.trapMinNorm = trap.data();
    out.gradient[0] = gx.data();
    out.gradient[1] = gy.data();
    out.gradient[2] = gz.data();
    evaluateDistance(f.prepared, hx.data(), hy.data(), hz.data(), h, out, c.kernel, &stats);
    const MaterialDesc& m = f.desc.material;
    const int maxIterations = f.desc.params.maxIterations;
    for (std::size_t k = 0; k < h; ++k) {
        const uint32_t i = hits[k];
        const Vec3<double> g{gx[k], gy[k], gz[k]};
        // Inside the set the gradient vanishes (DE = 0): face the viewer.
        r.normal[i] = length(g) > 0 && std::isfinite(length(g))
                          ? rotate(transform.rotation, normalize(g))
                          : -r.direction[i];
        r.smooth[i] = smooth[k];
        if (m.coloring == Coloring::Trap)
            r.albedo[i] = paletteColor(m, double(trap[k]) * 0.9);
        else if (m.coloring == Coloring::Iterations)
            r.albedo[i] = paletteColor(m, double(smooth[k]) / (maxIterations + 1) * 2.5);
        else
            r.albedo[i] = m.color;
    }
}

// A mesh hit's normal from its corners' normals (smooth shading), on the side of the geometric
// normal `geometric`, and its texture coordinates; both as the file gives them.
void interpolateMesh(const ObjectDesc& object, const RaySet& r, std::size_t i,
                     Vec3<double>& geometric, std::array<float, 2>& uv) {
    const TriangleMesh& mesh = *object.mesh;
    const auto& corners = mesh.triangles[r.primitive[i]];
    const double u = r.barycentric[i][0], v = r.barycentric[i][1], w = 1 - u - v;
    if (!mesh.normals.empty()) {
        const Vec3<float>&a = mesh.normals[corners[0]], &b = mesh.normals[corners[1]],
              &d = mesh.normals[corners[2]];
        const Vec3<double> local{w * a.x + u * b.x + v * d.x, w * a.y + u * b.y + v * d.y,
                                 w * a.z + u * b.z + v * d.z};
        if (length(local) > 0) {
            Vec3<double> smooth = normalize(rotate(object.transform.rotation, local));
            if (dot(smooth, geometric) < 0) smooth = -smooth;
            geometric = smooth;
        }
    }
    if (!mesh.uvs.empty()) {
        const auto &a = mesh.uvs[corners[0]], &b = mesh.uvs[corners[1]], &d = mesh.uvs[corners[2]];
        for (int k = 0; k < 2; ++k) uv[k] = float(w * a[k] + u * b[k] + v * d[k]);
    }
}

// The half-extent, along each object axis, of the patch of surface that ray i's share of its pixel
// covers: two ray differentials a footprint apart, perpendicular to the ray, carried onto the
// tangent plane at the hit (pbrt's approach). Each of n samples covers 1/sqrt(n) of the pixel
// (no less than an eighth, as pbrt clamps it), since the samples are averaged too. A grazing
// hit is held to fifty footprints: its average is the checker's mean long before that.
Vec3<double> footprintHalfWidth(const Context& c, const RaySet& r, std::size_t i,
                                const Transform& transform) {
    const double share = std::max(0.125, 1 / std::sqrt(double(c.scene.image.samples)));
    const double width = r.footprint(i) * share;
    const Vec3<double>& d = r.direction[i];
    const Vec3<double>& n = r.normal[i];
    const double facing = std::max(std::abs(dot(n, d)), 0.02);
    Vec3<double> a, b;
    orthonormalFrame(d, a, b);
    Vec3<double> half{0, 0, 0};
    for (const Vec3<double>* offset : {&a, &b}) {
        // Moving the ray by `offset` moves its hit on the tangent plane by this much (n faces
        // the ray, so n . d = -facing, and the step is perpendicular to n).
        const Vec3<double> step = (*offset + d * (dot(n, *offset) / facing)) * (0.5 * width);
        const Vec3<double> local = rotateFrame(transform.rotation, step) / transform.scale;
        half += Vec3<double>{std::abs(local.x), std::abs(local.y), std::abs(local.z)};
    }
    return half;
}

void completeHits(const Context& c, RaySet& r, KernelStats& stats, StageScratch& scratch) {
    const std::size_t n = r.size();
    r.point.resize(n);
    r.albedo.assign(n, Color{0, 0, 0});
    r.smooth.assign(n, 0);
    r.uv.assign(n, {0, 0});
    for (std::size_t i = 0; i < n; ++i) {
        if (r.id[i] == 0) continue;
        r.point[i] = r.origin[i] + r.direction[i] * r.t[i];
        if (fractalOf(c, r.id[i])) continue;
        const ObjectDesc& object = c.scene.objects[std::size_t(r.id[i] - kFirstObjectId)];
        Vec3<double> normal = normalize(r.normal[i]);
        const bool backFacing = dot(normal, r.direction[i]) > 0;
        if (object.type == ObjectType::Mesh) interpolateMesh(object, r, i, normal, r.uv[i]);
        r.normal[i] = backFacing ? -normal : normal;
        if (!object.material.checkerColor) {
            r.albedo[i] = object.material.color;
            continue;
        }
        Vec3<double> local = toObject(object.transform, r.point[i]);
        // A plane's hit, exactly on it: Embree's float distance leaves it about 1e-7 off, which
        // flips a cell where the plane runs along a cell boundary (the floor at y = 0).
        if (object.type == ObjectType::Plane) {
            const Vec3<double> n = normalize(object.normal);
            local = local - n * dot(local - object.point, n);
        }
        r.albedo[i] =
            surfaceAlbedo(object.material, local, footprintHalfWidth(c, r, i, object.transform));
    }
    std::vector<uint32_t>& hits = scratch.hits;
    for (const auto& f : c.fractals) {
        hits.clear();
        for (std::size_t i = 0; i < n; ++i)
            if (r.id[i] == f->id) hits.push_back(uint32_t(i));
        completeFractalHits(c, *f, r, hits, stats, scratch);
    }
}

// ---- Stage 3: lighting -----------------------------------------------------------------------

Color background(const BackgroundDesc& b, const Vec3<double>& direction) {
    const double u = std::clamp(0.5 * (direction.y + 1), 0.0, 1.0);
    return b.bottom * (1 - u) + b.top * u;
}

// Where secondary rays leave a hit. Rays that the marcher follows must clear the fractal's hit
// threshold, four footprints; rays that only Embree's surfaces see need to clear float rounding
// alone (from a fractal hit, four footprints of a small render would carry them visibly past
// a surface's shadow edge).
Vec3<double> leavingPoint(const Context& c, const RaySet& r, std::size_t i, bool marched) {
    const FractalInstance* f = fractalOf(c, r.id[i]);
    if (marched && f) return r.point[i] + r.normal[i] * (4 * r.footprint(i) * f->desc.detail);
    const double scale =
        std::max({std::abs(r.point[i].x), std::abs(r.point[i].y), std::abs(r.point[i].z), 1.0});
    return r.point[i] + r.normal[i] * (2e-4 * scale);
}

bool isSoft(const LightDesc& light) { return light.radius > 0 || light.angle > 0; }

// How much of light l each hit sees past fractal f: its distance-estimate penumbra, or a hard
// shadow; multiplied into `visibility`.
void fractalShadow(const FractalInstance& f, const RaySet& r, const LightDesc& light,
                   const LeavingPoints& from, std::vector<float>& visibility, KernelStats& stats,
                   StageScratch& scratch) {
    const Transform& transform = f.desc.transform;
    const bool soft = isSoft(light);
    MarchRequest& request = scratch.request;
    MarchResult& result = scratch.result;
    std::vector<uint32_t>& marched = scratch.marched;
    request.clear();
    request.placeHits = false;  // a shadow needs only whether the ray reaches the set
    marched.clear();
    for (std::size_t i = 0; i < r.size(); ++i) {
        if (r.id[i] == 0 || visibility[i] == 0) continue;
        const LightSample centre = lightCentre(light, from.marched[i]);
        ObjectRay o;
        if (!f.geometry.clip(from.marched[i], centre.direction, centre.distance, o)) continue;
        // A penumbra of the light's own angular size: the same width a surface's sampled
        // shadow has, so the two agree where they meet.
        request.add(o.origin, o.direction, o.t0, o.t1, r.footprint(i) / transform.scale, 0);
        if (soft)
            request.softness.push_back(float(1 / std::tan(lightAngularRadius(light, centre))));
        marched.push_back(uint32_t(i));
    }
    f.marcher.march(request, result, &stats);
    for (std::size_t k = 0; k < marched.size(); ++k)
        visibility[marched[k]] *= soft ? result.visibility[k] : (result.hit[k] ? 0.0f : 1.0f);
}

// Visibility of light l from every hit: the fractals' penumbrae (or hard shadows) times the
// fraction of shadow rays to points of the light that no surface blocks.
void lightVisibility(const Context& c, const RaySet& r, const std::vector<SampleKey>& keys,
                     const LeavingPoints& from, std::size_t l, std::vector<float>& visibility,
                     KernelStats& stats, StageScratch& scratch) {
    const LightDesc& light = c.scene.lights[l];
    const std::size_t n = r.size();
    visibility.assign(n, 1.0f);
    if (!light.shadows) return;
    for (const auto& f : c.fractals) fractalShadow(*f, r, light, from, visibility, stats, scratch);
    if (!hasSurfaces(c)) return;
    const bool soft = isSoft(light);
    const int samples = soft ? light.samples : 1;
    OcclusionRays& rays = scratch.occlusion;
    std::vector<uint32_t>& source = scratch.source;
    rays.clear();
    source.clear();
    for (std::size_t i = 0; i < n; ++i) {
        if (r.id[i] == 0 || visibility[i] == 0) continue;
        auto addRay = [&](const LightSample& toLight) {
            const double far = std::isfinite(toLight.distance) ? toLight.distance : 1e30;
            rays.add(from.traced[i], toLight.direction, far, r.footprint(i), embree::kSurfaceMask);
            source.push_back(uint32_t(i));
        };
        if (!soft) {  // one ray to the centre; no disc to sample (building its frame is not free)
            addRay(lightCentre(light, from.traced[i]));
            continue;
        }
        const LightDisc disc(light, from.traced[i]);
        for (int s = 0; s < samples; ++s) {
            double u, v;
            keys[r.owner[i]].uniform2(kLight + uint32_t(l), uint32_t(s), uint32_t(samples), u, v);
            addRay(disc.sample(light, from.traced[i], u, v));
        }
    }
    occludedEmbree(c, rays, /*surfacesOnly=*/true, stats);
    std::vector<int>& open = scratch.open;
    countOpenRays(rays, source, n, open);
    for (std::size_t i = 0; i < n; ++i)
        if (r.id[i] != 0 && visibility[i] > 0) visibility[i] *= float(open[i]) / samples;
}

// A fractal's own crevices, from its estimate at five points along the normal: where the set is
// nearer than the probe's height, something occludes (Quilez's distance-estimated ambient
// occlusion). Multiplied into `ao`.
void fractalOcclusion(const Context& c, const FractalInstance& f, const RaySet& r,
                      std::vector<float>& ao, KernelStats& stats, StageScratch& scratch) {
    constexpr int kProbes = 5;
    const double radius = c.scene.render.aoRadius;
    const Transform& transform = f.desc.transform;
    std::vector<uint32_t>& probed = scratch.probed;
    auto [px, py, pz, de] = std::tie(scratch.px, scratch.py, scratch.pz, scratch.probeDistance);
    probed.clear(), px.clear(), py.clear(), pz.clear();
    for (std::size_t i = 0; i < r.size(); ++i) {
        if (r.id[i] != f.id) continue;
        probed.push_back(uint32_t(i));
        for (int k = 1; k <= kProbes; ++k) {
            const Vec3<double> p =
                toObject(transform, r.point[i] + r.normal[i] * (radius * k / kProbes));
            px.push_back(float(p.x)), py.push_back(float(p.y)), pz.push_back(float(p.z));
        }
    }
    if (probed.empty()) return;
    de.resize(px.size());
    DistanceOutputs<float> out;
    out.distance = de.data();
    evaluateDistance(f.prepared, px.data(), py.data(), pz.data(), px.size(), out, c.kernel, &stats);
    for (std::size_t k = 0; k < probed.size(); ++k) {
        double occlusion = 0, weight = 0.5, total = 0;
        for (int p = 1; p <= kProbes; ++p, weight *= 0.5) {
            const double h = radius * p / kProbes;
            const double d = double(de[k * kProbes + p - 1]) * transform.scale;
            occlusion += weight * std::max(0.0, h - d) / h;
            total += weight;
        }
        ao[probed[k]] *= float(std::clamp(1 - occlusion / total, 0.0, 1.0));
    }
}

// Ambient occlusion in [0, 1] (1 = open) for every hit.
void ambientOcclusion(const Context& c, const RaySet& r, const std::vector<SampleKey>& keys,
                      const LeavingPoints& from, std::vector<float>& ao, KernelStats& stats,
                      StageScratch& scratch) {
    const std::size_t n = r.size();
    ao.assign(n, 1.0f);
    const RenderDesc& settings = c.scene.render;
    if (settings.aoSamples == 0) return;
    for (const auto& f : c.fractals) fractalOcclusion(c, *f, r, ao, stats, scratch);

    // Hemisphere rays through Embree: a fractal's hits ask everything but that fractal (its
    // probes covered it), surface hits ask everything, fractals included as user geometry.
    if (!c.embree) return;
    OcclusionRays& rays = scratch.occlusion;
    std::vector<uint32_t>& source = scratch.source;
    rays.clear();
    source.clear();
    for (std::size_t i = 0; i < n; ++i) {
        if (r.id[i] == 0) continue;
        const FractalInstance* f = fractalOf(c, r.id[i]);
        const unsigned mask = f ? embree::kEverythingMask & ~f->mask : embree::kEverythingMask;
        Vec3<double> a, b;
        orthonormalFrame(r.normal[i], a, b);
        for (int s = 0; s < settings.aoSamples; ++s) {
            double u, v;
            keys[r.owner[i]].uniform2(kAmbientOcclusion, uint32_t(s), uint32_t(settings.aoSamples),
                                      u, v);
            rays.add(from.traced[i], cosineHemisphere(r.normal[i], a, b, u, v), settings.aoRadius,
                     r.footprint(i), mask);
            source.push_back(uint32_t(i));
        }
    }
    occludedEmbree(c, rays, /*surfacesOnly=*/false, stats);
    std::vector<int>& open = scratch.open;
    countOpenRays(rays, source, n, open);
    for (std::size_t i = 0; i < n; ++i)
        if (r.id[i] != 0) ao[i] *= float(open[i]) / settings.aoSamples;
}

// `transparentFilm`: the background adds nothing (primary rays of a scene with a transparent
// background); the fog's share of a hit becomes transparency, so that compositing over any
// background fogs toward it.
void shade(const Context& c, const RaySet& r, const std::vector<SampleKey>& keys, Shaded& out,
           KernelStats& stats, StageScratch& scratch, bool transparentFilm) {
    const Scene& scene = c.scene;
    const std::size_t n = r.size();
    out.color.resize(n);
    out.alpha.assign(n, 1.0f);
    out.shadow.assign(n, 0);
    LeavingPoints& from = scratch.from;
    from.marched.resize(n);
    from.traced.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (r.id[i] == 0) continue;
        from.marched[i] = leavingPoint(c, r, i, true);
        from.traced[i] = leavingPoint(c, r, i, false);
    }
    std::vector<std::vector<float>>& visibility = scratch.visibility;
    visibility.resize(scene.lights.size());
    for (std::size_t l = 0; l < scene.lights.size(); ++l)
        lightVisibility(c, r, keys, from, l, visibility[l], stats, scratch);
    ambientOcclusion(c, r, keys, from, out.ao, stats, scratch);

    double totalIntensity = 0;
    for (const LightDesc& light : scene.lights) totalIntensity += light.intensity;
    for (std::size_t i = 0; i < n; ++i) {
        const Color sky =
            transparentFilm ? Color{0, 0, 0} : background(scene.background, r.direction[i]);
        if (r.id[i] == 0) {
            // A glow is light without coverage: it adds to RGB, not to alpha.
            out.color[i] = sky + scene.render.glowColor * (1 - double(r.openness[i]));
            if (transparentFilm) out.alpha[i] = 0;
            continue;
        }
        const MaterialDesc& m = materialOf(c, r.id[i]);
        const Color& base = r.albedo[i];
        const Vec3<double>& normal = r.normal[i];
        const Vec3<double> toEye = -r.direction[i];
        Color shaded = base * (scene.render.ambient * out.ao[i]);
        double lit = 0;
        for (std::size_t l = 0; l < scene.lights.size(); ++l) {
            const float v = visibility[l][i];
            const LightDesc& light = scene.lights[l];
            lit += light.intensity * v;
            if (v <= 0) continue;
            const LightSample toLight = lightCentre(light, r.point[i]);
            const double lambert = std::max(0.0, dot(normal, toLight.direction));
            if (lambert <= 0) continue;
            const Vec3<double> half = normalize(toLight.direction + toEye);
            // powf: the double pow showed in a frame's profile, for a highlight that 1e-7 cannot
            // change.
            const double specular =
                m.specular * std::pow(float(std::max(0.0, dot(normal, half))), float(m.shininess));
            const Color radiance = light.color * (light.intensity * toLight.falloff * v);
            shaded += multiply(base * lambert + Color{specular, specular, specular}, radiance) *
                      (1.0 / 3.14159265358979);
        }
        out.shadow[i] = totalIntensity > 0 ? float(lit / totalIntensity) : 1.0f;
        const double fog = std::exp(-scene.render.fogDensity * r.t[i]);
        out.color[i] = shaded * fog + sky * (1 - fog);
        if (transparentFilm) out.alpha[i] = float(fog);
    }
}

// ---- Stage 3b: one mirror bounce -------------------------------------------------------------

// The bounce is a pass of its own at depth 1: it traces, completes and shades its rays in its own
// stage scratch while `primary` and `shaded` (depth 0's) are still to be read.
void reflect(const Context& c, const RaySet& primary, const std::vector<SampleKey>& keys,
             Shaded& shaded, KernelStats& stats, TileScratch& scratch) {
    if (!c.embree) return;
    RaySet& bounce = scratch.bounce;
    Shaded& bounced = scratch.bounced;
    std::vector<SampleKey>& bounceKeys = scratch.bounceKeys;
    StageScratch& stage = scratch.stages[1];
    bounce.clear();
    bounceKeys.clear();
    for (std::size_t i = 0; i < primary.size(); ++i) {
        if (primary.id[i] == 0) continue;
        if (materialOf(c, primary.id[i]).reflectivity <= 0) continue;
        const Vec3<double>& d = primary.direction[i];
        const Vec3<double>& n = primary.normal[i];
        bounce.add(leavingPoint(c, primary, i, false), d - n * (2 * dot(d, n)),
                   primary.footprint(i), primary.epsSlope[i], uint32_t(bounceKeys.size()));
        bounceKeys.push_back(keys[primary.owner[i]]);
    }
    if (bounce.size() == 0) return;
    traceEmbree(c, bounce, embree::kEverythingMask, stats);
    completeHits(c, bounce, stats, stage);
    shade(c, bounce, bounceKeys, bounced, stats, stage, /*transparentFilm=*/false);
    std::size_t k = 0;
    for (std::size_t i = 0; i < primary.size(); ++i) {
        if (primary.id[i] == 0) continue;
        const double reflectivity = materialOf(c, primary.id[i]).reflectivity;
        if (reflectivity <= 0) continue;
        shaded.color[i] = shaded.color[i] * (1 - reflectivity) + bounced.color[k++] * reflectivity;
    }
}

// ---- Primary rays ----------------------------------------------------------------------------

// Sample s of every pixel of the tile, ray i for pixel i in raster order, with its key and image
// coordinates.
// `active`: the tile pixels (in raster order) that take sample s, ray k for pixel active[k]; null
// for every pixel, ray i for pixel i.
void primaryRays(const Context& c, int tx0, int ty0, int tx1, int ty1, int s,
                 const std::vector<uint32_t>* active, RaySet& rays, std::vector<SampleKey>& keys,
                 std::vector<int>& rayX, std::vector<int>& rayY) {
    const Scene& scene = c.scene;
    const int samples = scene.image.samples;
    const bool perspective = scene.camera.projection == Projection::Perspective;
    const double pixelSize = c.camera.footprint(1.0);
    const double epsBase = perspective ? 0.0 : pixelSize, epsSlope = perspective ? pixelSize : 0.0;
    const int tileWidth = tx1 - tx0;
    const std::size_t n = active ? active->size() : std::size_t(tileWidth) * std::size_t(ty1 - ty0);
    rays.reset(n);
    keys.clear();
    rayX.resize(n);
    rayY.resize(n);
    // One sample through a pinhole, the common case, in a loop of its own: the lens's and the
    // jitter's calls in the same loop made GCC keep each ray on the stack, and reloading it
    // stalled on store forwarding.
    if (samples == 1 && !c.camera.hasLens() && !active) {
        for (int y = ty0, i = 0; y < ty1; ++y)
            for (int x = tx0; x < tx1; ++x, ++i) {
                const Ray ray = c.camera.ray(x + 0.5, y + 0.5);
                rays.set(std::size_t(i), ray.origin, ray.direction, epsBase, epsSlope, uint32_t(i));
                keys.push_back(SampleKey(scene.image.seed, x, y, s));
                rayX[std::size_t(i)] = x;
                rayY[std::size_t(i)] = y;
            }
        return;
    }
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t p = active ? (*active)[i] : i;
        const int x = tx0 + int(p % std::size_t(tileWidth)),
                  y = ty0 + int(p / std::size_t(tileWidth));
        const SampleKey key(scene.image.seed, x, y, s);
        // The pixel's samples are its scrambled Sobol points: stratified at every power of
        // two, and well spread in between.
        double dx = 0.5, dy = 0.5;
        if (samples > 1) key.uniform2(kPixelJitter, 0, 1, dx, dy);
        double lensX = 0, lensY = 0;
        if (c.camera.hasLens()) {
            double u, v;
            key.uniform2(kLens, 0, 1, u, v);
            diskPoint(u, v, lensX, lensY);
        }
        const Ray ray = c.camera.ray(x + dx, y + dy, lensX, lensY);
        rays.set(i, ray.origin, ray.direction, epsBase, epsSlope, uint32_t(i));
        keys.push_back(key);
        rayX[i] = x;
        rayY[i] = y;
    }
}

}  // namespace

// ---- One tile --------------------------------------------------------------------------------

void renderTile(const Context& c, int tx0, int ty0, int tx1, int ty1, Framebuffer& fb,
                KernelStats& stats, TileScratch& scratch) {
    const Scene& scene = c.scene;
    const int samples = scene.image.samples;
    const int tilePixels = (tx1 - tx0) * (ty1 - ty0);

    RaySet& rays = scratch.rays;
    Shaded& shaded = scratch.shaded;
    std::vector<SampleKey>& keys = scratch.keys;
    std::vector<int>&rayX = scratch.rayX, &rayY = scratch.rayY;
    StageScratch& stage = scratch.stages[0];
    PixelSums sums{scratch, fb, samples};
    sums.clear(std::size_t(tilePixels));

    // The primary rays' cones: the same for every sample, since they bound whole pixels.
    std::vector<PrimaryBeams>& beams = scratch.beams;
    const bool marched = !(c.fractalThroughEmbree && c.embree);
    beams.resize(marched && c.primaryCones ? c.fractals.size() : 0);
    for (std::size_t f = 0; f < beams.size(); ++f)
        beams[f].march(c.camera, scene.image.width, scene.image.height, c.fractals[f]->prepared,
                       c.fractals[f]->desc.transform, c.kernel, tx0, ty0, tx1, ty1, stats);

    // Adaptive sampling: from minSamples on, only the pixels whose noise is still above the
    // threshold take the next sample. Each pixel's decision rests on its own samples alone, so
    // the image is the same for any tile, band, crop or thread count.
    const double threshold = scene.image.noiseThreshold;
    const int minSamples = threshold > 0 ? adaptiveMinSamples(scene.image) : samples;
    std::vector<uint32_t>& active = scratch.active;
    for (int s = 0; s < samples; ++s) {
        if (c.cancel && c.cancel->load(std::memory_order_relaxed)) return;
        const bool adapting = s >= minSamples;
        if (adapting) {
            active.clear();
            for (std::size_t p = 0; p < std::size_t(tilePixels); ++p)
                if (!sums.converged(p, threshold)) active.push_back(uint32_t(p));
            if (active.empty()) break;
        }
        primaryRays(c, tx0, ty0, tx1, ty1, s, adapting ? &active : nullptr, rays, keys, rayX, rayY);

        if (c.fractalThroughEmbree && c.embree) {
            traceEmbree(c, rays, embree::kEverythingMask, stats);
        } else {
            marchFractals(c, rays, stats, beams, PrimaryPixels{rayX, rayY}, stage);
            if (hasSurfaces(c)) traceEmbree(c, rays, embree::kSurfaceMask, stats);
        }
        completeHits(c, rays, stats, stage);
        shade(c, rays, keys, shaded, stats, stage, scene.background.transparent);
        reflect(c, rays, keys, shaded, stats, scratch);

        for (std::size_t i = 0; i < rays.size(); ++i) {
            sums.add(adapting ? active[i] : i, i, rays, shaded);
            if (s != 0) continue;
            const std::size_t o =
                std::size_t(rayY[i] - c.crop.y0) * fb.width + std::size_t(rayX[i] - c.crop.x0);
            storeFirstSample(rays, i, o, fb);
        }
    }
    for (int y = ty0, p = 0; y < ty1; ++y)
        for (int x = tx0; x < tx1; ++x, ++p) {
            const std::size_t o = std::size_t(y - c.crop.y0) * fb.width + (x - c.crop.x0);
            sums.store(c, std::size_t(p), o, fb);
        }
}

}  // namespace qjulia::render
