// Either A-buffer behind one interface, so that the unit tests of surface
// buffering and PCS reduction run unchanged on both.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "abcd/options.hpp"
#include "inspect.hpp"
#include "pipeline/abuffer.hpp"
#include "pipeline/fragment_lists.hpp"

namespace abcd::test {

class AnyABuffer {
public:
    explicit AnyABuffer(ABufferKind kind) : kind_(kind) {}

    ABufferKind kind() const { return kind_; }
    const char* name() const { return kind_ == ABufferKind::Lists ? "fragment lists" : "stencil routing"; }

    /// `max_passes` bounds stencil routing, `max_fragments` the lists.
    detail::SurfaceReport render(std::span<const detail::Cell> cells, int width, int height,
                                 std::span<const detail::SurfaceVertex> vertices, bool slope_aware, int max_passes,
                                 bool conservative = false,
                                 std::uint64_t max_fragments = std::numeric_limits<std::uint32_t>::max())
    {
        return kind_ == ABufferKind::Lists
                   ? lists_.render(cells, width, height, vertices, slope_aware, conservative, max_fragments, false)
                   : stencil_.render(cells, width, height, vertices, slope_aware, max_passes, conservative);
    }
    detail::SurfaceReport render(const detail::View& view, std::span<const detail::SurfaceVertex> vertices,
                                 bool slope_aware, int max_passes, bool conservative = false)
    {
        const detail::Cell cell{0, 0, view};
        return render({&cell, 1}, view.width, view.height, vertices, slope_aware, max_passes, conservative);
    }
    std::vector<std::vector<detail::Fragment>> read_fragments() const
    {
        return kind_ == ABufferKind::Lists ? detail::Inspect::fragments(lists_) : detail::Inspect::fragments(stencil_);
    }
    std::vector<std::uint32_t> read_counts() const
    {
        return kind_ == ABufferKind::Lists ? lists_.read_counts() : stencil_.read_counts();
    }
    detail::FragmentSource bind_for_reading() const
    {
        return kind_ == ABufferKind::Lists ? lists_.bind_for_reading() : stencil_.bind_for_reading();
    }

private:
    ABufferKind kind_;
    detail::ABuffer stencil_;
    detail::FragmentLists lists_;
};

}  // namespace abcd::test
