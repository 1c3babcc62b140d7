// abcd: loading triangle meshes with assimp (see mesh.hpp and docs/meshes.md).
//
// The contract is file order: for a file of triangles only, triangle i is the
// i-th face of the file, several meshes are concatenated in the order of
// scene->mMeshes and a polygon becomes consecutive triangles in its place.
// Hence only aiProcess_Triangulate is applied, and only to meshes that hold
// polygons; everything that reorders, drops or merges (SortByPType,
// FindDegenerates, FindInvalidData, OptimizeMeshes, PreTransformVertices,
// JoinIdenticalVertices) is left out, and vertices are welded here by exact
// position instead.
#include "abcd/mesh.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <string>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "abcd/error.hpp"
#include "abcd/mesh_file.hpp"
#include "exact/zero_area.hpp"
#include "io/mesh_text.hpp"
#include "message.hpp"

namespace abcd {
namespace {

namespace fs = std::filesystem;

// --- welding by exact position ---------------------------------------------

struct PositionKey {
    std::array<std::uint32_t, 3> bits;
    bool operator==(const PositionKey&) const = default;
};

PositionKey key_of(const glm::vec3& p)
{
    PositionKey k{};
    for (int i = 0; i < 3; ++i) {
        std::uint32_t b = 0;
        std::memcpy(&b, &p[i], sizeof b);
        if (b == 0x80000000u) b = 0;  // -0 and +0 are the same position
        k.bits[std::size_t(i)] = b;
    }
    return k;
}

struct PositionHash {
    std::size_t operator()(const PositionKey& k) const noexcept
    {
        std::uint64_t h = 0x9E3779B97F4A7C15ull;
        for (std::uint32_t b : k.bits) {
            h ^= b;
            h *= 0xBF58476D1CE4E5B9ull;
            h ^= h >> 31;
        }
        return std::size_t(h);
    }
};

// --- the OFF pre-check -------------------------------------------------------
//
// assimp 5.2's OFF reader trusts the vertex and face counts of the header: it
// reads them as 32-bit numbers (wrapping around) and allocates and
// zero-fills the arrays before reading a single vertex. For
// models/invalid/OutOfMemory.off (353535235358 vertices) that is 1.3e9
// vertices: 16 GB and over a minute on a machine with enough memory, the OOM
// killer on one without. So a file that looks like OFF must declare no more
// elements than its size can hold (every vertex and face takes a line of at
// least two bytes) before assimp sees it. The reader also skips faces with 0
// or more than 9 corners without failing; the declared face count lets
// load_mesh notice that.

struct OffHeader {
    bool keyword = false;                   ///< the file starts with an [ST][C][N][4][n]OFF keyword
    std::optional<std::uint64_t> vertices;  ///< declared counts, saturated
    std::optional<std::uint64_t> faces;
};

bool is_off_keyword(std::string_view t)
{
    if (t.starts_with("ST")) t.remove_prefix(2);
    for (char c : {'C', 'N', '4', 'n'}) {
        if (!t.empty() && t.front() == c) t.remove_prefix(1);
    }
    return t == "OFF";
}

std::optional<std::uint64_t> parse_count(std::string_view t)
{
    if (t.empty()) return std::nullopt;
    std::uint64_t v = 0;
    for (char c : t) {
        if (c < '0' || c > '9') return std::nullopt;
        const auto digit = std::uint64_t(c - '0');
        if (v > (std::numeric_limits<std::uint64_t>::max() - digit) / 10) {
            v = std::numeric_limits<std::uint64_t>::max();
        } else {
            v = v * 10 + digit;
        }
    }
    return v;
}

// Reads the OFF header tokens from the start of the file (comment lines
// starting with '#' skipped, as assimp does).
OffHeader read_off_header(const fs::path& path)
{
    OffHeader h;
    std::ifstream in(path, std::ios::binary);
    std::string head(4096, '\0');
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));

