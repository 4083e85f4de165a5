// src/scene/mesh_loader.cpp: the OBJ and PLY readers.
#include "src/scene/mesh_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "src/scene/polygon.h"
#include "src/util/files.h"

namespace qjulia::scene {

namespace {

constexpr std::size_t kMaxElements = std::size_t(1) << 30;

// A word of the file as a message shows it: bytes outside printable ASCII as \xHH, and no more
// than 40 of them, so that a binary file's garbage cannot drive the user's terminal.
std::string printable(std::string_view word) {
    std::string out;
    for (std::size_t i = 0; i < word.size() && i < 40; ++i) {
        const unsigned char c = static_cast<unsigned char>(word[i]);
        if (c >= 0x20 && c < 0x7f && c != '\\')
            out += char(c);
        else
            out += fmt::format("\\x{:02x}", c);
    }
    if (word.size() > 40) out += "...";
    return out;
}

std::vector<std::string_view> splitWords(std::string_view line) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        const std::size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > start) words.push_back(line.substr(start, i - start));
    }
    return words;
}

// The next line of `text` from `pos`, without its \n or \r\n.
bool nextLine(std::string_view text, std::size_t& pos, std::string_view& line) {
    if (pos >= text.size()) return false;
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end < text.size() ? end + 1 : text.size();  // a last line without \n ends the text
    return true;
}

template <typename T>
bool parseNumber(std::string_view word, T& value) {
    const auto [ptr, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    return error == std::errc() && ptr == word.data() + word.size();
}

void addPolygon(TriangleMesh& mesh, const std::vector<uint32_t>& polygon) {
    triangulatePolygon(mesh.positions, polygon, mesh.triangles);
}

// A normal as the mesh keeps it: unit, or zero where the file's has no length (the renderer
// then shades that triangle flat).
Vec3<float> unitOrZero(const Vec3<float>& n) {
    const double l = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
    if (!(l > 0) || !std::isfinite(l)) return {0, 0, 0};
    return {float(n.x / l), float(n.y / l), float(n.z / l)};
}

}  // namespace

// ---- OBJ -------------------------------------------------------------------------------------

