// The tests' look inside the A-buffers and the reduction: what a test
// checks against its CPU oracle, read back from GPU storage (each call
// stalls the pipeline). Inspect is the friend the stages name; the rest
// are conveniences over their real interfaces. Defined in inspect.cpp,
// linked into abcd-tests only.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/abuffer.hpp"
#include "pipeline/fragment_lists.hpp"
#include "pipeline/pcs.hpp"
#include "pipeline/stencil_routing.hpp"

namespace abcd::detail {

struct Inspect {
    /// Every pixel's captured fragments, row-major over the whole A-buffer:
    /// stencil routing's in arrival order, the lists' in their sorted runs.
    static std::vector<std::vector<Fragment>> fragments(const ABuffer& abuffer);
    /// The routing stencil of every pixel's samples after the last pass,
    /// row-major, K values a pixel.
    static std::vector<std::uint8_t> stencil(const StencilRouting& abuffer);
    /// The records the lists have room for.
    static std::uint64_t record_capacity(const FragmentLists& lists);

private:
    static std::vector<std::vector<Fragment>> routed(const StencilRouting& abuffer);
    static std::vector<std::vector<Fragment>> listed(const FragmentLists& lists);
};

}  // namespace abcd::detail

namespace abcd::test {

/// One view alone, in a cell at the A-buffer's corner, in at most
/// `max_passes` passes (stencil routing) and no memory bound.
detail::SurfaceReport render(detail::ABuffer& abuffer, const detail::View& view,
                             std::span<const detail::SurfaceVertex> vertices, bool slope_aware, int max_passes,
                             bool conservative = false);

/// The reduction of a render of one cell, without the cell index.
detail::PcsReducer::Report reduce(detail::PcsReducer& reducer, const detail::ABuffer& abuffer,
                                  std::uint32_t max_depth_complexity, float eps, Reduction reduction,
                                  std::vector<glm::uvec2>& out, std::span<const glm::uvec3> self_triangles = {});

}  // namespace abcd::test
