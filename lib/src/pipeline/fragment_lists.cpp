#include "pipeline/fragment_lists.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <limits>
#include <string>

#include <glm/vec4.hpp>

#include "abcd/error.hpp"
#include "gl/gl_state.hpp"

namespace abcd::detail {

namespace {

Buffer storage(std::string_view label, std::size_t bytes)
{
    Buffer buffer = make_buffer(label);
    glNamedBufferStorage(buffer.id(), static_cast<GLsizeiptr>(std::max<std::size_t>(bytes, 16)), nullptr, 0);
    return buffer;
}

// Records the first render makes room for: what a query of this many
// triangles usually needs (the bunny pair: 5 to 14 fragments a triangle),
// so that few first renders draw twice.
constexpr std::uint64_t kFragmentsPerTriangle = 16;

}  // namespace

FragmentLists::FragmentLists()
{
    offsets_program_ = link_program("abcd fragment list offsets", {"list_offsets.comp"});
    bucket_program_ = link_program("abcd fragment list buckets", {"list_bucket.comp"});
    sort_program_ = link_program("abcd fragment list sort", {"list_sort.comp"}, "#define CHUNKED 0\n");
    chunked_sort_program_ =
        link_program("abcd fragment list sort (deep runs)", {"list_sort.comp"}, "#define CHUNKED 1\n");
    // No attachment: the passes write storage buffers only; render() sizes it.
    framebuffer_ = make_framebuffer("abcd fragment lists");
    recorded_ = storage("abcd fragments recorded", sizeof(std::uint32_t));
    check_errors("fragment lists set-up");
}

void FragmentLists::reserve(std::uint64_t fragments)
{
    if (fragments <= capacity_) return;
    capacity_ = fragments;
    fragments_ = storage("abcd fragment list records", capacity_ * gpu::kFragmentBytes);
    pixels_of_ = storage("abcd fragment list record pixels", capacity_ * 2 * sizeof(std::uint32_t));
    run_keys_ = storage("abcd fragment list run keys", capacity_ * 2 * sizeof(std::uint32_t));
    run_sources_ = storage("abcd fragment list run records", capacity_ * sizeof(std::uint32_t));
    run_pixels_ = storage("abcd fragment list run pixels", capacity_ * sizeof(std::uint32_t));
    sorted_ = storage("abcd fragment list sorted runs", capacity_ * gpu::kFragmentBytes);
    ranks_ = Buffer();
}

SurfaceReport FragmentLists::render(std::span<const Cell> cells, int width, int height,
                                    std::span<const SurfaceVertex> vertices, bool slope_aware, bool conservative,
                                    std::uint64_t max_fragments, bool stop_if_short)
{
    set_stage_defaults();
    raster_.prepare(cells, width, height, vertices, conservative, true);
    width_ = width;
    height_ = height;
    reserve_pixels();
    // The list index is a 32-bit uint on the GPU.
    const std::uint64_t most = std::min<std::uint64_t>(max_fragments, std::numeric_limits<std::uint32_t>::max());
    // Storage a larger bound of an earlier query left is given back first.
    if (capacity_ > most) capacity_ = 0;
    reserve(std::min(most, std::max<std::uint64_t>(kFragmentsPerTriangle * raster_.triangles(), 1024)));

    SurfaceReport report;
    record(cells.size(), slope_aware, most, report);
    report.needed_passes = report.passes;
    const bool short_of_memory = report.fragments > capacity_;
    if (short_of_memory && stop_if_short) {
        check_errors("fragment list recording pass");
        return report;
    }
    file_records(short_of_memory, slope_aware, report);
    check_errors("fragment list passes");
    held_ = std::min<std::uint64_t>(report.fragments, capacity_);

    report.fragments_captured = report.fragments;
    for (auto& cell : report.cells) cell.fragments_captured = cell.fragments;
    if (short_of_memory) count_lost(cells, report);
    return report;
}

// Per-pixel storage and the attachment-less framebuffer for this size.
void FragmentLists::reserve_pixels()
{
    const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
    if (pixels > pixel_capacity_) {
        pixel_capacity_ = std::max(pixels, 2 * pixel_capacity_);
        counts_ = storage("abcd fragment list counts", pixel_capacity_ * sizeof(std::uint32_t));
        heads_ = storage("abcd fragment list heads", pixel_capacity_ * sizeof(std::uint32_t));
    }
    if (static_cast<std::size_t>(height_) + 1 > row_capacity_) {
        row_capacity_ = std::max<std::size_t>(height_ + 1, 2 * row_capacity_);
        rows_ = storage("abcd fragment list rows", row_capacity_ * sizeof(std::uint32_t));
    }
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

void FragmentLists::draw(SurfaceTarget target, bool slope_aware, SurfaceReport& report)
{
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer_.id());
    raster_.list_pass(target, slope_aware, static_cast<GLuint>(capacity_));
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
        draw(SurfaceTarget::ListRecord, slope_aware, report);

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

        const std::vector<gpu::Totals> totals = raster_.total_cells(true, counts_.id());
        report.cells.assign(cells, {});
        report.max_depth_complexity = 0;
        report.fragments = 0;
        for (std::size_t c = 0; c < cells; ++c) {
            report.cells[c].max_depth_complexity = totals[c].max_depth_complexity;
            report.cells[c].fragments = totals[c].fragments;
            report.max_depth_complexity = std::max(report.max_depth_complexity, totals[c].max_depth_complexity);
            report.fragments += totals[c].fragments;
        }
        if (report.fragments <= capacity_ || capacity_ >= most) break;
        reserve(std::min<std::uint64_t>(std::bit_ceil(report.fragments), most));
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
        draw(SurfaceTarget::ListScatter, slope_aware, report);
        report.needed_passes = report.passes + 1;
    }
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    sort_runs(std::min<std::uint64_t>(report.fragments, capacity_), report.max_depth_complexity);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
}