namespace {

// A face corner's references, 0-based; -1 where the face gives no texture coordinate or normal.
struct ObjCorner {
    int64_t position = -1, uv = -1, normal = -1;
    bool operator==(const ObjCorner&) const = default;
};

struct ObjCornerHash {
    std::size_t operator()(const ObjCorner& c) const {
        // Unsigned: the products wrap, as a hash's should (a signed overflow is undefined).
        return std::size_t(uint64_t(c.position) * 0x9e3779b97f4a7c15ULL ^
                           uint64_t(c.uv) * 0x632be59bd9b4e019ULL ^ uint64_t(c.normal));
    }
};

// What a file gives before faces pick from it: OBJ indexes positions, texture coordinates and
// normals separately, per corner.
struct ObjData {
    std::vector<Vec3<float>> positions, normals;
    std::vector<std::array<float, 2>> uvs;
    std::vector<std::vector<ObjCorner>> faces;
    bool cornersHaveMore = false;  // some corner names a texture coordinate or a normal
};

// One number of a statement.
float objNumber(std::string_view word, const std::function<void(const std::string&)>& fail) {
    float v = 0;
    if (!parseNumber(word, v) || !std::isfinite(v))
        fail(fmt::format("'{}' is not a finite number", printable(word)));
    return v;
}

// `index` of a face corner (1-based, or negative from the end) into a list of `count`.
int64_t objReference(std::string_view word, std::string_view whole, std::size_t count,
                     const char* what, const std::function<void(const std::string&)>& fail) {
    long long index = 0;
    if (!parseNumber(word, index) || index == 0)
        fail(fmt::format("'{}' is not a {} reference (1-based)", printable(whole), what));
    const long long n = static_cast<long long>(count);
    const long long resolved = index > 0 ? index - 1 : n + index;
    if (resolved < 0 || resolved >= n)
        fail(fmt::format("{} {} is not defined: {} so far", what, index, n));
    return resolved;
}

// "v", "v/vt", "v//vn" or "v/vt/vn".
ObjCorner objCorner(std::string_view word, const ObjData& data,
                    const std::function<void(const std::string&)>& fail) {
    ObjCorner c;
    const std::size_t first = word.find('/');
    c.position = objReference(word.substr(0, first), word, data.positions.size(), "vertex", fail);
    if (first == std::string_view::npos) return c;
    const std::size_t second = word.find('/', first + 1);
    const std::string_view uv = word.substr(first + 1, second - first - 1);
    if (!uv.empty()) c.uv = objReference(uv, word, data.uvs.size(), "texture coordinate", fail);
    if (second != std::string_view::npos)
        c.normal = objReference(word.substr(second + 1), word, data.normals.size(), "normal", fail);
    return c;
}

// The faces as a mesh. Without texture coordinates and normals the file's vertices are the
// mesh's; with them, each distinct (position, uv, normal) triple becomes a vertex of its own,
// since the mesh interpolates one of each per vertex.
TriangleMesh objMesh(ObjData& data) {
    TriangleMesh mesh;
    std::vector<uint32_t> polygon;
    if (!data.cornersHaveMore) {
        mesh.positions = std::move(data.positions);
        for (const auto& face : data.faces) {
            polygon.clear();
            for (const ObjCorner& c : face) polygon.push_back(uint32_t(c.position));
            addPolygon(mesh, polygon);
        }
        return mesh;
    }
    bool anyNormal = false, anyUv = false;
    for (const auto& face : data.faces)
        for (const ObjCorner& c : face) anyNormal |= c.normal >= 0, anyUv |= c.uv >= 0;
    std::unordered_map<ObjCorner, uint32_t, ObjCornerHash> vertexOf;
    for (const auto& face : data.faces) {
        polygon.clear();
        for (const ObjCorner& c : face) {
            auto [at, added] = vertexOf.try_emplace(c, uint32_t(mesh.positions.size()));
            if (added) {
                mesh.positions.push_back(data.positions[std::size_t(c.position)]);
                if (anyNormal)
                    mesh.normals.push_back(c.normal >= 0 ? data.normals[std::size_t(c.normal)]
                                                         : Vec3<float>{0, 0, 0});
                if (anyUv)
                    mesh.uvs.push_back(c.uv >= 0 ? data.uvs[std::size_t(c.uv)]
                                                 : std::array<float, 2>{0, 0});
            }
            polygon.push_back(at->second);
        }
        addPolygon(mesh, polygon);
    }
    return mesh;
}

}  // namespace

TriangleMesh parseObj(std::string_view text, const std::string& name) {
    static const std::vector<std::string_view> ignored{"vp", "o", "g",      "s",
                                                       "l",  "p", "usemtl", "mtllib"};
    ObjData data;
    std::size_t pos = 0, corners = 0;
    std::string_view line;
    int lineNumber = 0;
    while (nextLine(text, pos, line)) {
        ++lineNumber;
        const std::vector<std::string_view> words = splitWords(line);
        if (words.empty() || words[0].front() == '#') continue;
        const std::function<void(const std::string&)> fail = [&](const std::string& message) {
            throw MeshError(name, lineNumber, message);
        };
        if (words[0] == "v" || words[0] == "vn") {
            const bool normal = words[0] == "vn";
            if (normal ? words.size() != 4 : (words.size() < 4 || words.size() > 5))
                fail(normal ? "a normal is 'vn x y z'"
                            : "a vertex is 'v x y z' (with an optional w)");
            const Vec3<float> p{objNumber(words[1], fail), objNumber(words[2], fail),
                                objNumber(words[3], fail)};
            std::vector<Vec3<float>>& list = normal ? data.normals : data.positions;
            if (list.size() >= kMaxElements)
                fail(normal ? "too many normals" : "too many vertices");
            list.push_back(normal ? unitOrZero(p) : p);
        } else if (words[0] == "vt") {
            if (words.size() < 2 || words.size() > 4)
                fail("a texture coordinate is 'vt u [v [w]]'");
            const float u = objNumber(words[1], fail);
            const float v = words.size() > 2 ? objNumber(words[2], fail) : 0;
            if (words.size() > 3) (void)objNumber(words[3], fail);
            if (data.uvs.size() >= kMaxElements) fail("too many texture coordinates");
            data.uvs.push_back({u, v});
        } else if (words[0] == "f") {
            if (words.size() < 4) fail("a face needs at least three vertices");
            corners += words.size() - 1;
            if (corners >= kMaxElements) fail("too many faces");
            std::vector<ObjCorner>& face = data.faces.emplace_back();
            for (std::size_t k = 1; k < words.size(); ++k) {
                face.push_back(objCorner(words[k], data, fail));
                data.cornersHaveMore |= face.back().uv >= 0 || face.back().normal >= 0;
            }
        } else if (std::find(ignored.begin(), ignored.end(), words[0]) == ignored.end()) {
            fail(fmt::format("unknown OBJ statement '{}'", printable(words[0])));
        }
    }
    TriangleMesh mesh = objMesh(data);
    if (mesh.triangles.empty()) throw MeshError(name, std::max(1, lineNumber), "no faces");
    return mesh;
}

