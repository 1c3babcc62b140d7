#include "pipeline/fragment_lists.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

#include "abcd/error.hpp"
#include "gl/gl_state.hpp"

namespace abcd::detail {

namespace {

// Records the first render makes room for: what a query of this many
// triangles usually needs (the bunny pair: 5 to 14 fragments a triangle),
// so that few first renders draw twice; but never more than the triangles'
// pixel boxes hold, which is less where they are smaller than a pixel (a
// 100K-triangle pair's volume, three views: 0.67M, not 1.9M records, which
// llvmpipe zero-fills).
constexpr std::uint64_t kFragmentsPerTriangle = 16;

// A pass over `items` items, `per_invocation` an invocation, 64 invocations
// a workgroup, the workgroups in rows of at most 65535 (GL's least bound on
// a dispatch's width), `layers` deep.
void dispatch_in_rows(std::uint64_t items, std::uint64_t per_invocation, GLuint layers = 1)
{
    const std::uint64_t groups = std::max<std::uint64_t>((items + 64 * per_invocation - 1) / (64 * per_invocation), 1);
    const std::uint64_t columns = std::min<std::uint64_t>(groups, 65535);
    glDispatchCompute(static_cast<GLuint>(columns), static_cast<GLuint>((groups + columns - 1) / columns), layers);
}

}  // namespace

FragmentLists::FragmentLists()
{
    offsets_program_ = link_program("abcd fragment list offsets", {"list_offsets.comp"});
    bucket_program_ = link_program("abcd fragment list buckets", {"list_bucket.comp"});
    sort_program_ =
        link_program("abcd fragment list sort", {"list_sort.comp"}, "#define CHUNKED 0\n#define BLOCKED 0\n");
    blocked_sort_program_ = link_program("abcd fragment list sort (long runs)", {"list_sort.comp"},
                                         "#define CHUNKED 0\n#define BLOCKED 1\n");
    chunked_sort_program_ = link_program("abcd fragment list sort (deep runs)", {"list_sort.comp"},
                                         "#define CHUNKED 1\n#define BLOCKED 0\n");
    // No attachment: the passes write storage buffers only; render() sizes it.
    framebuffer_ = make_framebuffer("abcd fragment lists");
    recorded_.reserve(1);
    assert(record_bytes(1024, false) == 1024 * gpu::kListFragmentBytes);
    check_errors("fragment lists set-up");
}

std::uint64_t FragmentLists::record_bytes(std::uint64_t fragments, bool deep) const
{
    std::uint64_t bytes = deep ? ranks_.bytes_for(fragments) : 0;
    for (const GrowableBuffer* buffer : {&fragments_, &pixels_of_, &run_keys_, &run_sources_, &run_pixels_, &sorted_})
        bytes += buffer->bytes_for(fragments);
    return bytes;
}

std::uint64_t FragmentLists::fixed_bytes(int width, int height, std::size_t triangles, std::size_t cells) const
{
    const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    return counts_.bytes_for(pixels) + heads_.bytes_for(pixels) + rows_.bytes_for(std::size_t(height) + 1) +
           recorded_.bytes_for(1) + raster_.memory_bytes(triangles, cells);
}

std::uint64_t FragmentLists::memory_bytes(int width, int height, std::uint64_t fragments, bool deep,
                                          std::size_t triangles, std::size_t cells) const
{
    return fixed_bytes(width, height, triangles, cells) + record_bytes(fragments, deep);
}

// The most fragments whose records fit in `room` bytes, within the GPU's
// 32-bit list index.
std::uint64_t FragmentLists::fragments_within(double room, bool deep) const
{
    const double per = double(gpu::kListFragmentBytes + (deep ? ranks_.bytes_for(1) : 0));
    const double most = std::floor(std::clamp(room, 0.0, 1e300) / per);
    auto fragments = static_cast<std::uint64_t>(std::min(most, double(std::numeric_limits<std::uint32_t>::max())));
    // Each buffer takes at least 16 bytes: a few fragments may fit fewer.
    while (fragments > 0 && double(record_bytes(fragments, deep)) > room) --fragments;
    return fragments;
}

void FragmentLists::reserve(std::uint64_t fragments, std::uint64_t most)
{
    for (GrowableBuffer* buffer : {&fragments_, &pixels_of_, &run_keys_, &run_sources_, &run_pixels_, &sorted_})
        buffer->reserve(fragments, most);
}

SurfaceReport FragmentLists::render(std::span<const Cell> cells, int width, int height,
                                    std::span<const SurfaceVertex> vertices, bool slope_aware, bool conservative,
                                    const RenderBounds& bounds)
{
    set_stage_defaults();
    raster_.prepare(cells, width, height, vertices, conservative, true);
    width_ = width;
    height_ = height;
    reserve_pixels();
    // The records take what the bound leaves past the per-pixel and the
    // triangles' storage.
    const double room = bounds.memory - double(fixed_bytes(width, height, raster_.triangles(), cells.size()));
    const std::uint64_t most = fragments_within(room, false);
    const std::uint64_t likely = std::min(kFragmentsPerTriangle * raster_.triangles(), raster_.box_pixels());
    reserve(std::min(most, std::max<std::uint64_t>(likely, 1024)), most);

    SurfaceReport report;
    record(cells.size(), slope_aware, most, report);
    report.needed_passes = report.passes;
    // Runs too deep to sort in one step take 16 more bytes a slot (ranks_).
    const bool deep = report.max_depth_complexity > gpu::kListSortChunk;
    kept_ = fragments_.capacity();
    if (deep) kept_ = std::min(kept_, fragments_within(room, true));
    report.short_of_memory = report.fragments > kept_;
    if (report.short_of_memory && bounds.stop_if_short) {
        check_errors("fragment list recording pass");
        return report;
    }
    file_records(report.short_of_memory, slope_aware, report);
    check_errors("fragment list passes");
    held_ = std::min<std::uint64_t>(report.fragments, kept_);

    report.fragments_captured = report.fragments;
    for (auto& cell : report.cells) cell.fragments_captured = cell.fragments;
    if (report.short_of_memory) count_lost(cells, report);
    return report;
}

// Per-pixel storage and the attachment-less framebuffer for this size.
void FragmentLists::reserve_pixels()
{
    const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
    counts_.reserve(pixels);
    heads_.reserve(pixels);
    rows_.reserve(static_cast<std::size_t>(height_) + 1);
    // Exactly the A-buffer's size: llvmpipe bins and clears per tile of the
    // framebuffer, scissor or not.
    if (width_ != framebuffer_width_ || height_ != framebuffer_height_) {
        glNamedFramebufferParameteri(framebuffer_.id(), GL_FRAMEBUFFER_DEFAULT_WIDTH, width_);
        glNamedFramebufferParameteri(framebuffer_.id(), GL_FRAMEBUFFER_DEFAULT_HEIGHT, height_);
        check_framebuffer(framebuffer_.id(), "abcd fragment lists");
        framebuffer_width_ = width_;
        framebuffer_height_ = height_;
    }
}

void FragmentLists::draw(SurfaceTarget target, bool slope_aware, GLuint capacity, SurfaceReport& report)
{
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer_.id());
    raster_.list_pass(target, slope_aware, capacity);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    ++report.passes;
}