    std::size_t pos = 0;
    auto next_token = [&]() -> std::string_view {
        for (;;) {
            while (pos < head.size() && std::isspace(static_cast<unsigned char>(head[pos]))) ++pos;
            if (pos < head.size() && head[pos] == '#') {
                while (pos < head.size() && head[pos] != '\n') ++pos;
                continue;
            }
            break;
        }
        const std::size_t start = pos;
        while (pos < head.size() && !std::isspace(static_cast<unsigned char>(head[pos])) && head[pos] != '#') ++pos;
        return std::string_view(head).substr(start, pos - start);
    };

    std::string_view t = next_token();
    if (is_off_keyword(t)) {
        h.keyword = true;
        if (t.find('n') != std::string_view::npos) next_token();  // the dimension
        t = next_token();
    }
    h.vertices = parse_count(t);
    h.faces = parse_count(next_token());
    return h;
}

// assimp 5.2's text cursor as its OFF reader moves it (ParsingUtils.h) over
// a NUL-terminated buffer: off_face_count_survives must stop where it stops.
struct AssimpCursor {
    const char* p;
    const char* end;

    static bool line_end(char c) { return c == '\r' || c == '\n' || c == '\0' || c == '\f'; }

    void skip_spaces_and_line_ends()
    {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') ++p;
    }

    void next_token()  // skips blanks, line ends and # comment lines
    {
        skip_spaces_and_line_ends();
        while (p < end && (*p == '#' || *p == '\n' || *p == '\r')) {
            while (*p != '\r' && *p != '\n' && *p != '\0') ++p;
            skip_spaces_and_line_ends();
        }
    }

    // GetNextLine: a copy of 4096 characters at most, the rest is the next line.
    bool next_line(std::string_view& out)
    {
        if (*p == '\0') return false;
        const char* start = p;
        for (std::size_t n = 0; !line_end(*p) && n < 4096; ++n) ++p;
        out = std::string_view(start, std::size_t(p - start));
        while (line_end(*p) && *p != '\0') ++p;
        return true;
    }
};

// strtoul10: 32-bit, wrapping, as assimp reads the counts.
std::uint32_t strtoul10(const char*& q, const char* stop)
{
    std::uint32_t v = 0;
    for (; q < stop && *q >= '0' && *q <= '9'; ++q) v = v * 10u + std::uint32_t(*q - '0');
    return v;
}

struct OffCounts {
    std::uint32_t vertices = 0;
    std::uint32_t faces = 0;
};

// The header as assimp's OFF reader takes it, leaving the cursor on the
// first vertex line.
OffCounts skip_off_header(AssimpCursor& c)
{
    const char*& p = c.p;
    const char* const end = c.end;
    c.next_token();
    if (p < end - 2 && p[0] == 'S' && p[1] == 'T') p += 2;
    if (p < end - 1 && p[0] == 'C') ++p;
    if (p < end - 1 && p[0] == 'N') ++p;
    if (p < end - 1 && p[0] == '4') ++p;
    bool dimension = false;
    if (p < end - 1 && p[0] == 'n') dimension = true, ++p;
    if (p < end - 3 && p[0] == 'O' && p[1] == 'F' && p[2] == 'F') p += 3;
    c.next_token();
    if (dimension) {
        strtoul10(p, end);
        c.next_token();
    }
    c.next_token();
    OffCounts counts;
    counts.vertices = strtoul10(p, end);
    c.next_token();
    counts.faces = strtoul10(p, end);
    c.next_token();
    strtoul10(p, end);  // the edge count
    c.next_token();
    return counts;
}