// ---- PLY -------------------------------------------------------------------------------------

namespace {

enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

struct PlyProperty {
    std::string name;
    int size = 0;  // bytes of the value (binary)
    bool isFloat = false, isSigned = false;
    bool isList = false;
    int countSize = 0;  // bytes of a list's count
    bool countSigned = false;
};

struct PlyElement {
    std::string name;
    std::size_t count = 0;
    std::vector<PlyProperty> properties;
    int line = 0;  // of its header line
};

bool plyType(std::string_view word, int& size, bool& isFloat, bool& isSigned) {
    struct Type {
        std::string_view a, b;
        int size;
        bool isFloat, isSigned;
    };
    static const Type types[] = {
        {"char", "int8", 1, false, true},    {"uchar", "uint8", 1, false, false},
        {"short", "int16", 2, false, true},  {"ushort", "uint16", 2, false, false},
        {"int", "int32", 4, false, true},    {"uint", "uint32", 4, false, false},
        {"float", "float32", 4, true, true}, {"double", "float64", 8, true, true}};
    for (const Type& t : types)
        if (word == t.a || word == t.b) {
            size = t.size, isFloat = t.isFloat, isSigned = t.isSigned;
            return true;
        }
    return false;
}

// Reads the values of a PLY body, ASCII or binary, one at a time.
// Which item of which element a value belongs to, for messages. Spelt out only when one is
// needed: a string per item cost an allocation per vertex and face.
struct PlyItem {
    const std::string& element;
    std::size_t item;
    std::string text() const { return element + " " + std::to_string(item); }
};

class PlyReader {
  public:
    PlyReader(std::string_view body, PlyFormat format, const std::string& name, int firstLine)
        : body_(body), format_(format), name_(name), line_(firstLine) {}

    std::size_t remaining() const { return body_.size() - pos_; }
    bool ascii() const { return format_ == PlyFormat::Ascii; }

    // One value of the given type, as a double.
    double value(int size, bool isFloat, bool isSigned, const PlyItem& where) {
        if (ascii()) {
            const std::string_view word = nextWord(where);
            double v = 0;
            if (!parseNumber(word, v) || !std::isfinite(v))
                fail(fmt::format("{}: '{}' is not a finite number", where.text(), printable(word)));
            return v;
        }
        if (remaining() < std::size_t(size)) fail(where.text() + ": the file ends here");
        unsigned char bytes[8];
        std::memcpy(bytes, body_.data() + pos_, size);
        pos_ += size;
        const bool little = format_ == PlyFormat::BinaryLittle;
        if (little != (std::endian::native == std::endian::little))
            std::reverse(bytes, bytes + size);
        double v;
        switch (size) {
            case 1:
                v = isSigned ? double(int8_t(bytes[0])) : double(bytes[0]);
                break;
            case 2: {
                uint16_t u;
                std::memcpy(&u, bytes, 2);
                v = isSigned ? double(int16_t(u)) : double(u);
                break;
            }
            case 4: {
                uint32_t u;
                std::memcpy(&u, bytes, 4);
                if (isFloat) {
                    float f;
                    std::memcpy(&f, bytes, 4);
                    v = f;
                } else {
                    v = isSigned ? double(int32_t(u)) : double(u);
                }
                break;
            }
            default:
                std::memcpy(&v, bytes, 8);
                break;
        }
        if (!std::isfinite(v)) fail(where.text() + ": not a finite number");
        return v;
    }
    // ASCII elements end with their line.
    void endItem(const PlyItem& where) {
        if (!ascii()) return;
        if (!words_.empty() && wordIndex_ < words_.size())
            fail(where.text() + ": extra values on the line");
        words_.clear();
        wordIndex_ = 0;
    }
    [[noreturn]] void fail(const std::string& message) const {
        throw MeshError(name_, line_, message);
    }

