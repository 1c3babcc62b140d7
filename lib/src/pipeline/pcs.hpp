// PCS generation (the paper's section 4.3): every pixel's fragment pairs of
// different objects close in depth, compacted on the GPU so that only PCSs
// are read back: by the paper's transform-feedback geometry shader, or by a
// compute shader appending to a buffer. Both read either A-buffer.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "abcd/options.hpp"
#include "gl/gl.hpp"
#include "gl/gpu_layout.hpp"
#include "gl/growable.hpp"
#include "pipeline/abuffer.hpp"

namespace abcd::detail {

/// How the fragments of one cell pair up: the depth threshold, and for
/// self-collision the object's triangles (empty: two objects).
struct CellPairing {
    float eps = 0.0f;
    std::span<const glm::uvec3> self_triangles;
};

class PcsReducer {
public:
    static constexpr std::size_t kUnbounded = std::size_t(1) << 31;  ///< the counters' own limit

    PcsReducer();

    struct Report {
        std::uint64_t pcs = 0;  ///< PCSs written (duplicates included)
        /// PCSs lost to the output bound: transform feedback, exactly those
        /// generated past it; compute, the invocations that stopped at it
        /// (each lost one PCS or more). 0: every PCS came back.
        std::uint64_t dropped = 0;
        int regrows = 0;          ///< times the output buffer was too small and the reduction ran again
        int rounds = 0;           ///< geometry shader: instances drawn (see pcs_reduce.geom); compute: 1
        int per_round = 0;        ///< geometry shader: PCSs one invocation may emit
        bool by_compute = false;  ///< run by the compute shader (asked for, or lists too deep for the other)
    };

    /// Appends to `out` one (cell, triangle of object 0, triangle of object
    /// 1) per PCS of `abuffer`'s last render, in GPU order (not de-duplicated), pairing
    /// each cell's fragments as `cells` (one per cell of the render) says; in
    /// a self-collision cell the PCSs are (cell, lower, higher) of triangles
    /// that share no vertex index. `max_depth_complexity` is the deepest pixel's
    /// fragment count from the render. The transform-feedback reduction
    /// takes pixels up to 256 fragments deep (stencil routing's hold 252 at
    /// most); deeper lists are reduced by the compute shader
    /// (Report::by_compute). The output buffer grows (growable.hpp) to at
    /// most `most_pcs` PCSs; past that the rest is dropped and counted
    /// (Report::dropped).
    Report reduce(const ABuffer& abuffer, std::uint32_t max_depth_complexity, std::span<const CellPairing> cells,
                  Reduction reduction, std::vector<glm::uvec3>& out, std::size_t most_pcs = kUnbounded);

private:
    Report reduce_by_feedback(const ABuffer& abuffer, std::uint64_t most, std::vector<glm::uvec3>& out,
                              std::size_t most_pcs);
    Report reduce_by_compute(const ABuffer& abuffer, std::uint32_t max_depth_complexity, std::vector<glm::uvec3>& out,
                             std::size_t most_pcs);

    ProgramCache programs_;
    int most_per_round_ = 0;  ///< geometry-shader output limit, in PCSs
    GrowableBuffer feedback_{"abcd PCS feedback", sizeof(glm::uvec3), 0, 0};
    /// The compute output: its count and cut (2 uints), then the PCSs.
    GrowableBuffer appended_{"abcd PCS output", sizeof(glm::uvec3), 2 * sizeof(std::uint32_t)};
    GrowableBuffer indices_{"abcd self-collision indices", sizeof(glm::uvec3)};
    GrowableBuffer pairings_{"abcd cell pairings", sizeof(gpu::Pairing)};
    GlQuery generated_, written_;
    Framebuffer framebuffer_;
    VertexArray empty_array_;
};

}  // namespace abcd::detail