// The face count assimp 5.2's OFF reader ends with. It skips a face line with
// 0 or more than 9 corners by decrementing aiMesh::mNumFaces without counting
// the line towards the header's count, so more such lines than the header
// has faces wrap mNumFaces around to ~2^32, and assimp's own scene
// preprocessing, still inside ReadFile, reads far past the face array (found
// by tests/fuzz: "1 2 3\n0 0 0\n0\n0\n24\n" crashes). This follows the
// reader's tokens and lines exactly (OFFLoader.cpp and ParsingUtils.h) to
// count those lines; nothing else of the file is read. Returns false where
// the count would wrap.
bool off_face_count_survives(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.push_back('\0');  // as assimp's TextFileToBuffer
    AssimpCursor c{text.data(), text.data() + text.size()};
    const OffCounts counts = skip_off_header(c);

    std::string_view line;
    for (std::uint32_t v = 0; v < counts.vertices && c.next_line(line); ++v) {}
    std::uint64_t skipped = 0;
    for (std::uint32_t f = 0; f < counts.faces && c.next_line(line);) {
        const char* q = line.data();
        const char* const stop = q + line.size();
        while (q < stop && (*q == ' ' || *q == '\t')) ++q;
        const std::uint32_t corners = strtoul10(q, stop);
        if (corners == 0 || corners > 9) {
            if (++skipped > counts.faces) return false;
        } else {
            ++f;
        }
    }
    return true;
}

// --- the PLY pre-check -------------------------------------------------------
//
// assimp 5.2's PLY reader loops for ever, allocating as it goes, on a header
// that never ends: it skips lines it does not know until a line starts with
// end_header, and past the end of the file it keeps "reading" empty lines
// (found by tests/fuzz: "ply\nformat ascii 1.0\n" alone). So a PLY file must
// have such a line before assimp sees it. A good file has it within its
// header, so this reads little more than the header.

bool starts_with_ply(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    char magic[3] = {};
    in.read(magic, sizeof magic);
    return in.gcount() == 3 && std::memcmp(magic, "ply", 3) == 0;
}

bool has_ply_end_header(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    constexpr std::string_view token = "end_header";
    for (std::string line; std::getline(in, line);) {
        const std::size_t start = line.find_first_not_of(" \t");
        if (start == std::string::npos || line.compare(start, token.size(), token) != 0) continue;
        const std::size_t after = start + token.size();
        if (after == line.size() || std::isspace(static_cast<unsigned char>(line[after]))) return true;
    }
    return false;
}

std::string read_text(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string lowercase_extension(const fs::path& path)
{
    std::string ext = path.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

// --- scene traversal ---------------------------------------------------------

struct Transform {
    bool identity = true;
    std::array<double, 12> m{};  // rows a, b, c of the aiMatrix4x4 (affine part)
};

bool is_identity(const aiMatrix4x4& m)
{
    return m.a1 == 1 && m.a2 == 0 && m.a3 == 0 && m.a4 == 0 && m.b1 == 0 && m.b2 == 1 && m.b3 == 0 && m.b4 == 0 &&
           m.c1 == 0 && m.c2 == 0 && m.c3 == 1 && m.c4 == 0 && m.d1 == 0 && m.d2 == 0 && m.d3 == 0 && m.d4 == 1;
}

// The global transform of the first node (depth first, parents before
// children, children in order) that references each mesh; identity for a
// mesh no node references.
std::vector<Transform> mesh_transforms(const aiScene& scene)
{
    std::vector<Transform> out(scene.mNumMeshes);
    std::vector<bool> seen(scene.mNumMeshes, false);
    if (!scene.mRootNode) return out;

    struct Item {
        const aiNode* node;
        aiMatrix4x4 parent;
    };
    std::vector<Item> stack{{scene.mRootNode, aiMatrix4x4()}};
    std::unordered_set<const aiNode*> visited;  // a malformed graph with a cycle must not hang
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        if (!visited.insert(item.node).second) continue;
        const aiMatrix4x4 global = item.parent * item.node->mTransformation;
        for (unsigned i = 0; i < item.node->mNumMeshes; ++i) {
            const unsigned m = item.node->mMeshes[i];
            if (m >= scene.mNumMeshes || seen[m]) continue;
            seen[m] = true;
            Transform& t = out[m];
            t.identity = is_identity(global);
            t.m = {global.a1, global.a2, global.a3, global.a4, global.b1, global.b2,
                   global.b3, global.b4, global.c1, global.c2, global.c3, global.c4};
        }
        for (unsigned i = item.node->mNumChildren; i-- > 0;) {
            if (item.node->mChildren[i]) stack.push_back({item.node->mChildren[i], global});
        }
    }
    return out;
}

glm::vec3 apply(const Transform& t, const aiVector3D& v)
{
    if (t.identity) return {v.x, v.y, v.z};
    const double x = v.x, y = v.y, z = v.z;
    const auto& m = t.m;
    return {float(m[0] * x + m[1] * y + m[2] * z + m[3]), float(m[4] * x + m[5] * y + m[6] * z + m[7]),
            float(m[8] * x + m[9] * y + m[10] * z + m[11])};
}

// The faces of one mesh as the file gave them, before triangulation.
struct FaceList {
    std::vector<std::uint32_t> offsets{0};  // face f: indices[offsets[f], offsets[f + 1])
    std::vector<std::uint32_t> indices;
};

FaceList copy_faces(const aiMesh& mesh)
{
    FaceList list;
    list.offsets.reserve(std::size_t(mesh.mNumFaces) + 1);
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        list.indices.insert(list.indices.end(), face.mIndices, face.mIndices + face.mNumIndices);
        list.offsets.push_back(std::uint32_t(list.indices.size()));
    }
    return list;
}

