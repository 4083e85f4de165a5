// src/explore/c_plane.h: the map of c: the quaternion Mandelbrot set through the current c.
//
// A quaternion Julia set J_c is connected exactly when c lies in the Mandelbrot set of the same
// formula (z <- z^p + c from z = 0), so a map of that set near c shows where the interesting
// Julia sets are: on and just inside its boundary. The map is a plane through c spanned by two
// of the axes w, x, y, z; the other two components stay those of c. Each pixel is iterated by
// the kernels the renderer uses (the Mandelbrot formula with the plane as its slice).
#pragma once

#include <qjulia/quaternion.h>

#include <string>

#include "src/util/framebuffer.h"

namespace qjulia::explore {

struct CPlaneView {
    Quaterniond c{-0.2, 0.8, 0, 0};
    int axisA = 0, axisB = 1;         // 0 w, 1 x, 2 y, 3 z; the map's horizontal and vertical
    double centerA = 0, centerB = 0;  // the map's centre, in those components
    double span = 4;                  // the width and height the map covers
    int size = 256;                   // pixels a side
    int iterations = 64;
    double power = 2;
    double bailout = 2;
};

// The axes of a plane's name ("wx", "yz", ...): false when it is not two different axes.
bool parsePlane(const std::string& name, int& axisA, int& axisB);

// The c of pixel (px, py), the top row being the largest B.
Quaterniond cOfPixel(const CPlaneView& view, double px, double py);

// The map as linear RGBA: the set dark, the outside shaded by its smooth escape count.
util::Framebuffer cPlaneImage(const CPlaneView& view);

}  // namespace qjulia::explore