  private:
    std::string_view nextWord(const PlyItem& where) {
        while (wordIndex_ >= words_.size()) {
            std::string_view line;
            if (!nextLine(body_, pos_, line)) fail(where.text() + ": the file ends here");
            ++line_;
            words_ = splitWords(line);
            wordIndex_ = 0;
            if (words_.empty()) continue;
        }
        return words_[wordIndex_++];
    }

    std::string_view body_;
    std::size_t pos_ = 0;
    PlyFormat format_;
    const std::string& name_;
    int line_;
    std::vector<std::string_view> words_;
    std::size_t wordIndex_ = 0;
};

// What a PLY header says: its format, its elements in order, and where the body starts.
struct PlyHeader {
    PlyFormat format = PlyFormat::Ascii;
    std::vector<PlyElement> elements;
    std::size_t bodyOffset = 0;
    int lines = 0;  // the header's lines, end_header included
};

// One header line's property: `property <type> <name>` or `property list <count> <value> <name>`.
PlyProperty plyProperty(const std::vector<std::string_view>& w,
                        const std::function<void(const std::string&)>& fail) {
    PlyProperty p;
    if (w.size() == 5 && w[1] == "list") {
        bool countFloat = false, valueFloat = false, valueSigned = false;
        int valueSize = 0;
        if (!plyType(w[2], p.countSize, countFloat, p.countSigned) || countFloat ||
            !plyType(w[3], valueSize, valueFloat, valueSigned))
            fail("unknown list types '" + printable(w[2]) + " " + printable(w[3]) + "'");
        p.isList = true;
        p.size = valueSize, p.isFloat = valueFloat, p.isSigned = valueSigned;
        p.name = std::string(w[4]);
    } else if (w.size() == 3) {
        if (!plyType(w[1], p.size, p.isFloat, p.isSigned))
            fail("unknown property type '" + printable(w[1]) + "'");
        p.name = std::string(w[2]);
    } else {
        fail("expected 'property <type> <name>' or 'property list <type> <type> <name>'");
    }
    return p;
}

PlyHeader readPlyHeader(std::string_view bytes, const std::string& name) {
    PlyHeader header;
    std::string_view line;
    bool sawFormat = false, ended = false;
    while (!ended && nextLine(bytes, header.bodyOffset, line)) {
        const int lineNumber = ++header.lines;
        const std::function<void(const std::string&)> fail = [&](const std::string& message) {
            throw MeshError(name, lineNumber, message);
        };
        const std::vector<std::string_view> w = splitWords(line);
        if (lineNumber == 1) {
            if (w.size() != 1 || w[0] != "ply") fail("not a PLY file: it must start with 'ply'");
            continue;
        }
        if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
        if (w[0] == "format") {
            if (w.size() != 3 || w[2] != "1.0") fail("expected 'format <kind> 1.0'");
            if (w[1] == "ascii")
                header.format = PlyFormat::Ascii;
            else if (w[1] == "binary_little_endian")
                header.format = PlyFormat::BinaryLittle;
            else if (w[1] == "binary_big_endian")
                header.format = PlyFormat::BinaryBig;
            else
                fail("unknown PLY format '" + printable(w[1]) + "'");
            sawFormat = true;
        } else if (w[0] == "element") {
            std::size_t count = 0;
            if (w.size() != 3 || !parseNumber(w[2], count))
                fail("expected 'element <name> <count>'");
            if (count > kMaxElements) fail("too many " + printable(w[1]) + " elements");
            header.elements.push_back({printable(w[1]), count, {}, lineNumber});
        } else if (w[0] == "property") {
            if (header.elements.empty()) fail("a property before any element");
            header.elements.back().properties.push_back(plyProperty(w, fail));
        } else if (w[0] == "end_header") {
            ended = true;
        } else {
            fail("unknown PLY header line '" + printable(w[0]) + "'");
        }
    }
    if (!ended) throw MeshError(name, std::max(1, header.lines), "the header has no end_header");
    if (!sawFormat) throw MeshError(name, header.lines, "the header has no format line");
    return header;
}

// Where a mesh's data are among the header's elements: the vertex and face elements, the
// vertices' x, y and z properties (and nx, ny, nz; u, v), the faces' index list.
struct PlyMeshLayout {
    const PlyElement* vertex = nullptr;
    const PlyElement* face = nullptr;
    int axis[3] = {-1, -1, -1};
    int normal[3] = {-1, -1, -1};
    int uv[2] = {-1, -1};
    int indices = -1;
    bool hasNormals() const { return normal[0] >= 0 && normal[1] >= 0 && normal[2] >= 0; }
    bool hasUvs() const { return uv[0] >= 0 && uv[1] >= 0; }
};

// The names tools give texture coordinates: Blender and MeshLab write s, t or u, v;
// texture_u, texture_v appear too.
int plyUvAxis(const std::string& name) {
    if (name == "u" || name == "s" || name == "texture_u" || name == "texture_s") return 0;
    if (name == "v" || name == "t" || name == "texture_v" || name == "texture_t") return 1;
    return -1;
}

PlyMeshLayout plyMeshLayout(const PlyHeader& header, const std::string& name) {
    PlyMeshLayout layout;
    for (const PlyElement& e : header.elements) {
        if (e.name == "vertex" && !layout.vertex) layout.vertex = &e;
        if (e.name == "face" && !layout.face) layout.face = &e;
    }
    if (!layout.vertex || !layout.face)
        throw MeshError(name, header.lines, "a mesh needs 'element vertex' and 'element face'");
    const std::vector<PlyProperty>& vertex = layout.vertex->properties;
    static const char *const axes[] = {"x", "y", "z"}, *const normals[] = {"nx", "ny", "nz"};
    for (std::size_t k = 0; k < vertex.size(); ++k) {
        if (vertex[k].isList) continue;
        for (int a = 0; a < 3; ++a) {
            if (vertex[k].name == axes[a]) layout.axis[a] = int(k);
            if (vertex[k].name == normals[a]) layout.normal[a] = int(k);
        }
        if (const int a = plyUvAxis(vertex[k].name); a >= 0) layout.uv[a] = int(k);
    }
    if (layout.axis[0] < 0 || layout.axis[1] < 0 || layout.axis[2] < 0)
        throw MeshError(name, layout.vertex->line, "vertices need x, y and z properties");
    const std::vector<PlyProperty>& face = layout.face->properties;
    for (std::size_t k = 0; k < face.size(); ++k)
        if (face[k].isList && !face[k].isFloat &&
            (face[k].name == "vertex_indices" || face[k].name == "vertex_index"))
            layout.indices = int(k);
    if (layout.indices < 0)
        throw MeshError(name, layout.face->line, "faces need an integer list 'vertex_indices'");
    return layout;
}

// The faces' corners, kept until every vertex is read: the header may put faces first, and
// cutting a polygon needs its corners' positions.
struct PlyPolygons {
    std::vector<uint32_t> corners, sizes;
};

// One list property of an item; a face's index list is kept in `polygons`.
void readPlyList(PlyReader& reader, const PlyProperty& prop, bool isIndexList,
                 std::size_t vertexCount, const PlyItem& where, PlyPolygons& polygons,
                 std::vector<uint32_t>& polygon) {
    const double n = reader.value(prop.countSize, false, prop.countSigned, where);
    if (n < 0 || n > 1e6 || n != std::floor(n))
        reader.fail(where.text() + ": a list of " + std::to_string(n) + " values");
    polygon.clear();
    for (std::size_t j = 0; j < std::size_t(n); ++j) {
        const double v = reader.value(prop.size, prop.isFloat, prop.isSigned, where);
        if (!isIndexList) continue;
        if (v < 0 || v >= double(vertexCount))
            // (As a double: an index like 2e77 does not fit any integer type.)
            reader.fail(fmt::format("{}: vertex {:.15g} does not exist ({} vertices)", where.text(),
                                    v, vertexCount));
        polygon.push_back(uint32_t(v));
    }
    if (!isIndexList) return;
    if (polygon.size() < 3) reader.fail(where.text() + ": a face needs three vertices");
    polygons.corners.insert(polygons.corners.end(), polygon.begin(), polygon.end());
    polygons.sizes.push_back(uint32_t(polygon.size()));
}

// Every item of one element; only vertices' positions, normals and texture coordinates, and
// faces' indices are kept.
void readPlyElement(PlyReader& reader, const PlyElement& element, const PlyMeshLayout& layout,
                    TriangleMesh& mesh, PlyPolygons& polygons) {
    // An element without properties holds nothing in the body, however many items it counts
    // (a corrupt count of millions once kept the reader looping over them).
    if (element.properties.empty()) return;
    // A corrupt count must not allocate: each item takes at least a byte per property.
    std::size_t minimum = 0;
    for (const PlyProperty& p : element.properties)
        minimum += reader.ascii() ? 2 : std::size_t(p.isList ? p.countSize : p.size);
    if (minimum > 0 && element.count > reader.remaining() / minimum)
        reader.fail("the header promises " + std::to_string(element.count) + " " + element.name +
                    " elements, more than the file holds");
    const bool isVertex = &element == layout.vertex, isFace = &element == layout.face;
    std::vector<uint32_t> polygon;
    for (std::size_t item = 0; item < element.count; ++item) {
        const PlyItem where{element.name, item};
        float p[3] = {0, 0, 0}, n[3] = {0, 0, 0};
        std::array<float, 2> uv{0, 0};
        for (std::size_t k = 0; k < element.properties.size(); ++k) {
            const PlyProperty& prop = element.properties[k];
            if (prop.isList) {
                readPlyList(reader, prop, isFace && int(k) == layout.indices, layout.vertex->count,
                            where, polygons, polygon);
                continue;
            }
            const double v = reader.value(prop.size, prop.isFloat, prop.isSigned, where);
            if (!isVertex) continue;
            for (int a = 0; a < 3; ++a) {
                if (int(k) == layout.axis[a]) p[a] = float(v);
                if (int(k) == layout.normal[a]) n[a] = float(v);
            }
            for (int a = 0; a < 2; ++a)
                if (int(k) == layout.uv[a]) uv[a] = float(v);
        }
        if (isVertex) {
            if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
                reader.fail(where.text() + ": the position does not fit a float");
            mesh.positions.push_back({p[0], p[1], p[2]});
            if (layout.hasNormals()) mesh.normals.push_back(unitOrZero({n[0], n[1], n[2]}));
            if (layout.hasUvs()) {
                if (!std::isfinite(uv[0]) || !std::isfinite(uv[1]))
                    reader.fail(where.text() + ": the texture coordinate does not fit a float");
                mesh.uvs.push_back(uv);
            }
        }
        reader.endItem(where);
    }
}

}  // namespace