// Gives every face corner a vertex of its own: face f's corners become
// vertices offsets[f] .. offsets[f + 1] - 1, at the positions they had. Only
// the positions are kept (the other per-vertex arrays would no longer match
// and are not used); `faces` keeps the file's indices.
void unshare_corners(aiMesh& mesh, const FaceList& faces)
{
    auto* positions = new aiVector3D[faces.indices.size()];
    for (std::size_t c = 0; c < faces.indices.size(); ++c) positions[c] = mesh.mVertices[faces.indices[c]];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        aiFace& face = mesh.mFaces[f];
        for (unsigned i = 0; i < face.mNumIndices; ++i) face.mIndices[i] = faces.offsets[f] + i;
    }
    delete[] mesh.mVertices;
    mesh.mVertices = positions;
    mesh.mNumVertices = unsigned(faces.indices.size());
    delete[] mesh.mNormals;
    delete[] mesh.mTangents;
    delete[] mesh.mBitangents;
    mesh.mNormals = mesh.mTangents = mesh.mBitangents = nullptr;
    for (auto& colors : mesh.mColors) {
        delete[] colors;
        colors = nullptr;
    }
    for (auto& uvs : mesh.mTextureCoords) {
        delete[] uvs;
        uvs = nullptr;
    }
}

unsigned primitive_types(const aiMesh& mesh)
{
    unsigned types = 0;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const unsigned n = mesh.mFaces[f].mNumIndices;
        types |= n == 1   ? aiPrimitiveType_POINT
                 : n == 2 ? aiPrimitiveType_LINE
                 : n == 3 ? aiPrimitiveType_TRIANGLE
                          : aiPrimitiveType_POLYGON;
    }
    return types;
}

// --- the steps of load_mesh --------------------------------------------------

// Every refusal names the file the same way.
struct Fail {
    const std::string& where;
    InputError operator()(const std::string& why) const
    {
        return InputError("cannot load mesh '" + where + "': " + why);
    }
};

// A missing file, a directory or an empty file gets its own message rather
// than whatever assimp makes of it. Returns the file's size.
std::uintmax_t checked_size(const fs::path& path, const Fail& fail)
{
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    // status() fails with the reason (a directory on the way that cannot be
    // searched), or succeeds with "not found".
    if (ec && ec != std::errc::no_such_file_or_directory) throw fail(ec.message());
    if (ec || !fs::exists(status)) throw fail("no such file");
    if (fs::is_directory(status)) throw fail("it is a directory");
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) throw fail("cannot read the file size: " + ec.message());
    if (size == 0) throw fail("the file is empty");
    return size;
}

