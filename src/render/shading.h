// src/render/shading.h: colours, palettes, checkers, light and hemisphere sampling, and the
// per-pixel random numbers that keep every image independent of threads and tiles.
#pragma once

#include <qjulia/scene.h>
#include <qjulia/vec.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace qjulia::render {

using Color = Vec3<double>;

inline Color multiply(const Color& a, const Color& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

// ---- Deterministic random numbers ------------------------------------------------------------

inline uint64_t mix(uint64_t x) {  // splitmix64's finaliser
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

inline double unitFromHash(uint64_t h) { return double(h >> 11) * (1.0 / 9007199254740992.0); }

inline uint32_t reverseBits(uint32_t v) {
    v = (v << 16) | (v >> 16);
    v = ((v & 0x00ff00ffu) << 8) | ((v & 0xff00ff00u) >> 8);
    v = ((v & 0x0f0f0f0fu) << 4) | ((v & 0xf0f0f0f0u) >> 4);
    v = ((v & 0x33333333u) << 2) | ((v & 0xccccccccu) >> 2);
    return ((v & 0x55555555u) << 1) | ((v & 0xaaaaaaaau) >> 1);
}

// Point `index` of the first two dimensions of Sobol's sequence, as 32-bit fractions: the van der
// Corput sequence, and the dimension whose direction numbers are v_k = v_(k-1) ^ (v_(k-1) >> 1).
// Together a (0, 2)-sequence: the first 2^m points put one in every elementary interval of area
// 2^-m, however the unit square is cut.
inline void sobol2(uint32_t index, uint32_t& x, uint32_t& y) {
    x = reverseBits(index);
    y = 0;
    for (uint32_t v = 1u << 31; index; index >>= 1, v ^= v >> 1)
        if (index & 1) y ^= v;
}

// Owen's nested uniform scrambling, by Laine and Karras's hash on the reversed bits: each bit of
// the fraction is flipped by a function of the seed and of the bits above it only, which keeps
// the sequence's stratification and makes every seed an independent randomisation of it.
inline uint32_t owenScramble(uint32_t fraction, uint32_t seed) {
    uint32_t v = reverseBits(fraction);
    v += seed;
    v ^= v * 0x6c50b47cu;
    v ^= v * 0xb82f1e52u;
    v ^= v * 0xc7afe638u;
    v ^= v * 0x8d22f6e6u;
    return reverseBits(v);
}

// The random numbers of one pixel sample. Every number it draws is a function of the scene's
// seed, the pixel, the sample and what the number is for, never of the order of work, so images
// are the same on any thread count, tile, band, crop and shard. Each use draws from the pixel's
// own Owen-scrambled 2D Sobol sequence (a scramble per pixel and use): sample s takes points
// s * count .. s * count + count - 1, so the pixel's samples of a use are stratified together,
// as pbrt's Sobol samplers are, instead of landing independently.
struct SampleKey {
    uint64_t pixel;   // the pixel's stream
    uint32_t sample;  // which of its samples
    SampleKey(uint64_t seed, int px, int py, int sampleIndex)
        : pixel(mix(seed ^ mix(uint64_t(uint32_t(px)) << 32 | uint32_t(py)))),
          sample(uint32_t(sampleIndex)) {}
    // Draw `index` of `count` that this sample makes for use `purpose`: two numbers in [0, 1).
    void uniform2(uint32_t purpose, uint32_t index, uint32_t count, double& u, double& v) const {
        uint32_t x, y;
        sobol2(sample * count + index, x, y);
        const uint64_t scramble = mix(pixel ^ (uint64_t(purpose) << 40));
        constexpr double kFraction = 1.0 / 4294967296.0;
        u = owenScramble(x, uint32_t(scramble)) * kFraction;
        v = owenScramble(y, uint32_t(scramble >> 32)) * kFraction;
    }
};

enum RandomPurpose : uint32_t { kPixelJitter = 1, kLens = 2, kAmbientOcclusion = 3, kLight = 16 };

// ---- Sampling --------------------------------------------------------------------------------

// Two unit vectors completing n (unit) to an orthonormal frame.
inline void orthonormalFrame(const Vec3<double>& n, Vec3<double>& u, Vec3<double>& v) {
    const Vec3<double> helper = std::abs(n.x) < 0.9 ? Vec3<double>{1, 0, 0} : Vec3<double>{0, 1, 0};
    u = normalize(cross(helper, n));
    v = cross(n, u);
}

// A uniform point of the unit disc. (Single-precision sine and cosine: a sample position needs
// no more, and the double ones were a sixth of a soft-shadowed frame's time.)
inline void diskPoint(double u, double v, double& x, double& y) {
    const float r = std::sqrt(float(u)), phi = 6.2831853f * float(v);
    x = r * std::cos(phi);
    y = r * std::sin(phi);
}

// Cosine-weighted direction about n, whose frame (a, b, n) is given: the ambient-occlusion
// estimator's importance sampling.
inline Vec3<double> cosineHemisphere(const Vec3<double>& n, const Vec3<double>& a,
                                     const Vec3<double>& b, double u, double v) {
    double x, y;
    diskPoint(u, v, x, y);
    return a * x + b * y + n * std::sqrt(std::max(0.0, 1 - x * x - y * y));
}

// Where a light is seen from a point: the unit direction toward it, how far it is, and its
// inverse-square falloff (1 for directional lights, which are infinitely far).
struct LightSample {
    Vec3<double> direction;
    double distance = std::numeric_limits<double>::infinity();
    double falloff = 1;
};

// The light's centre as seen from `point`.
inline LightSample lightCentre(const LightDesc& light, const Vec3<double>& point) {
    if (light.type == LightType::Directional) return {normalize(-light.direction)};
    const Vec3<double> toLight = light.position - point;
    const double d2 = std::max(lengthSquared(toLight), 1e-12);
    const double d = std::sqrt(d2);
    return {toLight / d, d, 1 / std::max(d2, 1e-6)};
}

// A light's centre as seen from many points. A directional light's is the same from every one
// and is computed once: normalize's square root and three divisions, in a chain for every shadow
// ray and shaded point, showed in a frame's profile. The same bits as lightCentre.
class LightCentres {
  public:
    explicit LightCentres(const LightDesc& light)
        : light_(&light),
          directional_(light.type == LightType::Directional),
          sun_(directional_ ? lightCentre(light, {}) : LightSample{}) {}
    LightSample from(const Vec3<double>& point) const {
        return directional_ ? sun_ : lightCentre(*light_, point);
    }

  private:
    const LightDesc* light_;
    bool directional_;
    LightSample sun_;
};

// The light's angular radius from `point`: 0 for a hard light.
inline double lightAngularRadius(const LightDesc& light, const LightSample& centre) {
    if (light.type == LightType::Directional) return light.angle * 3.141592653589793 / 360;
    return light.radius > 0 ? std::atan2(light.radius, centre.distance) : 0.0;
}

// A soft light as seen from one point: its centre and the frame its disc is sampled in.
struct LightDisc {
    LightSample centre;
    Vec3<double> a, b;  // with centre.direction, an orthonormal frame
    double spread;      // directional: tan of the angular radius

    LightDisc(const LightDesc& light, const Vec3<double>& point)
        : centre(lightCentre(light, point)),
          spread(light.type == LightType::Directional ? std::tan(lightAngularRadius(light, centre))
                                                      : 0.0) {
        orthonormalFrame(centre.direction, a, b);
    }

    // A point of the light's disc (point light) or a direction of its cone (directional),
    // uniform over its area.
    LightSample sample(const LightDesc& light, const Vec3<double>& point, double u,
                       double v) const {
        double x, y;
        diskPoint(u, v, x, y);
        if (light.type == LightType::Directional)
            return {normalize(centre.direction + (a * x + b * y) * spread)};
        const Vec3<double> toLight = light.position + (a * x + b * y) * light.radius - point;
        const double d = std::max(length(toLight), 1e-6);
        return {toLight / d, d, centre.falloff};
    }
};

// ---- Palettes and patterns -------------------------------------------------------------------

// Quilez's cosine palette tinted by the material colour: the default, and the look of the
// scenes made before named palettes.
inline Color cosinePalette(double t, const Color& tint) {
    // cos 2pi(t + phase) for the three phases 0, 0.33 and 0.67, from one sine and cosine of 2pi t
    // by the angle-addition formula: three library cosines per shaded point were a visible part
    // of a frame. In single precision, of t's fraction: 1e-7 of a colour is far below any
    // output's step, and the double sine and cosine still showed in a profile.
    const double twoPi = 6.283185307179586;
    const float angle = float(twoPi * (t - std::floor(t)));
    const double c = std::cos(angle), s = std::sin(angle);
    const double cosG = -0.48175367410171543, sinG = 0.8763066800438635;   // of 2pi 0.33
    const double cosB = -0.48175367410171527, sinB = -0.8763066800438636;  // of 2pi 0.67
    const Color p{0.5 + 0.5 * c, 0.5 + 0.5 * (c * cosG - s * sinG),
                  0.5 + 0.5 * (c * cosB - s * sinB)};
    return multiply(p * 0.6 + Color{0.4, 0.4, 0.4}, tint);
}

// A cyclic palette through `stops`, at position t (any real; it wraps every 1).
inline Color stopsPalette(double t, const std::vector<Color>& stops) {
    const double wrapped = t - std::floor(t);
    const double x = wrapped * double(stops.size());
    const std::size_t i = std::min(std::size_t(x), stops.size() - 1);
    const double f = x - double(i);
    const double s = f * f * (3 - 2 * f);  // smooth between stops
    return stops[i] * (1 - s) + stops[(i + 1) % stops.size()] * s;
}

// The named palettes' stops (docs/scene-format.md shows them).
inline const std::vector<Color>& namedPaletteStops(const std::string& name) {
    static const std::vector<Color> fire{
        {0.05, 0.0, 0.0}, {0.6, 0.05, 0.0}, {1.0, 0.45, 0.0}, {1.0, 0.9, 0.4}, {0.7, 0.2, 0.02}};
    static const std::vector<Color> ice{
        {0.02, 0.05, 0.2}, {0.1, 0.35, 0.7}, {0.6, 0.85, 1.0}, {0.95, 0.98, 1.0}, {0.2, 0.5, 0.8}};
    static const std::vector<Color> viridis{{0.27, 0.0, 0.33},
                                            {0.23, 0.32, 0.55},
                                            {0.13, 0.57, 0.55},
                                            {0.37, 0.79, 0.38},
                                            {0.99, 0.91, 0.14}};
    static const std::vector<Color> none;
    return name == "fire" ? fire : name == "ice" ? ice : name == "viridis" ? viridis : none;
}

// A material's palette, looked up once for all of its hits: comparing the palette's name with
// every named one for each hit showed in a frame's profile.
class Palette {
  public:
    explicit Palette(const MaterialDesc& m)
        : stops_(m.palette.name == "custom" ? &m.palette.stops
                                            : &namedPaletteStops(m.palette.name)),
          tint_(m.color * 1.2) {
        if (stops_->empty()) stops_ = nullptr;  // Quilez's cosine palette
    }
    Color operator()(double t) const {
        return stops_ ? stopsPalette(t, *stops_) : cosinePalette(t, tint_);
    }

  private:
    const std::vector<Color>* stops_;
    Color tint_;
};

// The mean of the square wave (-1)^floor(t) over [x - w, x + w]: the difference of its integral,
// a triangle wave, across the box (the box-filtered checker of Apodaca and Gritz, which pbrt-v4
// uses for its checkerboard). w = 0 is the wave itself.
inline double filteredSquareWave(double x, double w) {
    auto integral = [](double t) {
        const double m = t - 2 * std::floor(t / 2);  // t mod 2, in [0, 2)
        return m < 1 ? m : 2 - m;
    };
    if (w < 1e-9) return (long(std::floor(x)) & 1) ? -1.0 : 1.0;
    return (integral(x + w) - integral(x - w)) / (2 * w);
}

// The 3D checker of a surface material at an object-space point, box-filtered over the pixel's
// footprint there: `halfWidth` is the footprint's half-extent along each object axis. The checker
// is the product of three square waves, so its box average is the product of theirs: exact, with
// no moire where cells shrink below a pixel toward the horizon, and the plain checker where the
// footprint is a point.
inline Color surfaceAlbedo(const MaterialDesc& m, const Vec3<double>& objectPoint,
                           const Vec3<double>& halfWidth = {0, 0, 0}) {
    if (!m.checkerColor) return m.color;
    // A hair's offset keeps a plane through a cell boundary (y = 0) from flickering between cells.
    const Vec3<double> q = objectPoint / m.checkerSize + Vec3<double>{1e-7, 1e-7, 1e-7};
    const Vec3<double> w = halfWidth / m.checkerSize;
    const double wave =
        filteredSquareWave(q.x, w.x) * filteredSquareWave(q.y, w.y) * filteredSquareWave(q.z, w.z);
    const double checker = 0.5 * (1 - wave);  // 0: all `color`, 1: all `checker`
    return m.color * (1 - checker) + *m.checkerColor * checker;
}

}  // namespace qjulia::render
