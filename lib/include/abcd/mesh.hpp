// abcd: triangle meshes (positions + indices), owned or viewed, and their checks.
#pragma once
#include "abcd/export.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace abcd {

/// The accepted range of world coordinates: every vertex, after its pose,
/// lies within +-kMaxCoordinate on each axis, or the query is refused
/// (abcd::Error naming the object and the vertex). Within it every step is
/// finite: the narrow phase's products of coordinate differences stay far
/// inside doubles, and the GPU works in pixels of each ROI, whatever its size
/// (docs/robustness.md).
inline constexpr double kMaxCoordinate = 1e18;

/// A triangle mesh the caller owns: the detector reads it, never keeps it.
/// Triangle i is `triangles[i]`; pairs in results name triangles by this index.
struct MeshView {
    std::span<const glm::vec3> positions;
    std::span<const glm::uvec3> triangles;
};

/// How caller memory stores coordinates and indices (MeshArrays).
enum class CoordinateType { Float32, Float64 };
enum class IndexType { UInt16, UInt32 };

/// Vertex positions in caller memory, in any common layout: vertex i's x, y
/// and z are three consecutive values of `type` starting `i * stride` bytes
/// after `data`. A stride of 0 means packed (three values a vertex); an
/// interleaved vertex buffer gives the vertex's size and a pointer to its
/// position field. Read in place (unaligned access is fine), never kept past
/// the call that takes it, except by World::add_view.
struct PositionArray {
    const void* data = nullptr;
    std::size_t count = 0;   ///< vertices
    std::size_t stride = 0;  ///< bytes from one vertex to the next; 0: packed
    CoordinateType type = CoordinateType::Float32;

    PositionArray() = default;
    PositionArray(const float* xyz, std::size_t n, std::size_t bytes = 0)
        : data(xyz), count(n), stride(bytes), type(CoordinateType::Float32)
    {}
    PositionArray(const double* xyz, std::size_t n, std::size_t bytes = 0)
        : data(xyz), count(n), stride(bytes), type(CoordinateType::Float64)
    {}
    PositionArray(std::span<const glm::vec3> packed)
        : data(packed.data()), count(packed.size()), stride(sizeof(glm::vec3)), type(CoordinateType::Float32)
    {}
    PositionArray(std::span<const glm::dvec3> packed)
        : data(packed.data()), count(packed.size()), stride(sizeof(glm::dvec3)), type(CoordinateType::Float64)
    {}

    std::size_t size() const { return count; }
    /// Bytes from one vertex to the next (stride, or the packed size).
    std::size_t step() const { return stride != 0 ? stride : 3 * (type == CoordinateType::Float32 ? 4 : 8); }
    /// Vertex i, in doubles. No bounds check: i < count.
    glm::dvec3 operator[](std::size_t i) const;
};

/// Triangles in caller memory: triangle i's three vertex indices are
/// consecutive values of `type` starting `i * stride` bytes after `data`
/// (0: packed, three indices a triangle).
struct TriangleArray {
    const void* data = nullptr;
    std::size_t count = 0;   ///< triangles
    std::size_t stride = 0;  ///< bytes from one triangle to the next; 0: packed
    IndexType type = IndexType::UInt32;

    TriangleArray() = default;
    TriangleArray(const std::uint32_t* indices, std::size_t n, std::size_t bytes = 0)
        : data(indices), count(n), stride(bytes), type(IndexType::UInt32)
    {}
    TriangleArray(const std::uint16_t* indices, std::size_t n, std::size_t bytes = 0)
        : data(indices), count(n), stride(bytes), type(IndexType::UInt16)
    {}
    TriangleArray(std::span<const glm::uvec3> packed)
        : data(packed.data()), count(packed.size()), stride(sizeof(glm::uvec3)), type(IndexType::UInt32)
    {}

    std::size_t size() const { return count; }
    std::size_t step() const { return stride != 0 ? stride : 3 * (type == IndexType::UInt16 ? 2 : 4); }
    /// Triangle i. No bounds check: i < count.
    glm::uvec3 operator[](std::size_t i) const;
    /// The triangles as packed 32-bit indices when that is how they are
    /// stored (read in place, no copy), else an empty span.
    std::span<const glm::uvec3> packed() const;
};

// Inline: every query reads each vertex through this (the posing loop).
inline glm::dvec3 PositionArray::operator[](std::size_t i) const
{
    const char* at = static_cast<const char*>(data) + i * step();
    if (type == CoordinateType::Float32) {
        float xyz[3];
        std::memcpy(xyz, at, sizeof xyz);  // memcpy: a stride need not keep floats aligned
        return {xyz[0], xyz[1], xyz[2]};
    }
    double xyz[3];
    std::memcpy(xyz, at, sizeof xyz);
    return {xyz[0], xyz[1], xyz[2]};
}

inline glm::uvec3 TriangleArray::operator[](std::size_t i) const
{
    const char* at = static_cast<const char*>(data) + i * step();
    if (type == IndexType::UInt16) {
        std::uint16_t abc[3];
        std::memcpy(abc, at, sizeof abc);
        return {abc[0], abc[1], abc[2]};
    }
    std::uint32_t abc[3];
    std::memcpy(abc, at, sizeof abc);
    return {abc[0], abc[1], abc[2]};
}

/// A triangle mesh that owns its arrays (what `load_mesh` returns).
struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::uvec3> triangles;

    MeshView view() const { return {positions, triangles}; }
    operator MeshView() const { return view(); }
};

/// A triangle mesh in caller memory, of any layout that PositionArray and
/// TriangleArray describe. A query reads it in place: its one copy is the
/// posed positions in doubles that every query computes; indices other than
/// packed 32-bit ones are also converted once a query (Stats::bytes_copied).
struct MeshArrays {
    PositionArray positions;
    TriangleArray triangles;

    MeshArrays() = default;
    MeshArrays(PositionArray p, TriangleArray t) : positions(p), triangles(t) {}
    MeshArrays(MeshView view) : positions(view.positions), triangles(view.triangles) {}
    MeshArrays(const Mesh& mesh) : MeshArrays(mesh.view()) {}
};

/// Checks what the pipeline relies on and throws abcd::Error naming `name`
/// and the first offending element otherwise: at least one triangle, every
/// index below positions.size(), every position finite, and at least one
/// triangle of non-zero area. Degenerate triangles among good ones are kept
/// (they keep their index and collide only as the segment or point they
/// are; their normal in Result::normals is zero).
ABCD_API void validate(const MeshArrays& mesh, std::string_view name);

/// validate(), and that the mesh bounds a volume: closed (every edge,
/// between two vertex indices, in exactly two triangles), consistently
/// oriented (those two use it in opposite directions) and oriented outward
/// (a positive signed volume). Throws abcd::InputError naming `name`, how
/// many boundary, non-manifold or inconsistently oriented edges there are
/// and one of each with its triangles. Triangles with a repeated index are
/// left out (they bound nothing); weld a mesh (load_mesh does) so that
/// neighbours share indices. A closed mesh may intersect itself: it then
/// bounds what its winding number counts.
ABCD_API void validate_closed(const MeshArrays& mesh, std::string_view name);

}  // namespace abcd
