// tests/mesh_test.cpp: the OBJ and PLY readers: faces, index forms, binary layouts, normals and
// texture coordinates, concave polygons, and errors that name the file and the line.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "src/scene/mesh_loader.h"

namespace qjulia::scene {
namespace {

// The summed area of a mesh's triangles: a triangulation that covers its polygons exactly, no
// more and nothing twice, has their area.
double area(const TriangleMesh& m) {
    double sum = 0;
    for (const auto& t : m.triangles) {
        const Vec3<float>&a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
        const Vec3<double> u{double(b.x) - a.x, double(b.y) - a.y, double(b.z) - a.z};
        const Vec3<double> v{double(c.x) - a.x, double(c.y) - a.y, double(c.z) - a.z};
        sum += 0.5 * length(cross(u, v));
    }
    return sum;
}

MeshError objError(const std::string& text) {
    try {
        parseObj(text, "m.obj");
    } catch (const MeshError& e) {
        return e;
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return MeshError("", 0, "");
}

MeshError plyError(const std::string& bytes) {
    try {
        parsePly(bytes, "m.ply");
    } catch (const MeshError& e) {
        return e;
    }
    ADD_FAILURE() << "no error for:\n" << bytes;
    return MeshError("", 0, "");
}

const char* kCubeObj = R"(# a unit cube, quads
o cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
vn 0 0 1
vt 0 0
f 1 2 3 4
f 5/1 6/1 7/1 8/1
f 1//1 2//1 6//1 5//1
f 4/1/1 3/1/1 7/1/1 8/1/1
f -8 -4 -1 -5
f 2 3 7 6
)";

TEST(MeshReader, ObjQuadsAndEveryIndexForm) {
    const TriangleMesh m = parseObj(kCubeObj, "cube.obj");
    EXPECT_EQ(m.triangles.size(), 12u);
    EXPECT_DOUBLE_EQ(area(m), 6.0);
    // Corners with a texture coordinate or a normal are vertices of their own: the 8 positions
    // of the plain faces, and 4 for each of the three faces that name vt, vn or both.
    EXPECT_EQ(m.positions.size(), 20u);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    // f -8 -4 -1 -5 is 1 5 8 4 in absolute terms: the x = 0 face.
    for (uint32_t i : m.triangles[8]) EXPECT_EQ(m.positions[i].x, 0.0f);
    for (const auto& t : m.triangles)
        for (uint32_t i : t) EXPECT_LT(i, m.positions.size());
}

TEST(MeshReader, ObjNormalsAndTextureCoordinatesPerCorner) {
    const TriangleMesh m = parseObj(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 2\nvn 1 0 0\nvt 0.25 0.5\nvt 1\n"
        "f 1/1/1 2/2/2 3//1\n",
        "t.obj");
    ASSERT_EQ(m.positions.size(), 3u);
    ASSERT_EQ(m.normals.size(), 3u);
    ASSERT_EQ(m.uvs.size(), 3u);
    EXPECT_EQ(m.normals[0].z, 1.0f);  // made unit
    EXPECT_EQ(m.normals[1].x, 1.0f);
    EXPECT_EQ(m.uvs[0], (std::array<float, 2>{0.25f, 0.5f}));
    EXPECT_EQ(m.uvs[1], (std::array<float, 2>{1.0f, 0.0f}));  // v defaults to 0
    EXPECT_EQ(m.uvs[2], (std::array<float, 2>{0.0f, 0.0f}));  // none given
    MeshError e = objError("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n");
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(std::string(e.what()).find("normal 2 is not defined"), std::string::npos) << e.what();
    e = objError("v 0 0 0\nf 1/3 1 1\n");
    EXPECT_NE(std::string(e.what()).find("texture coordinate 3"), std::string::npos) << e.what();
    e = objError("vn 0 0\n");
    EXPECT_NE(std::string(e.what()).find("'vn x y z'"), std::string::npos) << e.what();
    e = objError("vt 0 nan\n");
    EXPECT_NE(std::string(e.what()).find("not a finite number"), std::string::npos) << e.what();
}

// Concave polygons, as modelling tools write them: a fan from the first corner would put
// triangles outside them and cover parts twice, and the area would be wrong.
TEST(MeshReader, ConcavePolygonsAreCutIntoEars) {
    // An L of area 3, starting at its inner (reflex) corner, where a fan fails.
    const TriangleMesh l =
        parseObj("v 1 1 0\nv 1 2 0\nv 0 2 0\nv 0 0 0\nv 2 0 0\nv 2 1 0\nf 1 2 3 4 5 6\n", "l.obj");
    EXPECT_EQ(l.triangles.size(), 4u);
    EXPECT_NEAR(area(l), 3.0, 1e-12);
    // A five-pointed star of ten corners, tilted out of every axis plane, both windings.
    for (const bool reversed : {false, true}) {
        std::string obj;
        const double pi = 3.14159265358979323846;
        for (int k = 0; k < 10; ++k) {
            const double r = k % 2 ? 0.4 : 1.0, a = 2 * pi * k / 10;
            const double x = r * std::cos(a), y = r * std::sin(a);
            obj += fmt::format("v {} {} {}\n", x, 0.6 * y, 0.8 * y + 0.1 * x);
        }
        obj += "f";
        for (int k = 0; k < 10; ++k) obj += fmt::format(" {}", reversed ? 10 - k : k + 1);
        obj += "\n";
        const TriangleMesh star = parseObj(obj, "star.obj");
        EXPECT_EQ(star.triangles.size(), 8u);
        // The star's area: ten triangles from the centre to each edge.
        double expected = 0;
        for (int k = 0; k < 10; ++k) {
            const double r0 = k % 2 ? 0.4 : 1.0, r1 = k % 2 ? 1.0 : 0.4;
            expected += 0.5 * r0 * r1 * std::sin(2 * pi / 10);
        }
        // The plane's scale: (x, 0.6 y, 0.8 y + 0.1 x) stretches areas by |(1, 0, .1) x (0, .6,
        // .8)|.
        expected *= length(cross(Vec3<double>{1, 0, 0.1}, Vec3<double>{0, 0.6, 0.8}));
        EXPECT_NEAR(area(star), expected, 1e-5) << (reversed ? "reversed" : "forward");
    }
}

TEST(MeshReader, ObjErrorsNameTheLine) {
    MeshError e = objError("v 0 0 0\nv 1 0 0\nf 1 2 3\n");
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("vertex 3 is not defined"), std::string::npos) << e.what();
    e = objError("v 0 0 0\nv 1 nan 0\n");
    EXPECT_EQ(e.line(), 2) << e.what();
    e = objError("v 0 0 0\nv 1 0 0\nv 0 1 0\nbogus 1 2\nf 1 2 3\n");
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(std::string(e.what()).find("unknown OBJ statement 'bogus'"), std::string::npos);
    e = objError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n");
    EXPECT_EQ(e.line(), 4) << e.what();
    e = objError("v 0 0 0\n");
    EXPECT_NE(std::string(e.what()).find("no faces"), std::string::npos) << e.what();
    e = objError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n");
    EXPECT_EQ(e.line(), 4) << e.what();
}

const char* kPlyHeader =
    "ply\nformat %s 1.0\ncomment made by a test\nelement vertex 4\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property uchar red\nelement face 2\n"
    "property list uchar int vertex_indices\nend_header\n";

std::string header(const char* format) {
    char buffer[512];
    std::snprintf(buffer, sizeof buffer, kPlyHeader, format);
    return buffer;
}

// A binary file read as OBJ or PLY: its bytes reach the message quoted printably, so escape
// codes in it cannot drive the user's terminal.
TEST(MeshReader, GarbageIsQuotedPrintably) {
    const std::string escape = "\x1b[31mRED\x07";
    const MeshError obj = objError("v 0 0 0\n" + escape + " 1 2\n");
    EXPECT_EQ(obj.line(), 2);
    EXPECT_NE(std::string(obj.what()).find("'\\x1b[31mRED\\x07'"), std::string::npos) << obj.what();
    const MeshError ply = plyError("ply\nformat ascii 1.0\n" + escape + "\n");
    EXPECT_NE(std::string(ply.what()).find("\\x1b[31mRED\\x07"), std::string::npos) << ply.what();
    for (const MeshError& e : {obj, ply})
        for (char c : std::string(e.what()))
            EXPECT_TRUE(c >= 0x20 && c < 0x7f) << int(c) << " in " << e.what();
    const MeshError longWord = objError(std::string(500, 'q') + " 1\n");
    EXPECT_LT(std::string(longWord.what()).size(), 120u) << longWord.what();
}

TEST(MeshReader, PlyAscii) {
    const std::string ply =
        header("ascii") + "0 0 0 255\n1 0 0 255\n1 1 0 255\n0 1 0 255\n4 0 1 2 3\n3 0 2 1\n";
    const TriangleMesh m = parsePly(ply, "quad.ply");
    EXPECT_EQ(m.positions.size(), 4u);
    EXPECT_EQ(m.triangles.size(), 3u);
    EXPECT_EQ(m.positions[2].x, 1.0f);
    EXPECT_EQ(m.positions[2].y, 1.0f);
}

template <typename T>
void put(std::string& out, T value, bool bigEndian) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    if (bigEndian) std::reverse(bytes, bytes + sizeof(T));
    out.append(bytes, sizeof(T));
}