// See "the OFF pre-check" above: the header's counts, before assimp
// allocates for them.
void check_off_counts(const OffHeader& off, std::uintmax_t size, const Fail& fail)
{
    const std::uint64_t lines = std::max(off.vertices.value_or(0), off.faces.value_or(0));
    const std::uint64_t limit = std::min<std::uint64_t>(std::uint64_t(size / 2 + 1), UINT32_MAX);
    if (lines > limit || off.vertices.value_or(0) + off.faces.value_or(0) > limit) {
        throw fail("the OFF header declares " + std::to_string(off.vertices.value_or(0)) + " vertices and " +
                   std::to_string(off.faces.value_or(0)) + " faces, more than a file of " + std::to_string(size) +
                   " bytes can hold");
    }
}

// Two of assimp's defaults would change the meshes a file gives.
void configure(Assimp::Importer& importer)
{
    // Files without meshes (a skeleton, an animation) must not turn into a
    // mesh of bone sticks.
    importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
    // The file's axes: no rotation of Z-up Collada files to Y-up. (Its unit
    // is still applied: assimp 5.2 has no switch for that.)
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
}

// The files that would make assimp's OFF reader crash or its PLY reader loop
// for ever, refused before it sees them (see the pre-checks above); assimp
// reads a file of another extension as PLY when it starts with "ply" and no
// reader claims the extension.
void check_reader_hazards(const fs::path& path, const std::string& ext, bool off_reader, bool unknown_extension,
                          const Fail& fail)
{
    if (off_reader && !off_face_count_survives(path)) {
        throw fail("the OFF file has more faces with 0 or more than 9 corners than its header has faces "
                   "(assimp would skip them and crash)");
    }
    if ((ext == ".ply" || (unknown_extension && starts_with_ply(path))) && !has_ply_end_header(path)) {
        throw fail("the PLY header has no end_header line (truncated or malformed file)");
    }
}

// assimp fails by a null scene or by an exception of its own (bad_alloc
// included): either becomes an error that names the file.
template <class Call>
const aiScene* run_assimp(Assimp::Importer& importer, const Fail& fail, Call&& call)
{
    try {
        const aiScene* scene = call();
        if (!scene) throw fail(importer.GetErrorString());
        return scene;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw fail(e.what());
    }
}

// What assimp's OBJ, PLY and OFF readers misread without an error (see
// mesh_text.hpp); another look at the text, which they read once already.
void check_text(const fs::path& path, const std::string& ext, bool off_reader, bool unknown_extension, const Fail& fail)
{
    if (ext == ".obj" || ext == ".ply" || off_reader || unknown_extension) {
        const std::string text = read_text(path);
        std::optional<std::string> problem;
        if (ext == ".obj") problem = detail::obj_problem(text);
        if (ext == ".ply" || (unknown_extension && text.starts_with("ply"))) problem = detail::ply_problem(text);
        if (off_reader) problem = detail::off_problem(text);
        if (problem) throw fail(*problem);
    }
}

