#include "pipeline/stencil_routing.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "abcd/error.hpp"
#include "gl/gl_state.hpp"

namespace abcd::detail {

namespace {

// Samples of one pixel: stencil routing needs a distinct stencil value per
// sample and a sample-mask word to address them, so 8 at most.
constexpr int kMaxSamples = 8;
// Stencil values start at 2 (the routing's EQUAL 2) and pass p starts sample
// i at i + 2 + K*p; the 8-bit stencil bounds that by 255.
constexpr int kStencilTop = 255;
// Bytes a sample of GL_DEPTH24_STENCIL8, and a pixel's GL_R32UI counter.
constexpr std::uint64_t kStencilBytes = 4, kCountBytes = 4;

int gl_integer(GLenum name)
{
    GLint value = 0;
    glGetIntegerv(name, &value);
    return value;
}

}  // namespace

int stencil_samples()
{
    return std::min({gl_integer(GL_MAX_INTEGER_SAMPLES), gl_integer(GL_MAX_DEPTH_TEXTURE_SAMPLES), kMaxSamples});
}

StencilRouting::StencilRouting()
{
    samples_ = stencil_samples();
    if (samples_ < 2)
        throw Error("stencil routing needs a multisample integer texture; GL_MAX_INTEGER_SAMPLES is " +
                    std::to_string(samples_));
    max_passes_hw_ = (kStencilTop - 1) / samples_;

    stencil_program_ = link_program("abcd stencil init", {"fullscreen.vert", "stencil_init.frag"});
    cull_program_ = link_program("abcd pass culling", {"surface_cull.comp"});

    framebuffer_ = make_framebuffer("abcd A-buffer");
    empty_array_ = make_vertex_array("abcd attribute-less draws");
    check_errors("A-buffer set-up");
}

std::uint32_t StencilRouting::capacity() const { return static_cast<std::uint32_t>(samples_ * passes_); }

std::uint64_t StencilRouting::plane_bytes(int width, int height) const
{
    return std::uint64_t(width) * std::uint64_t(height) * (std::uint64_t(samples_) * kStencilBytes + kCountBytes);
}

std::uint64_t StencilRouting::layer_bytes(int width, int height) const
{
    return std::uint64_t(width) * std::uint64_t(height) * std::uint64_t(samples_) * gpu::kFragmentBytes;
}

std::uint64_t StencilRouting::memory_bytes(int width, int height, int layers, std::size_t triangles,
                                           std::size_t cells) const
{
    return plane_bytes(width, height) + std::uint64_t(layers) * layer_bytes(width, height) +
           drawn_.bytes_for(triangles) + raster_.memory_bytes(triangles, cells);
}

void StencilRouting::reserve(int width, int height, int layers, int most_layers)
{
    if (width <= capacity_width_ && height <= capacity_height_ && layers <= capacity_layers_) return;
    // Frames alike need alike A-buffers: sides that hold this and the last
    // allocation's stop a reallocation every other frame, and a re-render of
    // pass 0 with it; rounded up to 64 pixels, since a frame's packed cells
    // vary by a few. But no more bytes than this request may take at most
    // (`most_layers` layers of width x height): the union of a 1024-pixel
    // side with few passes and a 32-pixel one with 55 would ask for
    // gigabytes no query needed. The layers grow as every buffer does
    // (growable.hpp), within that.
    const auto round_up = [](int side) { return (side + 63) / 64 * 64; };
    const int w = round_up(std::max(width, capacity_width_)), h = round_up(std::max(height, capacity_height_));
    const int most = std::max(layers, most_layers);
    const double budget = double(plane_bytes(width, height)) + double(most) * double(layer_bytes(width, height));
    const double fit = std::floor((budget - double(plane_bytes(w, h))) / double(layer_bytes(w, h)));
    if (fit >= layers) {
        capacity_width_ = w;
        capacity_height_ = h;
        capacity_layers_ = static_cast<int>(grown(capacity_layers_, layers, static_cast<std::size_t>(fit)));
    } else {
        capacity_width_ = width;
        capacity_height_ = height;
        capacity_layers_ = static_cast<int>(grown(capacity_layers_, layers, most));
    }

    colour_ = make_texture(GL_TEXTURE_2D_MULTISAMPLE_ARRAY, "abcd A-buffer fragments");
    glTextureStorage3DMultisample(colour_.id(), samples_, GL_RGBA32UI, capacity_width_, capacity_height_,
                                  capacity_layers_, GL_TRUE);
    check_errors("allocating the A-buffer (" + std::to_string(width) + " x " + std::to_string(height) + " x " +
                 std::to_string(layers) + " layers of " + std::to_string(samples_) + " samples)");
    GLint allocated = 0;
    glGetTextureLevelParameteriv(colour_.id(), 0, GL_TEXTURE_SAMPLES, &allocated);
    if (allocated != samples_)
        throw Error("the driver allocated " + std::to_string(allocated) + " samples for " + std::to_string(samples_) +
                    " requested: stencil routing needs them equal");

    stencil_ = make_texture(GL_TEXTURE_2D_MULTISAMPLE, "abcd routing stencil");
    glTextureStorage2DMultisample(stencil_.id(), samples_, GL_DEPTH24_STENCIL8, capacity_width_, capacity_height_,
                                  GL_TRUE);
    glTextureParameteri(stencil_.id(), GL_DEPTH_STENCIL_TEXTURE_MODE, GL_STENCIL_INDEX);

    counts_ = make_texture(GL_TEXTURE_2D, "abcd fragment counts");
    glTextureStorage2D(counts_.id(), 1, GL_R32UI, capacity_width_, capacity_height_);
    // Integer textures are incomplete (texelFetch returns 0) under the
    // default linear filters.
    glTextureParameteri(counts_.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(counts_.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);

    glNamedFramebufferTexture(framebuffer_.id(), GL_DEPTH_STENCIL_ATTACHMENT, stencil_.id(), 0);
    glNamedFramebufferTextureLayer(framebuffer_.id(), GL_COLOR_ATTACHMENT0, colour_.id(), 0, 0);
    glNamedFramebufferDrawBuffer(framebuffer_.id(), GL_COLOR_ATTACHMENT0);
    check_framebuffer(framebuffer_.id(), "abcd A-buffer");
    check_errors("A-buffer allocation");
}

void StencilRouting::init_stencil(int pass)
{
    // One full-cell draw per sample with the sample mask: portable, where
    // stencil export (gl_FragStencilRefARB) is an extension NVIDIA lacks.
    glUseProgram(stencil_program_.id());
    glBindVertexArray(empty_array_.id());
    glColorMaski(0, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glEnable(GL_SAMPLE_MASK);
    glStencilOp(GL_REPLACE, GL_REPLACE, GL_REPLACE);
    for (int i = 0; i < samples_; ++i) {
        glSampleMaski(0, 1u << i);
        glStencilFunc(GL_ALWAYS, i + 2 + samples_ * pass, 0xFF);
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    glDisable(GL_SAMPLE_MASK);
    glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
}

SurfaceReport StencilRouting::render(std::span<const Cell> cells, int width, int height,
                                     std::span<const SurfaceVertex> vertices, bool slope_aware, bool conservative,
                                     const RenderBounds& bounds)
{
    set_stage_defaults();
    raster_.prepare(cells, width, height, vertices, conservative, false);
    width_ = width;
    height_ = height;
    drawn_.reserve(raster_.triangles());
    // The pass bound, lowered so that the layers fit bounds.memory.
    const int pass_bound = std::clamp(bounds.max_passes, 1, max_passes_hw_);
    const double room = bounds.memory - double(memory_bytes(width, height, 0, raster_.triangles(), cells.size()));
    const int pass_limit =
        static_cast<int>(std::clamp(std::floor(room / double(layer_bytes(width, height))), 1.0, double(pass_bound)));
    // As many layers as the last query needed: consecutive queries are alike,
    // and a miss costs pass 0 once more.
    reserve(width_, height_, std::clamp(passes_, 1, pass_limit), pass_limit);
    clear_counts();
    const GLuint cull = cull_program_.id();
    glProgramUniform1ui(cull, uniform(cull, "u_count"), static_cast<GLuint>(raster_.triangles()));
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kDrawn, drawn_.id());
    const auto end_passes = [&] {
        glDisable(GL_STENCIL_TEST);
        raster_.end_passes();
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
        check_errors("A-buffer surface passes");
    };

    SurfaceReport report;
    draw_pass(0, slope_aware);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    count_cells(cells.size(), report);
    report.needed_passes = std::max(1, static_cast<int>((report.max_depth_complexity + samples_ - 1) / samples_));
    passes_ = std::min(report.needed_passes, pass_limit);
    report.short_of_memory = report.needed_passes > pass_limit && pass_limit < pass_bound;
    if (report.short_of_memory && bounds.stop_if_short) {
        report.passes = 1;
        end_passes();
        return report;
    }
    if (passes_ > capacity_layers_) {
        // Pass 0 went into the old storage: grow and draw it again (the
        // prepared triangles stay as they are).
        reserve(width_, height_, passes_, pass_limit);
        clear_counts();
        draw_pass(0, slope_aware);
    }
    for (int pass = 1; pass < passes_; ++pass) draw_pass(pass, slope_aware);
    report.passes = passes_;
    end_passes();

    report.fragments_captured = report.fragments;
    if (report.max_depth_complexity > capacity()) count_lost(cells, report);
    return report;
}

void StencilRouting::clear_counts()
{
    const GLuint zero = 0;
    glClearTexSubImage(counts_.id(), 0, 0, 0, 0, width_, height_, 1, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
}

// Pass 0 draws every triangle and counts each pixel's fragments; a later
// pass draws only the triangles that reach a pixel deeper than the passes
// so far (surface_cull.comp).
void StencilRouting::draw_pass(int pass, bool slope_aware)
{
    const GLuint cull = cull_program_.id();
    if (pass > 0) {
        glProgramUniform1ui(cull, uniform(cull, "u_threshold"), static_cast<GLuint>(samples_ * pass));
        glBindTextureUnit(gpu::kUnitCounts, counts_.id());
        raster_.bind_storage();
        glUseProgram(cull);
        glDispatchCompute(static_cast<GLuint>((raster_.triangles() + 63) / 64), 1, 1);
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    }
    const GLuint empty[4] = {0xFFFFFFFFu, 0, 0, 0};
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer_.id());
    glNamedFramebufferTextureLayer(framebuffer_.id(), GL_COLOR_ATTACHMENT0, colour_.id(), 0, pass);
    glClearNamedFramebufferuiv(framebuffer_.id(), GL_COLOR, 0, empty);
    const GLuint program =
        raster_.begin_pass(pass == 0 ? SurfaceTarget::RouteCount : SurfaceTarget::Route, slope_aware);
    // Multisampling must stay on: without it llvmpipe routes sample 0 only.
    glEnable(GL_MULTISAMPLE);
    glEnable(GL_STENCIL_TEST);
    glStencilMask(0xFF);
    init_stencil(pass);
    glUseProgram(program);
    if (pass == 0) glBindImageTexture(gpu::kImageCounts, counts_.id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32UI);
    glStencilFunc(GL_EQUAL, 2, 0xFF);
    glStencilOp(GL_DECR, GL_DECR, GL_DECR);
    raster_.draw();
}

// Each cell's fragments and deepest pixel, from pass 0's counts.
void StencilRouting::count_cells(std::size_t cells, SurfaceReport& report)
{
    const std::vector<gpu::Totals> totals =
        raster_.total_cells(read_defines(), [&](GLuint) { glBindTextureUnit(gpu::kUnitCounts, counts_.id()); });
    report.cells.resize(cells);
    for (std::size_t c = 0; c < cells; ++c) {
        report.cells[c].max_depth_complexity = totals[c].max_depth_complexity;
        report.cells[c].fragments = report.cells[c].fragments_captured = totals[c].fragments;
        report.max_depth_complexity = std::max(report.max_depth_complexity, totals[c].max_depth_complexity);
        report.fragments += totals[c].fragments;
    }
}

// Rare path (the pass limit was reached): what was lost, per cell.
void StencilRouting::count_lost(std::span<const Cell> cells, SurfaceReport& report) const
{
    report.fragments_captured = 0;
    for (auto& cell : report.cells) cell.fragments_captured = 0;
    const auto counts = read_counts();
    for (std::size_t c = 0; c < cells.size(); ++c) {
        SurfaceReport::CellReport& out = report.cells[c];
        const Cell& cell = cells[c];
        for (int y = cell.y; y < cell.y + cell.view.height; ++y)
            for (int x = cell.x; x < cell.x + cell.view.width; ++x) {
                const std::uint32_t n = counts[static_cast<std::size_t>(y) * width_ + x];
                out.fragments_captured += std::min(n, capacity());
                out.overflowed_pixels += n > capacity() ? 1 : 0;
            }
        report.fragments_captured += out.fragments_captured;
        report.overflowed_pixels += out.overflowed_pixels;
    }
}

FragmentSource StencilRouting::source() const { return {width_, height_, capacity()}; }

void StencilRouting::bind_for_reading(GLuint program) const
{
    glBindTextureUnit(gpu::kUnitFragments, colour_.id());
    glBindTextureUnit(gpu::kUnitCounts, counts_.id());
    glProgramUniform1i(program, uniform(program, "u_width"), width_);
    glProgramUniform1ui(program, uniform(program, "u_capacity"), capacity());
    glProgramUniform1i(program, uniform(program, "u_samples"), samples_);
}

// pcs_reduce.comp: a pixel an invocation, 8 pixels of a row a workgroup.
void StencilRouting::dispatch_reduction(GLuint program, std::uint32_t) const
{
    bind_for_reading(program);
    glProgramUniform1i(program, uniform(program, "u_height"), height_);
    glUseProgram(program);
    glDispatchCompute(static_cast<GLuint>((width_ + 7) / 8), static_cast<GLuint>(height_), 1);
}

std::vector<std::uint32_t> StencilRouting::read_counts() const
{
    std::vector<std::uint32_t> counts(static_cast<std::size_t>(width_) * height_);
    glGetTextureSubImage(counts_.id(), 0, 0, 0, 0, width_, height_, 1, GL_RED_INTEGER, GL_UNSIGNED_INT,
                         static_cast<GLsizei>(counts.size() * sizeof(std::uint32_t)), counts.data());
    check_errors("reading fragment counts");
    return counts;
}

}  // namespace abcd::detail