TriangleMesh parsePly(std::string_view bytes, const std::string& name) {
    const PlyHeader header = readPlyHeader(bytes, name);
    const PlyMeshLayout layout = plyMeshLayout(header, name);
    // Every element in header order: the body is read through, whatever it holds besides.
    PlyReader reader(bytes.substr(header.bodyOffset), header.format, name, header.lines);
    TriangleMesh mesh;
    PlyPolygons polygons;
    for (const PlyElement& element : header.elements)
        readPlyElement(reader, element, layout, mesh, polygons);
    std::vector<uint32_t> polygon;
    for (std::size_t face = 0, at = 0; face < polygons.sizes.size(); at += polygons.sizes[face++]) {
        const auto first = polygons.corners.begin() + std::ptrdiff_t(at);
        polygon.assign(first, first + polygons.sizes[face]);
        addPolygon(mesh, polygon);
    }
    if (mesh.triangles.empty()) throw MeshError(name, layout.face->line, "no faces");
    return mesh;
}

// ---- Files -----------------------------------------------------------------------------------

TriangleMesh loadMesh(const std::string& path) {
    std::string extension = std::filesystem::path(path).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (extension != ".obj" && extension != ".ply")
        throw MeshError(path, 1, "unknown mesh format '" + extension + "'; use .obj or .ply");
    if (const std::string why = util::whyNotARegularFile(path); !why.empty())
        throw MeshError(path, 1, why);
    std::ifstream in(path, std::ios::binary);
    std::stringstream data;
    data << in.rdbuf();
    if (!in && !in.eof()) throw MeshError(path, 1, "cannot be read");
    const std::string bytes = data.str();
    return extension == ".obj" ? parseObj(bytes, path) : parsePly(bytes, path);
}

}  // namespace qjulia::scene