void FragmentLists::clear_counts()
{
    const GLuint zero = 0;
    const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
    glClearNamedBufferSubData(counts_.id(), GL_R32UI, 0, static_cast<GLsizeiptr>(pixels * sizeof(std::uint32_t)),
                              GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
}

// The recording pass: every fragment counted in its pixel and recorded in
// arrival order; then each cell's totals and the prefix sum of the counts.
// Drawn again only when the records did not fit and more memory may be had.
void FragmentLists::record(std::size_t cells, bool slope_aware, std::uint64_t most, SurfaceReport& report)
{
    const GLuint zero = 0;
    for (;;) {
        clear_counts();
        glClearNamedBufferSubData(recorded_.id(), GL_R32UI, 0, sizeof(std::uint32_t), GL_RED_INTEGER, GL_UNSIGNED_INT,
                                  &zero);
        bind_buffers();
        draw(SurfaceTarget::ListRecord, slope_aware, static_cast<GLuint>(fragments_.capacity()), report);

        const GLuint offsets = offsets_program_.id();
        glProgramUniform1i(offsets, uniform(offsets, "u_width"), width_);
        glProgramUniform1i(offsets, uniform(offsets, "u_height"), height_);
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        glUseProgram(offsets);
        for (const int step : {1, 2, 3}) {
            if (step > 1) glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
            glProgramUniform1i(offsets, uniform(offsets, "u_step"), step);
            glDispatchCompute(step == 2 ? 1 : static_cast<GLuint>((height_ + 7) / 8), 1, 1);
        }

        const std::vector<gpu::Totals> totals = raster_.total_cells(read_defines(), [&](GLuint program) {
            glProgramUniform1i(program, uniform(program, "u_width"), width_);
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListCounts, counts_.id());
        });
        report.cells.assign(cells, {});
        report.max_depth_complexity = 0;
        report.fragments = 0;
        for (std::size_t c = 0; c < cells; ++c) {
            report.cells[c].max_depth_complexity = totals[c].max_depth_complexity;
            report.cells[c].fragments = totals[c].fragments;
            report.max_depth_complexity = std::max(report.max_depth_complexity, totals[c].max_depth_complexity);
            report.fragments += totals[c].fragments;
        }
        if (report.fragments <= fragments_.capacity() || fragments_.capacity() >= most) break;
        reserve(report.fragments, most);
    }
}

