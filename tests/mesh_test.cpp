// tests/mesh_test.cpp: the OBJ and PLY readers: faces, index forms, binary layouts, and errors
// that name the file and the line.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "src/scene/mesh_loader.h"

namespace qjulia::scene {
namespace {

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
    EXPECT_EQ(m.positions.size(), 8u);
    EXPECT_EQ(m.triangles.size(), 12u);
    // f -8 -4 -1 -5 is 1 5 8 4 in absolute terms, fanned from the first.
    EXPECT_EQ(m.triangles[8], (std::array<uint32_t, 3>{0, 4, 7}));
    EXPECT_EQ(m.triangles[9], (std::array<uint32_t, 3>{0, 7, 3}));
    for (const auto& t : m.triangles)
        for (uint32_t i : t) EXPECT_LT(i, m.positions.size());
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
        EXPECT_EQ(m.triangles[1], (std::array<uint32_t, 3>{0, 2, 3}));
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