std::string binaryPly(bool bigEndian) {
    std::string ply = header(bigEndian ? "binary_big_endian" : "binary_little_endian");
    const float corners[4][3] = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
    for (const auto& c : corners) {
        for (float v : c) put(ply, v, bigEndian);
        put(ply, uint8_t(7), bigEndian);
    }
    put(ply, uint8_t(4), bigEndian);
    for (int32_t i : {0, 1, 2, 3}) put(ply, i, bigEndian);
    put(ply, uint8_t(3), bigEndian);
    for (int32_t i : {0, 2, 1}) put(ply, i, bigEndian);
    return ply;
}

TEST(MeshReader, PlyBinaryBothEndians) {
    for (const bool big : {false, true}) {
        const TriangleMesh m = parsePly(binaryPly(big), "quad.ply");
        ASSERT_EQ(m.positions.size(), 4u) << big;
        EXPECT_EQ(m.triangles.size(), 3u);
        EXPECT_EQ(m.positions[1].x, 2.0f) << (big ? "big" : "little") << " endian";
        EXPECT_DOUBLE_EQ(area(m), 6.0);  // the 2 x 2 quad and half of it again
        EXPECT_EQ(m.triangles[2], (std::array<uint32_t, 3>{0, 2, 1}));
    }
}

TEST(MeshReader, PlyNormalsAndTextureCoordinates) {
    const std::string ply =
        "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
        "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\nproperty float s\n"
        "property float t\nend_header\n3 0 1 2\n0 0 0 0 0 3 0 0\n1 0 0 0 0 1 1 0\n"
        "0 1 0 0 0 0 0 1\n";
    const TriangleMesh m = parsePly(ply, "tri.ply");  // faces before vertices, as PLY allows
    ASSERT_EQ(m.triangles.size(), 1u);
    ASSERT_EQ(m.normals.size(), 3u);
    ASSERT_EQ(m.uvs.size(), 3u);
    EXPECT_EQ(m.normals[0].z, 1.0f);
    EXPECT_EQ(m.normals[2].z, 0.0f);  // no length: the triangle shades flat
    EXPECT_EQ(m.uvs[1], (std::array<float, 2>{1.0f, 0.0f}));
    EXPECT_EQ(m.uvs[2], (std::array<float, 2>{0.0f, 1.0f}));
}