// A scene assimp did not validate (no aiProcess_ValidateDataStructure: it
// also rejects things that do not matter here): check what is used below
// before anything dereferences it. Returns the vertices of all meshes, for
// the message of a file without triangles.
std::uint64_t check_scene(const aiScene& scene, const Fail& fail)
{
    std::uint64_t file_vertices = 0;
    if (scene.mNumMeshes > 0 && !scene.mMeshes) throw fail("malformed scene (no mesh array)");
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
        const aiMesh* mesh = scene.mMeshes[m];
        if (!mesh) throw fail("malformed scene (mesh " + std::to_string(m) + " is missing)");
        file_vertices += mesh->mNumVertices;
        if (mesh->mNumFaces > 0 && !mesh->mFaces) throw fail("malformed mesh " + std::to_string(m) + " (no faces)");
        if (mesh->mNumVertices > 0 && !mesh->mVertices) {
            throw fail("malformed mesh " + std::to_string(m) + " (no vertex positions)");
        }
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
            const aiFace& face = mesh->mFaces[f];
            if (face.mNumIndices == 0 || !face.mIndices) {
                throw fail("face " + std::to_string(f) + " of mesh " + std::to_string(m) +
                           " has no corners (truncated or malformed file)");
            }
            for (unsigned k = 0; k < face.mNumIndices; ++k) {
                if (face.mIndices[k] >= mesh->mNumVertices) {
                    throw fail("face " + std::to_string(f) + " of mesh " + std::to_string(m) + " has index " +
                               std::to_string(face.mIndices[k]) + " but the mesh has " +
                               std::to_string(mesh->mNumVertices) + " vertices");
                }
            }
        }
    }
    return file_vertices;
}

// assimp 5.2's OFF reader skips faces with 0 or more than 9 corners
// without an error; the header says how many there should be.
void check_off_face_count(const aiScene& scene, const OffHeader& off, bool off_reader, const Fail& fail)
{
    if (off_reader && off.keyword && off.faces && scene.mNumMeshes == 1 && scene.mMeshes[0]->mNumFaces != *off.faces) {
        throw fail("the OFF header declares " + std::to_string(*off.faces) + " faces but assimp read " +
                   std::to_string(scene.mMeshes[0]->mNumFaces) + " (it skips faces with 0 or more than 9 corners)");
    }
}

// Triangulate only meshes with polygons. TriangulateProcess trusts
// aiMesh::mPrimitiveTypes, so the types are set from the faces. Before it
// runs, a mesh with polygons is unshared: every face corner gets a vertex
// of its own (the OBJ reader does the same), so that each triangle it
// makes names the face it came from by its corners. Its output is then
// matched to the file's faces exactly, even where its ear cutting fails
// and it silently keeps fewer than k - 2 triangles of a k-gon. (It also
// rotates the corners of some triangles for its "NGON encoding"; the
// file's triangles are taken from the copies kept here instead.) Returns
// those copies, nullopt for each mesh without polygons.
std::vector<std::optional<FaceList>> unshare_polygons(const aiScene& scene, const Fail& fail)
{
    std::vector<std::optional<FaceList>> original(scene.mNumMeshes);
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
        aiMesh* mesh = scene.mMeshes[m];
        mesh->mPrimitiveTypes = primitive_types(*mesh);
        if (mesh->mPrimitiveTypes & aiPrimitiveType_POLYGON) {
            std::uint64_t corners = 0;
            for (unsigned f = 0; f < mesh->mNumFaces; ++f) corners += mesh->mFaces[f].mNumIndices;
            if (corners >= UINT32_MAX) throw fail("mesh " + std::to_string(m) + " has too many face corners");
            original[m] = copy_faces(*mesh);
            unshare_corners(*mesh, *original[m]);
        }
    }
    return original;
}

// Builds the output mesh, welding vertices by exact position across all the
// file's meshes (in place of assimp's JoinIdenticalVertices, see the top of
// this file); a position is numbered at its first use.
class Welder {
public:
    Welder(Mesh& out, const Fail& fail) : out_(out), fail_(fail) {}

    void start(const aiMesh& mesh, const Transform& transform)
    {
        mesh_ = &mesh;
        transform_ = &transform;
        remap_.assign(mesh.mNumVertices, unset);
    }

    void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c)
    {
        // One statement each: new positions are numbered in corner order.
        const std::uint32_t va = vertex(a);
        const std::uint32_t vb = vertex(b);
        const std::uint32_t vc = vertex(c);
        out_.triangles.emplace_back(va, vb, vc);
    }