// Every record into its pixel's run; or, when the records hold only some
// fragments, a second pass straight into the runs. Then each run in depth
// order.
void FragmentLists::file_records(bool short_of_memory, bool slope_aware, SurfaceReport& report)
{
    bind_buffers();
    if (!short_of_memory) {
        const GLuint bucket = bucket_program_.id();
        glProgramUniform1ui(bucket, uniform(bucket, "u_records"), static_cast<GLuint>(report.fragments));
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        glUseProgram(bucket);
        glDispatchCompute(static_cast<GLuint>(std::clamp<std::uint64_t>((report.fragments + 63) / 64, 1, 4096)), 1, 1);
    } else {
        // The records hold an arbitrary subset (the GPU's arrival order):
        // count and draw again, straight into the runs, so that the kept
        // runs are the first ones, the same on every run.
        clear_counts();
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        draw(SurfaceTarget::ListScatter, slope_aware, static_cast<GLuint>(kept_), report);
        report.needed_passes = report.passes + 1;
    }
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    sort_runs(std::min<std::uint64_t>(report.fragments, kept_), report.max_depth_complexity);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
}

// list_sort.comp over `slots` slots: one step where every run fits its loop
// budget, else a count a chunk at a time and a step that files.
void FragmentLists::sort_runs(std::uint64_t slots, std::uint32_t deepest)
{
    if (slots == 0) return;
    const bool chunked = deepest > gpu::kListSortChunk;
    const GLuint program = chunked ? chunked_sort_program_.id() : sort_program_.id();
    glProgramUniform1ui(program, uniform(program, "u_slots"), static_cast<GLuint>(slots));
    glUseProgram(program);
    if (!chunked) {
        glProgramUniform1ui(program, uniform(program, "u_long"),
                            deepest < gpu::kListSortLong ? ~0u : gpu::kListSortLong);
        // Only a deep render holds ranks (memory_bytes counts them then).
        ranks_.release();
        dispatch_in_rows(slots, 1);
        // The long runs, kListSortSlots slots an invocation, where there are.
        if (deepest < gpu::kListSortLong) return;
        const GLuint blocked = blocked_sort_program_.id();
        glProgramUniform1ui(blocked, uniform(blocked, "u_slots"), static_cast<GLuint>(slots));
        glUseProgram(blocked);
        dispatch_in_rows(slots, gpu::kListSortSlots);
        return;
    }
    ranks_.reserve(slots, kept_);
    const GLuint zero = 0;
    glClearNamedBufferSubData(ranks_.id(), GL_R32UI, 0, static_cast<GLsizeiptr>(slots * 4 * sizeof(std::uint32_t)),
                              GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListRanks, ranks_.id());
    glProgramUniform1i(program, uniform(program, "u_step"), 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    dispatch_in_rows(slots, 1, (deepest + gpu::kListSortChunk - 1) / gpu::kListSortChunk);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glProgramUniform1i(program, uniform(program, "u_step"), 2);
    dispatch_in_rows(slots, 1);
}

// Rare path (a memory bound was reached): what was lost, per cell, walking
// the pixels in the runs' order (row-major).
void FragmentLists::count_lost(std::span<const Cell> cells, SurfaceReport& report) const
{
    const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
    const auto counts = read_counts();
    std::vector<int> owner(pixels, -1);
    for (std::size_t c = 0; c < cells.size(); ++c)
        for (int y = cells[c].y; y < cells[c].y + cells[c].view.height; ++y)
            for (int x = cells[c].x; x < cells[c].x + cells[c].view.width; ++x)
                owner[static_cast<std::size_t>(y) * width_ + x] = static_cast<int>(c);
    for (auto& cell : report.cells) cell.fragments_captured = 0;
    std::uint64_t first = 0;
    for (std::size_t p = 0; p < pixels; ++p) {
        const std::uint64_t n = counts[p];
        const std::uint64_t kept = first >= held_ ? 0 : std::min(n, held_ - first);
        first += n;
        if (owner[p] < 0 || n == 0) continue;
        SurfaceReport::CellReport& out = report.cells[static_cast<std::size_t>(owner[p])];
        out.fragments_captured += kept;
        out.overflowed_pixels += kept < n ? 1 : 0;
    }
    report.fragments_captured = 0;
    for (const auto& cell : report.cells) {
        report.fragments_captured += cell.fragments_captured;
        report.overflowed_pixels += cell.overflowed_pixels;
    }
}

void FragmentLists::bind_buffers() const
{
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListCounts, counts_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListHeads, heads_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListRows, rows_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListFragments, fragments_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListPixels, pixels_of_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListRunKeys, run_keys_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListRecorded, recorded_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListRunPixels, run_pixels_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListRunSources, run_sources_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListSorted, sorted_.id());
}