// An element without properties holds nothing, whatever its count: a fuzzed header with one of
// 9 million items (and one of 10^9 here) kept the reader looping over empty items.
TEST(MeshReader, PlyElementsWithoutPropertiesAreEmpty) {
    for (const bool binary : {false, true}) {
        std::string ply = binary ? binaryPly(false)
                                 : header("ascii") +
                                       "0 0 0 255\n2 0 0 255\n2 2 0 255\n0 2 0 255\n"
                                       "4 0 1 2 3\n3 0 2 1\n";
        const std::size_t end = ply.find("end_header");
        ply.insert(end, "element nothing 1000000000\n");
        const TriangleMesh m = parsePly(ply, "quad.ply");
        EXPECT_EQ(m.positions.size(), 4u) << (binary ? "binary" : "ascii");
        EXPECT_EQ(m.triangles.size(), 3u);
    }
}

TEST(MeshReader, PlyErrors) {
    MeshError e = plyError("plx\n");
    EXPECT_EQ(e.line(), 1);
    e = plyError("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n");
    EXPECT_NE(std::string(e.what()).find("end_header"), std::string::npos) << e.what();
    // A truncated binary file, and a header that promises far more than the file holds.
    std::string cut = binaryPly(false);
    cut.resize(cut.size() - 6);
    e = plyError(cut);
    EXPECT_NE(std::string(e.what()).find("face 1"), std::string::npos) << e.what();
    std::string huge = binaryPly(false);
    huge.replace(huge.find("vertex 4"), 8, "vertex 400000000");
    e = plyError(huge);
    EXPECT_NE(std::string(e.what()).find("more than the file holds"), std::string::npos)
        << e.what();
    e = plyError(header("ascii") + "0 0 0 1\n1 0 0 1\n1 1 0 1\n0 1 0 1\n3 0 1 9\n3 0 1 2\n");
    EXPECT_NE(std::string(e.what()).find("vertex 9 does not exist"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 16) << e.what();
    e = plyError(
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement face 0\n"
        "property list uchar int vertex_indices\nend_header\n1\n");
    EXPECT_NE(std::string(e.what()).find("x, y and z"), std::string::npos) << e.what();
}

TEST(MeshReader, FilesByExtension) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "qjulia_mesh";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "cube.OBJ") << kCubeObj;
    EXPECT_EQ(loadMesh((dir / "cube.OBJ").string()).triangles.size(), 12u);
    std::ofstream(dir / "quad.ply", std::ios::binary) << binaryPly(false);
    EXPECT_EQ(loadMesh((dir / "quad.ply").string()).triangles.size(), 3u);
    EXPECT_THROW(loadMesh((dir / "missing.obj").string()), MeshError);
    EXPECT_THROW(loadMesh((dir / "cube.stl").string()), MeshError);
}

}  // namespace
}  // namespace qjulia::scene