private:
    static constexpr std::uint32_t unset = std::numeric_limits<std::uint32_t>::max();

    std::uint32_t vertex(std::uint32_t v)
    {
        if (remap_[v] != unset) return remap_[v];
        const glm::vec3 p = apply(*transform_, mesh_->mVertices[v]);
        const auto [it, inserted] = welded_.try_emplace(key_of(p), std::uint32_t(out_.positions.size()));
        if (inserted) {
            if (out_.positions.size() == unset) throw fail_("more than 2^32 - 1 distinct vertices");
            out_.positions.push_back(p);
        }
        return remap_[v] = it->second;
    }

    Mesh& out_;
    const Fail& fail_;
    std::unordered_map<PositionKey, std::uint32_t, PositionHash> welded_;
    std::vector<std::uint32_t> remap_;  // mesh vertex -> welded vertex, for the current mesh
    const aiMesh* mesh_ = nullptr;
    const Transform* transform_ = nullptr;
};

// A mesh untouched by assimp's post-processing: the file's faces.
void add_file_faces(const aiMesh& mesh, Welder& weld, LoadReport& r)
{
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices == 3) {
            weld.triangle(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
        } else {
            ++r.points_and_lines;
        }
    }
}

// One face of the file, from the `run` faces of assimp's output that came
// from it (starting at `t`); false where they do not fit it.
bool add_triangulated_face(const aiFace* t, std::size_t run, std::uint32_t first, std::uint32_t k, Welder& weld,
                           LoadReport& r)
{
    if (k <= 3) {
        if (run != 1 || t[0].mNumIndices != k) return false;
        if (k == 3) {
            weld.triangle(first, first + 1, first + 2);  // the file's corner order
        } else {
            ++r.points_and_lines;
        }
        return true;
    }
    ++r.polygons_split;
    if (run > k - 2) return false;
    if (run == k - 2) {
        for (std::size_t i = 0; i < run; ++i) {
            if (t[i].mNumIndices != 3) return false;
            weld.triangle(t[i].mIndices[0], t[i].mIndices[1], t[i].mIndices[2]);
        }
    } else {
        for (std::uint32_t i = 1; i + 1 < k; ++i) {
            weld.triangle(first, first + i, first + i + 1);
        }
    }
    return true;
}

// Every face of assimp's output names its face of the file by its
// first corner (see unshare_corners): a point, line or triangle is
// one face, a k-gon a run of k - 2 triangles in its place (fewer where
// assimp's ear cutting failed: such a polygon is fanned from its first
// corner here instead, so that it keeps all its area).
void add_triangulated_faces(const aiMesh& mesh, const FaceList& faces, unsigned m, Welder& weld, LoadReport& r,
                            const Fail& fail)
{
    const std::size_t nfaces = faces.offsets.size() - 1;
    const auto mismatch = [&]() {
        return fail("assimp's triangulation of mesh " + std::to_string(m) + " does not match the file's faces");
    };
    const auto owner = [&](const aiFace& t) -> std::size_t {
        const auto it = std::upper_bound(faces.offsets.begin(), faces.offsets.end(), t.mIndices[0]);
        return std::size_t(it - faces.offsets.begin()) - 1;
    };

    std::size_t g = 0;  // next face of assimp's output
    for (std::size_t f = 0; f < nfaces; ++f) {
        const std::uint32_t first = faces.offsets[f];
        const std::uint32_t k = faces.offsets[f + 1] - first;
        std::size_t run = 0;
        while (g + run < mesh.mNumFaces && owner(mesh.mFaces[g + run]) == f) {
            const aiFace& t = mesh.mFaces[g + run];
            for (unsigned i = 0; i < t.mNumIndices; ++i) {
                if (t.mIndices[i] < first || t.mIndices[i] >= first + k) throw mismatch();
            }
            ++run;
        }
        if (!add_triangulated_face(mesh.mFaces + g, run, first, k, weld, r)) throw mismatch();
        g += run;
    }
    if (g != mesh.mNumFaces) throw mismatch();
}

