// src/scene/mesh_loader.h: triangle meshes from Wavefront OBJ and PLY files.
//
// For the scene's `mesh` objects. Polygons are triangulated as fans. Every problem with a file is
// a MeshError naming the file and the line (for binary PLY data, the element and its number), so
// that a corrupt mesh reaches the user like any other scene error. Counts in a header are checked
// against the file's size before anything is allocated.
#pragma once

#include <qjulia/error.h>
#include <qjulia/scene.h>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace qjulia::scene {

using qjulia::TriangleMesh;  // in scene.h: a scene's mesh objects carry theirs

// By extension: .obj or .ply (case-insensitive). Throws MeshError.
TriangleMesh loadMesh(const std::string& path);

// The same from bytes in memory; `name` stands for the file in messages.
TriangleMesh parseObj(std::string_view text, const std::string& name);
TriangleMesh parsePly(std::string_view bytes, const std::string& name);

}  // namespace qjulia::scene
