// src/render/lighting.cpp
#include "src/render/lighting.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <tuple>

#include "src/render/tracing.h"

namespace qjulia::render {

namespace {

Color background(const BackgroundDesc& b, const Vec3<double>& direction) {
    const double u = std::clamp(0.5 * (direction.y + 1), 0.0, 1.0);
    return b.bottom * (1 - u) + b.top * u;
}

bool isSoft(const LightDesc& light) { return light.radius > 0 || light.angle > 0; }

// The shadow rays of a lamp toward its centre from each lit hit, one ray clipped at a time, into
// scratch's request and marched.
void addLampShadowRays(const FractalInstance& f, const RaySet& r, const LightDesc& light,
                       const LightCentres& centres, const LeavingPoints& from,
                       const std::vector<float>& visibility, StageScratch& scratch) {
    const Transform& transform = f.desc.transform;
    const bool soft = isSoft(light);
    MarchRequest& request = scratch.request;
    std::vector<uint32_t>& marched = scratch.marched;
    for (std::size_t i = 0; i < r.size(); ++i) {
        if (r.id[i] == 0 || visibility[i] == 0) continue;
        const LightSample centre = centres.from(from.marched[i]);
        ObjectRay o;
        if (!f.geometry.clip(from.marched[i], centre.direction, centre.distance, o)) continue;
        // A penumbra of the light's own angular size: the same width a surface's sampled
        // shadow has, so the two agree where they meet.
        request.add(o.origin, o.direction, o.t0, o.t1, r.footprint(i) / transform.scale, 0);
        if (soft)
            request.softness.push_back(float(1 / std::tan(lightAngularRadius(light, centre))));
        marched.push_back(uint32_t(i));
    }
}

// How much of light l each hit sees past fractal f: its distance-estimate penumbra, or a hard
// shadow; multiplied into `visibility`.
void fractalShadow(const Context& c, const FractalInstance& f, const RaySet& r,
                   const LightDesc& light, const LeavingPoints& from,
                   std::vector<float>& visibility, KernelStats& stats, StageScratch& scratch) {
    const Transform& transform = f.desc.transform;
    const bool soft = isSoft(light);
    MarchRequest& request = scratch.request;
    MarchResult& result = scratch.result;
    std::vector<uint32_t>& marched = scratch.marched;
    request.clear();
    request.placeHits = false;  // a shadow needs only whether the ray reaches the set
    marched.clear();
    const LightCentres centres(light);
    if (light.type == LightType::Directional) {
        // One direction, distance and penumbra for every ray: the lit hits' leaving points are
        // clipped a vector at a time, to the bits of a lamp's one-ray clip.
        const LightSample sun = centres.from({});
        std::vector<uint32_t>& lit = scratch.lit;
        std::vector<Vec3<double>>& origin = scratch.shadowOrigin;
        lit.clear();
        origin.clear();
        for (std::size_t i = 0; i < r.size(); ++i) {
            if (r.id[i] == 0 || visibility[i] == 0) continue;
            lit.push_back(uint32_t(i));
            origin.push_back(from.marched[i]);
        }
        scratch.shadowDirection.assign(lit.size(), sun.direction);
        scratch.shadowDistance.assign(lit.size(), sun.distance);
        clipRaysToFractal(f.geometry, origin.data(), scratch.shadowDirection.data(),
                          scratch.shadowDistance.data(), lit.size(), request, marched, scratch,
                          c.kernel.target);
        const std::size_t kept = marched.size();
        request.epsBase.resize(kept);
        request.epsSlope.assign(kept, 0);
        if (soft)
            request.softness.assign(kept, float(1 / std::tan(lightAngularRadius(light, sun))));
        for (std::size_t k = 0; k < kept; ++k) {
            marched[k] = lit[marched[k]];
            request.epsBase[k] = r.footprint(marched[k]) / transform.scale;
        }
    } else {
        addLampShadowRays(f, r, light, centres, from, visibility, scratch);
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
    for (const auto& f : c.fractals)
        fractalShadow(c, *f, r, light, from, visibility, stats, scratch);
    if (!hasSurfaces(c)) return;
    const bool soft = isSoft(light);
    const int samples = soft ? light.samples : 1;
    // The cone of a directional light's rays is the same from every point.
    const double sunRadius =
        light.type == LightType::Directional ? lightAngularRadius(light, {}) : 0.0;
    const double sunCos = std::cos(sunRadius), sunSin = std::sin(sunRadius);
    OcclusionRays& rays = scratch.occlusion;
    std::vector<uint32_t>& source = scratch.source;
    rays.clear();
    source.clear();
    const LightCentres centres(light);
    for (std::size_t i = 0; i < n; ++i) {
        if (r.id[i] == 0 || visibility[i] == 0) continue;
        const Vec3<double>& p = from.traced[i];
        const LightSample centre = centres.from(p);
        const double far = std::isfinite(centre.distance) ? centre.distance : 1e30;
        // Every ray toward the light lies in this cone: where no surface can cross it, none is
        // cast, and the light is as visible as the fractals' shadows left it.
        embree::RayCone cone = embree::RayCone::ray(p, centre.direction, far);
        if (soft && light.type == LightType::Directional) {
            cone.cosHalfAngle = sunCos, cone.sinHalfAngle = sunSin;
        } else if (soft) {  // a disc of the light's radius, square to the centre's direction
            cone.tFar = std::hypot(far, light.radius);
            cone.cosHalfAngle = far / cone.tFar, cone.sinHalfAngle = light.radius / cone.tFar;
        }
        if (!c.embree->mayReach(cone, embree::kSurfaceMask)) continue;
        auto addRay = [&](const LightSample& toLight) {
            const double tFar = std::isfinite(toLight.distance) ? toLight.distance : 1e30;
            rays.add(p, toLight.direction, tFar, r.footprint(i), embree::kSurfaceMask);
            source.push_back(uint32_t(i));
        };
        if (!soft) {  // one ray to the centre; no disc to sample (building its frame is not free)
            addRay(centre);
            continue;
        }
        const LightDisc disc(light, p);
        for (int s = 0; s < samples; ++s) {
            double u, v;
            assert(r.owner[i] < keys.size());  // drawsFromSampleKeys covers soft lights
            keys[r.owner[i]].uniform2(kLight + uint32_t(l), uint32_t(s), uint32_t(samples), u, v);
            addRay(disc.sample(light, p, u, v));
        }
    }
    occludedEmbree(c, rays, /*surfacesOnly=*/true, stats);
    std::vector<int>& blocked = scratch.blocked;
    countBlockedRays(rays, source, n, blocked);
    for (std::size_t i = 0; i < n; ++i)
        if (r.id[i] != 0 && visibility[i] > 0)
            visibility[i] *= float(samples - blocked[i]) / samples;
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

// The fractals' share of the occlusion rays (ray k from hit source[k]) that Embree's surfaces left
// open: for each fractal, those of other hits than its own, as one wavefront. Through Embree they
// came to the fractal in packets of at most 16, which leave the kernel's refills nothing to
// refill from. Each ray is rounded to floats as Embree would hand it over, so the answers are
// the ones the user geometry gave.
void fractalsBlockOcclusionRays(const Context& c, const RaySet& r,
                                const std::vector<uint32_t>& source, OcclusionRays& rays,
                                KernelStats& stats, StageScratch& scratch) {
    MarchRequest& request = scratch.request;
    MarchResult& result = scratch.result;
    std::vector<uint32_t>& marched = scratch.marched;
    std::vector<double>& tPerObject = scratch.tPerObject;
    auto rounded = [](const Vec3<double>& v) {
        return Vec3<double>{float(v.x), float(v.y), float(v.z)};
    };
    for (const auto& f : c.fractals) {
        const embree::Bounds ball = f->geometry.bounds();
        if (ball.empty) continue;
        request.clear();
        request.placeHits = false;
        marched.clear();
        tPerObject.clear();
        for (std::size_t k = 0; k < source.size(); ++k) {
            if (rays.blocked[k] || r.id[source[k]] == f->id) continue;
            // Most rays near the set miss its sphere: a world-space test before the clip's.
            if (!embree::reach::segmentMayEnterBall(rays.origin[k], rays.direction[k], rays.tFar[k],
                                                    ball.ballCentre, ball.ballRadius))
                continue;
            double factor;
            if (!f->geometry.addRay(request, rounded(rays.origin[k]), rounded(rays.direction[k]), 0,
                                    float(rays.tFar[k]), float(rays.epsBase[k]), 0, factor))
                continue;
            marched.push_back(uint32_t(k));
            tPerObject.push_back(factor);
        }
        if (marched.empty()) continue;
        f->marcher.march(request, result, &stats);
        for (std::size_t j = 0; j < marched.size(); ++j) {
            const uint32_t k = marched[j];
            if (result.hit[j] &&
                FractalGeometry::hitWithin(result.t[j], tPerObject[j], float(rays.tFar[k])))
                rays.blocked[k] = 1;
        }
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

    // Hemisphere rays: a fractal's hits ask everything but that fractal (its probes covered it),
    // surface hits ask everything; Embree for the surfaces, then the marcher for the fractals.
    if (!c.embree) return;
    OcclusionRays& rays = scratch.occlusion;
    std::vector<uint32_t>& source = scratch.source;
    rays.clear();
    source.clear();
    for (std::size_t i = 0; i < n; ++i) {
        if (r.id[i] == 0) continue;
        const FractalInstance* f = fractalOf(c, r.id[i]);
        const unsigned mask = f ? embree::kEverythingMask & ~f->mask : embree::kEverythingMask;
        // The hemisphere's rays, each as long as the radius: none is cast where nothing is
        // within reach of them.
        const embree::RayCone hemisphere{from.traced[i], r.normal[i], 0, 1, settings.aoRadius};
        if (!c.embree->mayReach(hemisphere, mask)) continue;
        Vec3<double> a, b;
        orthonormalFrame(r.normal[i], a, b);
        for (int s = 0; s < settings.aoSamples; ++s) {
            double u, v;
            assert(r.owner[i] < keys.size());  // drawsFromSampleKeys covers occlusion
            keys[r.owner[i]].uniform2(kAmbientOcclusion, uint32_t(s), uint32_t(settings.aoSamples),
                                      u, v);
            rays.add(from.traced[i], cosineHemisphere(r.normal[i], a, b, u, v), settings.aoRadius,
                     r.footprint(i), embree::kSurfaceMask);
            source.push_back(uint32_t(i));
        }
    }
    occludedEmbree(c, rays, /*surfacesOnly=*/true, stats);
    fractalsBlockOcclusionRays(c, r, source, rays, stats, scratch);
    std::vector<int>& blocked = scratch.blocked;
    countBlockedRays(rays, source, n, blocked);
    for (std::size_t i = 0; i < n; ++i)
        if (r.id[i] != 0) ao[i] *= float(settings.aoSamples - blocked[i]) / settings.aoSamples;
}

}  // namespace

Vec3<double> leavingPoint(const Context& c, const RaySet& r, std::size_t i, bool marched) {
    const FractalInstance* f = fractalOf(c, r.id[i]);
    if (marched && f) return r.point[i] + r.normal[i] * (4 * r.footprint(i) * f->desc.detail);
    const double scale =
        std::max({std::abs(r.point[i].x), std::abs(r.point[i].y), std::abs(r.point[i].z), 1.0});
    return r.point[i] + r.normal[i] * (2e-4 * scale);
}

void shade(const Context& c, const RaySet& r, const std::vector<SampleKey>& keys, Shaded& out,
           KernelStats& stats, StageScratch& scratch, bool transparentFilm) {
    const Scene& scene = c.scene;
    const std::size_t n = r.size();
    out.color.resize(n);
    out.alpha.assign(n, 1.0f);
    out.shadow.assign(n, 0);
    LeavingPoints& from = scratch.from;
    from.marched.resize(n);
    // Only Embree's rays leave from `traced`: fractals alone have none.
    from.traced.resize(c.embree ? n : 0);
    for (std::size_t i = 0; i < n; ++i) {
        if (r.id[i] == 0) continue;
        from.marched[i] = leavingPoint(c, r, i, true);
        if (c.embree) from.traced[i] = leavingPoint(c, r, i, false);
    }
    std::vector<std::vector<float>>& visibility = scratch.visibility;
    visibility.resize(scene.lights.size());
    for (std::size_t l = 0; l < scene.lights.size(); ++l)
        lightVisibility(c, r, keys, from, l, visibility[l], stats, scratch);
    ambientOcclusion(c, r, keys, from, out.ao, stats, scratch);

    double totalIntensity = 0;
    std::vector<LightCentres>& centres = scratch.lightCentres;
    centres.clear();
    for (const LightDesc& light : scene.lights) {
        totalIntensity += light.intensity;
        centres.emplace_back(light);
    }
    // Without fog a hit's colour is its own: its sky and exp(-0 t) = 1 would leave it as it is.
    const bool fogged = scene.render.fogDensity > 0;
    for (std::size_t i = 0; i < n; ++i) {
        const bool hit = r.id[i] != 0;
        const Color sky = transparentFilm || (hit && !fogged)
                              ? Color{0, 0, 0}
                              : background(scene.background, r.direction[i]);
        if (!hit) {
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
            const LightSample toLight = centres[l].from(r.point[i]);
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
        if (!fogged) {
            out.color[i] = shaded;
            continue;
        }
        const double fog = std::exp(-scene.render.fogDensity * r.t[i]);
        out.color[i] = shaded * fog + sky * (1 - fog);
        if (transparentFilm) out.alpha[i] = float(fog);
    }
}

}  // namespace qjulia::render
