// Surface buffering into fragment lists, the second A-buffer beside stencil
// routing: one pass counts every pixel's fragments and records each with its
// pixel and its rank there (small triangles rasterised in the setup's
// compute shader, the others drawn), a prefix sum (list_offsets.comp) turns
// the counts into where each pixel's run begins, a compute pass
// (list_bucket.comp) files each record at its rank in its pixel's run, and
// another (list_sort.comp) puts each run in depth order, the order the PCS
// reduction sweeps. Every fragment is captured in one pass, whatever the
// depth complexity, where stencil routing needs one pass per K fragments of
// the deepest pixel. Both decide and shape fragments with the same code
// (surface_pixel.glsl), so they hold the same fragments in every pixel:
// stencil routing in arrival order, the lists in depth order.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "gl/gl.hpp"
#include "gl/gpu_layout.hpp"
#include "gl/growable.hpp"
#include "pipeline/abuffer.hpp"
#include "pipeline/surface_raster.hpp"

namespace abcd::detail {

class FragmentLists final : public ABuffer {
public:
    FragmentLists();

    ABufferKind kind() const override { return ABufferKind::Lists; }

    /// At most the fragments that bounds.memory holds are kept: with
    /// bounds.stop_if_short the render ends after the recording pass when
    /// they do not all fit (report.fragments_captured 0); otherwise a second
    /// pass keeps the first ones in the runs' order (row-major pixels) and
    /// every pixel that lost some is counted in overflowed_pixels. A render
    /// that outgrows the record buffers draws again into larger ones.
    SurfaceReport render(std::span<const Cell> cells, int width, int height, std::span<const SurfaceVertex> vertices,
                         bool slope_aware, bool conservative, const RenderBounds& bounds) override;

    std::uint64_t least_bytes(int width, int height, std::size_t triangles, std::size_t cells) const override
    {
        return memory_bytes(width, height, 0, false, triangles, cells);
    }
    /// The cost model was fitted on the lists.
    bool prices_sides() const override { return true; }

    FragmentSource source() const override;
    std::string read_defines() const override { return "#define ABUFFER_LISTS 1\n"; }
    void bind_for_reading(GLuint program) const override;
    void dispatch_reduction(GLuint program, std::uint32_t max_depth_complexity) const override;
    std::vector<std::uint32_t> read_counts() const override;

    /// The memory arithmetic: bytes of every buffer a width x height render
    /// of `fragments` fragments and `triangles` prepared triangles in `cells`
    /// cells holds. Per pixel, a count and a head (8 bytes), per row of
    /// pixels its prefix sum; per fragment gpu::kListFragmentBytes, and 16
    /// more where the runs are `deep` (longer than gpu::kListSortChunk,
    /// sorted in chunks); per triangle, its setup.
    std::uint64_t memory_bytes(int width, int height, std::uint64_t fragments, bool deep, std::size_t triangles,
                               std::size_t cells) const;

private:
    friend struct Inspect;  // the tests' reading of the runs (tests/inspect.hpp)
    std::uint64_t record_bytes(std::uint64_t fragments, bool deep) const;
    std::uint64_t fixed_bytes(int width, int height, std::size_t triangles, std::size_t cells) const;
    std::uint64_t fragments_within(double room, bool deep) const;
    void reserve(std::uint64_t fragments, std::uint64_t most);
    void reserve_pixels();
    void draw(SurfaceTarget target, bool slope_aware, GLuint capacity, SurfaceReport& report);
    void clear_counts();
    void record(std::size_t cells, bool slope_aware, std::uint64_t most, SurfaceReport& report);
    void file_records(bool short_of_memory, bool slope_aware, SurfaceReport& report);
    void sort_runs(std::uint64_t slots, std::uint32_t deepest);
    void count_lost(std::span<const Cell> cells, SurfaceReport& report) const;
    void bind_buffers() const;  ///< every buffer of the lists, at layout.glsl's binding points

    SurfaceRaster raster_;
    Program offsets_program_, bucket_program_, sort_program_, blocked_sort_program_, chunked_sort_program_;
    Framebuffer framebuffer_;
    GrowableBuffer counts_{"abcd fragment list counts", sizeof(std::uint32_t), 0, 0};
    GrowableBuffer heads_{"abcd fragment list heads", sizeof(std::uint32_t), 0, 0};
    GrowableBuffer rows_{"abcd fragment list rows", sizeof(std::uint32_t), 0, 0};
    GrowableBuffer recorded_{"abcd fragments recorded", sizeof(std::uint32_t), 0, 0};
    /// Per record: the fragment and (pixel, rank), the latter after sorting
    /// the sweep range of each sorted slot; per slot of the runs in arrival
    /// order: sort key, record and pixel; the sorted runs. One capacity for
    /// all, gpu::kListFragmentBytes a fragment.
    GrowableBuffer fragments_{"abcd fragment list records", gpu::kFragmentBytes, 0, 0};
    GrowableBuffer pixels_of_{"abcd fragment list record pixels", 2 * sizeof(std::uint32_t), 0, 0};
    GrowableBuffer run_keys_{"abcd fragment list run keys", 2 * sizeof(std::uint32_t), 0, 0};
    GrowableBuffer run_sources_{"abcd fragment list run records", sizeof(std::uint32_t), 0, 0};
    GrowableBuffer run_pixels_{"abcd fragment list run pixels", sizeof(std::uint32_t), 0, 0};
    GrowableBuffer sorted_{"abcd fragment list sorted runs", gpu::kFragmentBytes, 0, 0};
    /// Per slot, deep runs only: its ranks (a uvec4).
    GrowableBuffer ranks_{"abcd fragment list ranks", 4 * sizeof(std::uint32_t), 0, 0};
    int width_ = 0, height_ = 0;
    int framebuffer_width_ = 0, framebuffer_height_ = 0;
    std::uint64_t kept_ = 0;  ///< slots the last render's runs may fill: the records' capacity, or fewer for deep runs
    std::uint64_t held_ = 0;  ///< fragments the last render's runs hold
};

}  // namespace abcd::detail