// All meshes' triangles in file order, in the frame of the scene's root.
Mesh gather(const aiScene& scene, const std::vector<std::optional<FaceList>>& original, LoadReport& r, const Fail& fail)
{
    const std::vector<Transform> transforms = mesh_transforms(scene);
    Mesh out;
    Welder weld(out, fail);
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
        const aiMesh& mesh = *scene.mMeshes[m];
        weld.start(mesh, transforms[m]);
        if (original[m]) {
            add_triangulated_faces(mesh, *original[m], m, weld, r, fail);
        } else {
            add_file_faces(mesh, weld, r);
        }
    }
    return out;
}

// What validate() would refuse with a message that means less to the reader
// of the file: no triangles at all, or a coordinate that is not finite.
void check_triangles(const Mesh& out, const LoadReport& r, std::uint64_t file_vertices, const Fail& fail)
{
    if (out.triangles.empty()) {
        throw fail("the file holds no triangles (" + std::to_string(r.meshes) + " meshes, " +
                   std::to_string(file_vertices) + " vertices, " + std::to_string(r.points_and_lines) +
                   " point and line primitives)");
    }
    // Name a bad coordinate by its triangle, which follows the file's faces
    // (positions are numbered by first use, which means little to a reader).
    for (std::size_t t = 0; t < out.triangles.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
            const glm::vec3& p = out.positions[out.triangles[t][k]];
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
                const bool nan = std::isnan(p.x) || std::isnan(p.y) || std::isnan(p.z);
                throw fail("triangle " + std::to_string(t) + " has a corner with " + (nan ? "a NaN" : "an infinite") +
                           " coordinate (" + detail::float_text(p.x) + ", " + detail::float_text(p.y) + ", " +
                           detail::float_text(p.z) + ")");
            }
        }
    }
}

// For the report: zero-area triangles are kept, with their index, and counted.
std::size_t count_degenerate(const Mesh& mesh)
{
    std::size_t n = 0;
    for (const glm::uvec3& t : mesh.triangles) {
        if (detail::zero_area(mesh.positions[t.x], mesh.positions[t.y], mesh.positions[t.z])) ++n;
    }
    return n;
}

}  // namespace

Mesh load_mesh(const fs::path& path, LoadReport* report)
{
    const std::string where = path.string();
    const Fail fail{where};
    const std::uintmax_t size = checked_size(path, fail);

    const std::string ext = lowercase_extension(path);
    const OffHeader off = read_off_header(path);
    if (ext == ".off" || off.keyword) check_off_counts(off, size, fail);

    Assimp::Importer importer;
    configure(importer);
    const bool unknown_extension = !importer.IsExtensionSupported(ext);
    const bool off_reader = ext == ".off" || (off.keyword && unknown_extension);
    check_reader_hazards(path, ext, off_reader, unknown_extension, fail);
    const aiScene* scene = run_assimp(importer, fail, [&] { return importer.ReadFile(where, 0); });
    check_text(path, ext, off_reader, unknown_extension, fail);

    LoadReport r;
    r.meshes = scene->mNumMeshes;
    const std::uint64_t file_vertices = check_scene(*scene, fail);
    check_off_face_count(*scene, off, off_reader, fail);

    const std::vector<std::optional<FaceList>> original = unshare_polygons(*scene, fail);
    if (std::ranges::any_of(original, [](const auto& faces) { return faces.has_value(); })) {
        scene = run_assimp(importer, fail, [&] { return importer.ApplyPostProcessing(aiProcess_Triangulate); });
    }

    Mesh out = gather(*scene, original, r, fail);
    check_triangles(out, r, file_vertices, fail);
    r.degenerate_triangles = count_degenerate(out);
    validate(out, where);  // what is left: every triangle degenerate
    if (report) *report = r;
    return out;
}

}  // namespace abcd