// list_sort.comp over `slots` slots: one step where every run fits its loop
// budget, else a count a chunk at a time and a step that files.
void FragmentLists::sort_runs(std::uint64_t slots, std::uint32_t deepest)
{
    if (slots == 0) return;
    // 64 slots a workgroup, in rows of at most 65535 workgroups.
    const std::uint64_t groups = (slots + 63) / 64;
    const auto columns = static_cast<GLuint>(std::min<std::uint64_t>(groups, 65535));
    const auto rows = static_cast<GLuint>((groups + columns - 1) / columns);
    const bool chunked = deepest > gpu::kListSortChunk;
    const GLuint program = chunked ? chunked_sort_program_.id() : sort_program_.id();
    glProgramUniform1ui(program, uniform(program, "u_slots"), static_cast<GLuint>(slots));
    glUseProgram(program);
    if (!chunked) {
        glDispatchCompute(columns, rows, 1);
        return;
    }
    if (ranks_.id() == 0) ranks_ = storage("abcd fragment list ranks", capacity_ * 4 * sizeof(std::uint32_t));
    const GLuint zero = 0;
    glClearNamedBufferSubData(ranks_.id(), GL_R32UI, 0, static_cast<GLsizeiptr>(slots * 4 * sizeof(std::uint32_t)),
                              GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListRanks, ranks_.id());
    glProgramUniform1i(program, uniform(program, "u_step"), 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glDispatchCompute(columns, rows, (deepest + gpu::kListSortChunk - 1) / gpu::kListSortChunk);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glProgramUniform1i(program, uniform(program, "u_step"), 2);
    glDispatchCompute(columns, rows, 1);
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

FragmentSource FragmentLists::bind_for_reading() const
{
    bind_buffers();
    return {true, width_, height_, 1, static_cast<std::uint32_t>(held_)};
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
