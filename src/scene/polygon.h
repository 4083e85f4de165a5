// src/scene/polygon.h: a mesh file's polygons as triangles, concave ones included.
//
// OBJ and PLY faces may have any number of corners, and modelling tools write concave ones (an L,
// a star, a letter). A fan from the first corner covers a concave polygon wrongly, with triangles
// outside it and parts of it twice, so polygons of more than three corners are cut by ear
// clipping (Eberly, "Triangulation by Ear Clipping") in the plane of their Newell normal. Written
// here because Debian packages no C++ triangulator (mapbox's earcut is packaged for Python
// only), and the readers need it for both formats; polygons have a handful of corners, so the
// O(n^2) clipping is never a cost.
#pragma once

#include <qjulia/vec.h>

#include <array>
#include <cstdint>
#include <vector>

namespace qjulia::scene {

// Appends the triangles of `polygon` (indices into `positions`, in order around it) to `out`,
// wound as the polygon is. Triangles without area are left out; a polygon that crosses itself,
// which has no ears to cut, is finished as a fan.
void triangulatePolygon(const std::vector<Vec3<float>>& positions,
                        const std::vector<uint32_t>& polygon,
                        std::vector<std::array<uint32_t, 3>>& out);

}  // namespace qjulia::scene