FragmentSource FragmentLists::source() const { return {width_, height_, static_cast<std::uint32_t>(held_)}; }

void FragmentLists::bind_for_reading(GLuint program) const
{
    bind_buffers();
    glProgramUniform1i(program, uniform(program, "u_width"), width_);
    glProgramUniform1ui(program, uniform(program, "u_capacity"), static_cast<GLuint>(held_));
}

// pcs_reduce.comp: a slot an invocation, and a layer per chunk of later
// fragments of the deepest pixel.
void FragmentLists::dispatch_reduction(GLuint program, std::uint32_t max_depth_complexity) const
{
    bind_buffers();
    glProgramUniform1ui(program, uniform(program, "u_slots"), static_cast<GLuint>(held_));
    glUseProgram(program);
    dispatch_in_rows(held_, 1,
                     std::max<GLuint>(1, (max_depth_complexity + gpu::kPcsReduceChunk - 1) / gpu::kPcsReduceChunk));
}

std::vector<std::uint32_t> FragmentLists::read_counts() const
{
    std::vector<std::uint32_t> counts(static_cast<std::size_t>(width_) * height_);
    glGetNamedBufferSubData(counts_.id(), 0, static_cast<GLsizeiptr>(counts.size() * sizeof(std::uint32_t)),
                            counts.data());
    check_errors("reading fragment list counts");
    return counts;
}

}  // namespace abcd::detail
