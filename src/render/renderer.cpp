// src/render/renderer.cpp: tiles, primary rays, shading (Lambert + Blinn-Phong, hard shadows,
// fog, background gradient) and the AOVs.
#include "src/render/renderer.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <qjulia/camera.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include "src/render/marcher.h"
#include "src/render/thread_edges.h"

namespace qjulia::render {

namespace {

constexpr int kTileSize = 32;

// ---- Deterministic per-pixel jitter ----------------------------------------------------------

uint64_t mix(uint64_t x) {  // splitmix64's finaliser
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

double unitFromHash(uint64_t h) { return double(h >> 11) * (1.0 / 9007199254740992.0); }

// Stratified jitter: sample s of n falls in cell s of a ceil(sqrt(n))^2 grid over the pixel.
void samplePosition(uint64_t seed, int px, int py, int s, int n, double& dx, double& dy) {
    if (n == 1) {
        dx = dy = 0.5;
        return;
    }
    const int side = int(std::ceil(std::sqrt(double(n))));
    const uint64_t h = mix(seed ^ mix(uint64_t(px) << 32 | uint32_t(py)) ^ mix(uint64_t(s) + 1));
    dx = ((s % side) + unitFromHash(h)) / side;
    dy = ((s / side) + unitFromHash(mix(h))) / side;
}

// ---- Colours ---------------------------------------------------------------------------------

using Color = Vec3<double>;

Color multiply(const Color& a, const Color& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

// A smooth cosine palette (Inigo Quilez's form) tinted by the material colour.
Color palette(double t, const Color& tint) {
    const double two_pi = 6.283185307179586;
    const Color p{0.5 + 0.5 * std::cos(two_pi * (t + 0.00)),
                  0.5 + 0.5 * std::cos(two_pi * (t + 0.33)),
                  0.5 + 0.5 * std::cos(two_pi * (t + 0.67))};
    return multiply(p * 0.6 + Color{0.4, 0.4, 0.4}, tint);
}

// Where a light is seen from a point: the unit direction toward it, how far it is, and its
// inverse-square falloff (1 for directional lights, which are infinitely far).
struct LightSample {
    Vec3<double> direction;
    double distance = std::numeric_limits<double>::infinity();
    double falloff = 1;
};

LightSample sampleLight(const LightDesc& light, const Vec3<double>& point) {
    if (light.type == LightType::Directional) return {normalize(-light.direction)};
    const Vec3<double> toLight = light.position - point;
    const double d2 = std::max(lengthSquared(toLight), 1e-12);
    const double d = std::sqrt(d2);
    return {toLight / d, d, 1 / std::max(d2, 1e-6)};
}

Color background(const BackgroundDesc& b, const Vec3<double>& direction) {
    const double u = std::clamp(0.5 * (direction.y + 1), 0.0, 1.0);
    return b.bottom * (1 - u) + b.top * u;
}

// ---- One tile --------------------------------------------------------------------------------

struct Context {
    const Scene& scene;
    const Camera& camera;
    const PreparedFractal<float>& fractal;
    const Marcher& marcher;
    Kernel kernel;
    Crop crop;  // the pixels `fb` holds: the band being rendered
    const std::atomic<int>* cancel;
};

void renderTile(const Context& c, int tx0, int ty0, int tx1, int ty1, Framebuffer& fb,
                KernelStats& stats) {
    const Scene& scene = c.scene;
    const BoundingSphere<float>& bounds = c.fractal.bounds;
    const Vec3<double> center{bounds.center.x, bounds.center.y, bounds.center.z};
    // A little beyond the bounding sphere, so a surface grazing it is not cut.
    const double radius = bounds.radius * 1.001;
    const int samples = scene.image.samples;
    const bool perspective = scene.camera.projection == Projection::Perspective;
    const double pixelSize = c.camera.footprint(1.0);

    // Per-thread scratch, reused across tiles (see MarchRequest::clear).
    thread_local std::vector<Ray> rays;
    thread_local std::vector<int> rayPixel;  // index into the tile's pixels
    thread_local MarchRequest request, shadow;
    thread_local MarchResult result, shadowResult;
    const int tileWidth = tx1 - tx0;
    const int tilePixels = tileWidth * (ty1 - ty0);
    thread_local std::vector<Color> sum;
    sum.assign(tilePixels, Color{0, 0, 0});

    for (int s = 0; s < samples; ++s) {
        if (c.cancel && c.cancel->load(std::memory_order_relaxed)) return;
        rays.clear();
        rayPixel.clear();
        request.clear();
        for (int y = ty0; y < ty1; ++y)
            for (int x = tx0; x < tx1; ++x) {
                double dx, dy;
                samplePosition(scene.image.seed, x, y, s, samples, dx, dy);
                const Ray ray = c.camera.ray(x + dx, y + dy);
                rays.push_back(ray);
                rayPixel.push_back((y - ty0) * tileWidth + (x - tx0));
                double t0 = 0, t1 = -1;
                if (bounds.empty ||
                    !clipToSphere(ray.origin, ray.direction, center, radius, t0, t1))
                    t0 = 0, t1 = -1;  // an empty interval: a miss
                request.add(ray.origin, ray.direction, t0, t1, perspective ? 0.0 : pixelSize,
                            perspective ? pixelSize : 0.0);
            }
        c.marcher.march(request, result, &stats);

        // ---- Hits: colour inputs and normals from one kernel call with every output.
        thread_local std::vector<std::size_t> hits;
        hits.clear();
        for (std::size_t i = 0; i < rays.size(); ++i)
            if (result.hit[i]) hits.push_back(i);
        const std::size_t h = hits.size();
        thread_local std::vector<float> hx, hy, hz, de, smooth, trap, gx, gy, gz;
        for (auto* v : {&hx, &hy, &hz, &de, &smooth, &trap, &gx, &gy, &gz}) v->resize(h);
        thread_local std::vector<int32_t> iterations;
        iterations.resize(h);
        for (std::size_t k = 0; k < h; ++k) {
            const std::size_t i = hits[k];
            const Vec3<double> p = rays[i].origin + rays[i].direction * result.t[i];
            hx[k] = float(p.x);
            hy[k] = float(p.y);
            hz[k] = float(p.z);
        }
        if (h > 0) {
            DistanceOutputs<float> out;
            out.distance = de.data();
            out.iterations = iterations.data();
            out.smoothIterations = smooth.data();
            out.trapMinNorm = trap.data();
            out.gradient[0] = gx.data();
            out.gradient[1] = gy.data();
            out.gradient[2] = gz.data();
            evaluateDistance(c.fractal, hx.data(), hy.data(), hz.data(), h, out, c.kernel, &stats);
        }
        thread_local std::vector<Vec3<double>> normals, points;
        normals.resize(h);
        points.resize(h);
        for (std::size_t k = 0; k < h; ++k) {
            const std::size_t i = hits[k];
            points[k] = rays[i].origin + rays[i].direction * result.t[i];
            const Vec3<double> g{gx[k], gy[k], gz[k]};
            // Inside the set the gradient vanishes (DE = 0): face the viewer.
            normals[k] =
                length(g) > 0 && std::isfinite(length(g)) ? normalize(g) : -rays[i].direction;
        }

        // ---- Shadows: one march per light for all hits.
        thread_local std::vector<std::vector<uint8_t>> lit;
        lit.resize(scene.lights.size());
        for (auto& l : lit) l.assign(h, 1);
        for (std::size_t l = 0; l < scene.lights.size(); ++l) {
            const LightDesc& light = scene.lights[l];
            if (!light.shadows || h == 0) continue;
            shadow.clear();
            for (std::size_t k = 0; k < h; ++k) {
                const double e = (perspective ? pixelSize * result.t[hits[k]] : pixelSize) *
                                 scene.fractal.detail;
                const Vec3<double> start = points[k] + normals[k] * (4 * e);
                const LightSample toLight = sampleLight(light, start);
                double t0 = 0, t1 = -1;
                if (!clipToSphere(start, toLight.direction, center, radius, t0, t1)) t1 = -1;
                shadow.add(start, toLight.direction, t0, std::min(t1, toLight.distance), e, 0);
            }
            c.marcher.march(shadow, shadowResult, &stats);
            for (std::size_t k = 0; k < h; ++k) lit[l][k] = !shadowResult.hit[k];
        }

        // ---- Shading and the AOVs (AOVs from the first sample).
        thread_local std::vector<int> hitOfRay;
        hitOfRay.assign(rays.size(), -1);
        for (std::size_t k = 0; k < h; ++k) hitOfRay[hits[k]] = int(k);
        const MaterialDesc& m = scene.fractal.material;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const int k = hitOfRay[i];
            const Color sky = background(scene.background, rays[i].direction);
            Color color = sky;
            if (k >= 0) {
                Color base = m.color;
                const int maxIterations = scene.fractal.params.maxIterations;
                if (m.coloring == Coloring::Trap)
                    base = palette(double(trap[k]) * 0.9, m.color * 1.2);
                if (m.coloring == Coloring::Iterations)
                    base = palette(double(smooth[k]) / (maxIterations + 1) * 2.5, m.color * 1.2);
                const Vec3<double>& n = normals[k];
                const Vec3<double> toEye = -rays[i].direction;
                Color shaded = base * scene.render.ambient;
                for (std::size_t l = 0; l < scene.lights.size(); ++l) {
                    if (!lit[l][k]) continue;
                    const LightDesc& light = scene.lights[l];
                    const LightSample toLight = sampleLight(light, points[k]);
                    const double lambert = std::max(0.0, dot(n, toLight.direction));
                    if (lambert <= 0) continue;
                    const Vec3<double> half = normalize(toLight.direction + toEye);
                    const double specular =
                        m.specular * std::pow(std::max(0.0, dot(n, half)), m.shininess);
                    const Color radiance = light.color * (light.intensity * toLight.falloff);
                    shaded +=
                        multiply(base * lambert + Color{specular, specular, specular}, radiance) *
                        (1.0 / 3.14159265358979);
                }
                const double fog = std::exp(-scene.render.fogDensity * result.t[i]);
                color = shaded * fog + sky * (1 - fog);
            }
            sum[rayPixel[i]] += color;

            if (s != 0) continue;
            const int px = tx0 + rayPixel[i] % tileWidth - c.crop.x0;
            const int py = ty0 + rayPixel[i] / tileWidth - c.crop.y0;
            const std::size_t o = std::size_t(py) * fb.width + px;
            if (!fb.steps.empty()) fb.steps[o] = float(result.steps[i]);
            if (k < 0) continue;
            if (!fb.depth.empty()) fb.depth[o] = float(result.t[i]);
            for (int a = 0; a < 3; ++a) {
                if (!fb.normal.empty()) fb.normal[3 * o + a] = float(normals[k][a]);
                if (!fb.position.empty()) fb.position[3 * o + a] = float(points[k][a]);
            }
            fb.id[o] = 1;
            if (!fb.iterations.empty()) fb.iterations[o] = smooth[k];
        }
    }
    for (int p = 0; p < tilePixels; ++p) {
        const int px = tx0 + p % tileWidth - c.crop.x0;
        const int py = ty0 + p / tileWidth - c.crop.y0;
        const std::size_t o = std::size_t(py) * fb.width + px;
        for (int a = 0; a < 3; ++a) fb.rgba[4 * o + a] = float(sum[p][a] / samples);
        fb.rgba[4 * o + 3] = 1;
    }
}

// ---- Tile jobs -------------------------------------------------------------------------------

// What every tile of a band shares.
struct BandWork {
    const Context* context;
    Framebuffer* fb;
    const RenderOptions* options;
    std::atomic<int>* done;
    int tiles;  // in the whole image, for progress
};

struct TileJob {
    const BandWork* work;
    int x0, y0, x1, y1;
    KernelStats stats;  // this tile's, summed by the caller after the loop
};

void runTile(TileJob& job) {
    const BandWork& w = *job.work;
    if (w.options->cancel && w.options->cancel->load()) return;
    renderTile(*w.context, job.x0, job.y0, job.x1, job.y1, *w.fb, job.stats);
    const int finished = ++*w.done;
    if (w.options->progress) w.options->progress(finished, w.tiles);
}

}  // namespace

// ---- Entry -----------------------------------------------------------------------------------

PreparedFractal<float> prepareFloatFractal(const FractalParams<double>& p) {
    auto narrow = [](const Quaternion<double>& q) {
        return Quaternion<float>{float(q.w), float(q.x), float(q.y), float(q.z)};
    };
    FractalParams<float> f;
    f.formula = p.formula;
    f.power = float(p.power);
    f.c = narrow(p.c);
    f.z0 = narrow(p.z0);
    f.maxIterations = p.maxIterations;
    f.bailout = float(p.bailout);
    f.derivative = p.derivative;
    f.slice.origin = narrow(p.slice.origin);
    for (int i = 0; i < 3; ++i) f.slice.basis[i] = narrow(p.slice.basis[i]);
    f.rotation = {narrow(p.rotation.left), narrow(p.rotation.right)};
    return prepareFractal(f);
}

std::size_t bytesPerPixel(const Scene& scene, const RenderOptions& options) {
    std::size_t floats = 4 + 1;  // RGBA, id
    for (const auto& [name, channels] : {std::pair<const char*, int>{"Z", 1},
                                         {"N", 3},
                                         {"P", 3},
                                         {"iterations", 1},
                                         {"steps", 1}}) {
        const auto& aovs = scene.output.aovs;
        if (options.allAovs || std::find(aovs.begin(), aovs.end(), name) != aovs.end())
            floats += channels;
    }
    return floats * sizeof(float);
}

int bandRows(const Scene& scene, const RenderOptions& options, int cropWidth, int cropHeight) {
    if (options.bandRows > 0) return std::min(options.bandRows, cropHeight);
    // Whole tile rows up to kBandBytes: one band for ordinary frames, thin bands for posters.
    const std::size_t rowBytes = std::size_t(cropWidth) * bytesPerPixel(scene, options);
    const std::size_t tileRows = std::max<std::size_t>(1, kBandBytes / (rowBytes * kTileSize));
    return int(std::min<std::size_t>(std::size_t(cropHeight), tileRows * kTileSize));
}

void renderBands(const Scene& scene, const RenderOptions& options, RenderStats& stats,
                 const BandSink& sink) {
    const auto start = std::chrono::steady_clock::now();
    Crop crop = options.crop;
    if (crop.width() <= 0 || crop.height() <= 0)
        crop = {0, 0, scene.image.width, scene.image.height};

    const Camera camera(scene.camera, scene.image.width, scene.image.height);
    const PreparedFractal<float> fractal = prepareFloatFractal(scene.fractal.params);
    const Marcher marcher(fractal, scene.fractal.detail, scene.render.maxSteps, options.kernel);
    // Only the AOVs the scene asks for (id is always kept: tests and masks use it).
    auto wanted = [&](const char* name) {
        const auto& aovs = scene.output.aovs;
        return options.allAovs || std::find(aovs.begin(), aovs.end(), name) != aovs.end();
    };

    const int rowsPerBand = bandRows(scene, options, crop.width(), crop.height());
    const int tilesX = (crop.width() + kTileSize - 1) / kTileSize;
    const int tiles = tilesX * ((crop.height() + kTileSize - 1) / kTileSize);
    std::atomic<int> done{0};
    std::vector<TileJob> jobs;
    Framebuffer fb;
    for (int bandY0 = crop.y0; bandY0 < crop.y1; bandY0 += rowsPerBand) {
        const int bandY1 = std::min(bandY0 + rowsPerBand, crop.y1);
        fb.width = crop.width();
        fb.height = bandY1 - bandY0;
        const std::size_t pixels = std::size_t(fb.width) * fb.height;
        fb.rgba.assign(4 * pixels, 0);
        fb.id.assign(pixels, 0);
        if (wanted("Z")) fb.depth.assign(pixels, std::numeric_limits<float>::infinity());
        if (wanted("N")) fb.normal.assign(3 * pixels, 0);
        if (wanted("P")) fb.position.assign(3 * pixels, 0);
        if (wanted("iterations")) fb.iterations.assign(pixels, 0);
        if (wanted("steps")) fb.steps.assign(pixels, 0);

        const Crop band{crop.x0, bandY0, crop.x1, bandY1};
        const int bandTilesY = (band.height() + kTileSize - 1) / kTileSize;
        const Context context{scene,          camera, fractal,       marcher,
                              options.kernel, band,   options.cancel};
        // One job per tile, each with its own stats slot. The loop body captures nothing: all it
        // reads comes through the jobs, written before the loop (see thread_edges.h).
        const BandWork work{&context, &fb, &options, &done, tiles};
        jobs.resize(std::size_t(tilesX) * bandTilesY);
        for (std::size_t t = 0; t < jobs.size(); ++t) {
            const int tx0 = band.x0 + int(t % tilesX) * kTileSize;
            const int ty0 = band.y0 + int(t / tilesX) * kTileSize;
            jobs[t] = {&work,
                       tx0,
                       ty0,
                       std::min(tx0 + kTileSize, band.x1),
                       std::min(ty0 + kTileSize, band.y1),
                       KernelStats{}};
        }
        ParallelForEdges::beforeLoop();
        tbb::parallel_for(tbb::blocked_range<TileJob*>(jobs.data(), jobs.data() + jobs.size(), 1),
                          [](const tbb::blocked_range<TileJob*>& r) {
                              ParallelForEdges::bodyStarts();
                              for (TileJob* job = r.begin(); job != r.end(); ++job) runTile(*job);
                              ParallelForEdges::bodyEnds();
                          });
        ParallelForEdges::afterLoop();
        for (const TileJob& job : jobs) stats.kernel += job.stats;
        if (options.cancel && options.cancel->load()) throw Interrupted();
        sink(fb, bandY0 - crop.y0);
    }
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats.kernelName =
        kernelName(options.kernel.target == Kernel::kAuto ? bestSimdKernel() : options.kernel);
}

Framebuffer renderScene(const Scene& scene, const RenderOptions& options, RenderStats& stats) {
    RenderOptions whole = options;
    whole.bandRows = std::numeric_limits<int>::max();  // one band: the whole frame
    Framebuffer frame;
    renderBands(scene, whole, stats, [&](Framebuffer& band, int) { frame = std::move(band); });
    return frame;
}

}  // namespace qjulia::render
