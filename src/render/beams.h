// src/render/beams.h: cone marching for blocks of primary rays.
//
// Most primary rays spend their first steps crossing empty space that their neighbours cross
// too. A block of kBlock x kBlock pixels shares one cone: its centre ray c(t) = o + t d, and a
// radius r(t) = r0 + k t within which every ray of the block lies at the same parameter t
// (|o_i + t d_i - c(t)| <= r0 + k t, with r0 and k the largest offsets of the block's corner
// rays: the angle to the axis, and an orthographic offset, are largest at a corner). A ball of
// radius D around c(t) that holds no point of the set then clears every ray of the block:
//   forward,  a step s <= (D - r(t)) / (1 + k) clears all their points in [t, t + s];
//   backward, at the cone's first point t_e (the centre's entry into the bounding sphere), a ray
//             whose own entry is no earlier than t_e - (D - r(t_e)) is clear from its entry on.
// D is 0.9 times the distance estimate: the bound DistanceEstimate.IsASafeLowerBound holds DE to
// (no point of the set lies within 0.9 DE). The cone stops when its clear margin falls below a
// quarter of its radius, where the rays' own steps would no longer be much longer than its; each
// ray then starts its own march where the cone stopped.
//
// Blocks sit on the image's pixel grid, not on tiles or bands, and a cone depends only on its
// block, the camera and the fractal, so every crop, band and thread count starts each ray at the
// same place. Cameras with a lens are not coned: their rays leave from the whole aperture.
#pragma once

#include <qjulia/camera.h>
#include <qjulia/kernels.h>
#include <qjulia/scene.h>

#include <cstdint>
#include <vector>

namespace qjulia::render {

struct Beam {
    bool useful = false;       // whether the cone cleared anything
    double t = 0;              // object space: every ray of the block is clear up to here
    double earliestEntry = 0;  // ... if its sphere entry is no earlier than this
    int32_t steps = 0;         // distance evaluations the cone took
};

class PrimaryBeams {
  public:
    static constexpr int kBlock = 8;  // pixels per side

    // The cones of every block that pixels [x0, x1) x [y0, y1) of the image touch, marched into
    // the fractal with the given transform (object space = the marcher's).
    void march(const Camera& camera, int imageWidth, int imageHeight,
               const PreparedFractal<float>& fractal, const Transform& transform, Kernel kernel,
               int x0, int y0, int x1, int y1, KernelStats& stats);

    // The cone of pixel (x, y), which must lie in march's rectangle.
    const Beam& at(int x, int y) const {
        return beams_[std::size_t((y / kBlock - blockY0_) * columns_ + (x / kBlock - blockX0_))];
    }

  private:
    int blockX0_ = 0, blockY0_ = 0, columns_ = 0;
    std::vector<Beam> beams_;
};

}  // namespace qjulia::render
