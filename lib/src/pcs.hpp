// PCS generation (the paper's section 4.3): every pixel's fragment pairs of
// different objects close in depth, compacted on the GPU by a
// transform-feedback geometry shader so that only PCSs are read back.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "abuffer.hpp"
#include "gl.hpp"

namespace abcd::detail {

/// How the fragments of one cell pair up: the depth threshold, and for
/// self-collision the object's triangles (empty: two objects).
struct CellPairing {
    float eps = 0.0f;
    std::span<const glm::uvec3> self_triangles;
};

class PcsReducer {
public:
    PcsReducer();

    struct Report {
        std::uint64_t pcs = 0;   ///< PCSs written (duplicates included)
        int regrows = 0;         ///< times the feedback buffer was too small and the pass ran again
        int rounds = 0;          ///< instances drawn (see pcs_reduce.geom)
        int per_round = 0;       ///< PCSs one invocation may emit in the program used
    };

    /// Appends to `out` one (cell, triangle of object 0, triangle of object
    /// 1) per PCS of the A-buffer's last render, in GPU order (not
    /// de-duplicated), pairing each cell's fragments as `cells` (one per
    /// cell of the render) says; in a self-collision cell the PCSs are pairs
    /// (cell, lower, higher) of triangles that share no vertex index.
    /// `max_count` is the deepest pixel's fragment count from the render.
    Report reduce(const ABuffer& abuffer, std::uint32_t max_count, std::span<const CellPairing> cells,
                  std::vector<glm::uvec3>& out);

    /// The same for a render of one cell, without the cell index.
    Report reduce(const ABuffer& abuffer, std::uint32_t max_count, float eps, std::vector<glm::uvec2>& out,
                  std::span<const glm::uvec3> self_triangles = {});

private:
    // The same shader built for two output limits: a large limit costs every
    // invocation (llvmpipe: about 1.5x in the fast mode's shallow pixels),
    // a small one costs deep pixels extra rounds (conservative mode: 1.6x).
    // The deepest pixel picks the program.
    struct Variant {
        Program program;
        int per_round = 0;
    };
    Variant small_, large_;
    Buffer feedback_, indices_, pairings_;
    std::size_t index_capacity_ = 0;  ///< triangles the index buffer holds
    std::size_t pairing_capacity_ = 0;
    std::vector<glm::uvec3> one_cell_;
    std::size_t capacity_ = 0;  ///< PCSs the feedback buffer holds
    Query generated_, written_;
    Framebuffer framebuffer_;
    VertexArray empty_array_;
};


} // namespace abcd::detail
