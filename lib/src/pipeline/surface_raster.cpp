#include "pipeline/surface_raster.hpp"

#include <algorithm>
#include <cassert>
#include <string>

#include "abcd/error.hpp"
#include "pipeline/triangle_setup.hpp"

namespace abcd::detail {

SurfaceRaster::SurfaceRaster()
{
    GLint dims[2] = {0, 0};
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, dims);
    max_viewport_ = std::min(dims[0], dims[1]);
    empty_array_ = make_vertex_array("abcd attribute-less draws");
    check_errors("surface raster set-up");
}

void SurfaceRaster::prepare(std::span<const Cell> cells, int width, int height, std::span<const SurfaceVertex> vertices,
                            bool conservative, bool single_sample)
{
    assert(vertices.size() % 3 == 0);
    assert(!cells.empty());
    // The setup's rounding bound holds for cells up to kMaxCellSide.
    const int guard_limit = std::min((max_viewport_ - 6) / 3, kMaxCellSide);
    if (width > guard_limit || height > guard_limit)
        throw Error("A-buffer of " + std::to_string(width) + "x" + std::to_string(height) +
                    " exceeds this GPU's guard band (GL_MAX_VIEWPORT_DIMS " + std::to_string(max_viewport_) +
                    " allows " + std::to_string(guard_limit) + ")");
    width_ = width;
    height_ = height;
    guard_ = (max_viewport_ - std::max(width_, height_)) / 2;
    conservative_ = conservative;
    prepare_triangles(cells, vertices, conservative, single_sample, prepared_);
    drawn_ = prepared_.drawn.size();
    triangles_ = drawn_ + prepared_.rastered.size();
    cells_in_use_ = cells.size();
    box_pixels_ = 0;
    for (const std::vector<gpu::Triangle>* part : {&prepared_.drawn, &prepared_.rastered})
        for (const gpu::Triangle& t : *part)
            box_pixels_ += std::uint64_t(t.span[2] - t.span[0] + 1) * std::uint64_t(t.span[3] - t.span[1] + 1);

    triangles_buffer_.reserve(triangles_);
    cells_.reserve(cells.size());
    totals_.reserve(cells.size());
    std::vector<gpu::Cell> gpu_cells;
    gpu_cells.reserve(cells.size());
    most_cell_pixels_ = 0;
    for (const Cell& c : cells) {
        assert(c.x >= 0 && c.y >= 0 && c.x + c.view.width <= width && c.y + c.view.height <= height);
        most_cell_pixels_ = std::max(most_cell_pixels_, std::size_t(c.view.width) * std::size_t(c.view.height));
        gpu_cells.push_back(
            {c.x, c.y, c.view.width, c.view.height, static_cast<float>(c.view.depth / c.view.pixel), 0.0f});
    }
    glNamedBufferSubData(cells_.id(), 0, static_cast<GLsizeiptr>(gpu_cells.size() * sizeof(gpu::Cell)),
                         gpu_cells.data());
    // The drawn ones first: the draw takes triangles 0 to drawn_ - 1.
    constexpr std::size_t size = sizeof(gpu::Triangle);
    if (drawn_ > 0)
        glNamedBufferSubData(triangles_buffer_.id(), 0, static_cast<GLsizeiptr>(drawn_ * size), prepared_.drawn.data());
    if (triangles_ > drawn_)
        glNamedBufferSubData(triangles_buffer_.id(), static_cast<GLintptr>(drawn_ * size),
                             static_cast<GLsizeiptr>((triangles_ - drawn_) * size), prepared_.rastered.data());
}

void SurfaceRaster::list_pass(SurfaceTarget target, bool slope_aware, GLuint capacity)
{
    assert(target == SurfaceTarget::ListRecord || target == SurfaceTarget::ListScatter);
    if (triangles_ > drawn_) {
        const GLuint raster = programs_
                                  .get("abcd list raster", {"list_raster.comp"},
                                       "#define CONSERVATIVE " + std::to_string(conservative_ ? 1 : 0) +
                                           "\n#define SLOPE_AWARE " + std::to_string(slope_aware ? 1 : 0) +
                                           "\n#define TARGET " + std::to_string(static_cast<int>(target)))
                                  .id();
        glProgramUniform1ui(raster, uniform(raster, "u_first"), static_cast<GLuint>(drawn_));
        glProgramUniform1ui(raster, uniform(raster, "u_count"), static_cast<GLuint>(triangles_ - drawn_));
        glProgramUniform1i(raster, uniform(raster, "u_width"), width_);
        glProgramUniform1ui(raster, uniform(raster, "u_capacity"), capacity);
        bind_storage();
        glUseProgram(raster);
        glDispatchCompute(static_cast<GLuint>((triangles_ - drawn_ + 63) / 64), 1, 1);
    }
    // Even an empty draw costs llvmpipe some 20 us.
    if (drawn_ == 0) return;
    const GLuint program = begin_pass(target, slope_aware);
    glProgramUniform1i(program, uniform(program, "u_width"), width_);
    glProgramUniform1ui(program, uniform(program, "u_capacity"), capacity);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(3 * drawn_));
    end_passes();
}

GLuint SurfaceRaster::begin_pass(SurfaceTarget target, bool slope_aware)
{
    const std::string defines = "#define CONSERVATIVE " + std::to_string(conservative_ ? 1 : 0) +
                                "\n#define SLOPE_AWARE " + std::to_string(slope_aware ? 1 : 0) + "\n#define TARGET " +
                                std::to_string(static_cast<int>(target)) + "\n#define CULLED " +
                                std::to_string(target == SurfaceTarget::Route ? 1 : 0);
    const GLuint program = programs_.get("abcd surface", {"surface.vert", "surface.frag"}, defines).id();
    // GL's clipper splits triangles that cross the view volume into fans whose
    // inner edges split pixels; a viewport far larger than the A-buffer keeps
    // the x/y clip planes away, the scissor cuts at its edge and the fragment
    // shader at each cell's.
    glViewport(-guard_, -guard_, width_ + 2 * guard_, height_ + 2 * guard_);
    glEnable(GL_SCISSOR_TEST);
    glScissor(0, 0, width_, height_);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glProgramUniform2f(program, uniform(program, "u_viewport_origin"), static_cast<float>(-guard_),
                       static_cast<float>(-guard_));
    glProgramUniform2f(program, uniform(program, "u_viewport_size"), static_cast<float>(width_ + 2 * guard_),
                       static_cast<float>(height_ + 2 * guard_));
    bind_storage();
    glBindVertexArray(empty_array_.id());
    glUseProgram(program);
    return program;
}

void SurfaceRaster::bind_storage() const
{
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kTriangles, triangles_buffer_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kCells, cells_.id());
}

void SurfaceRaster::draw() const { glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(3 * triangles_)); }

void SurfaceRaster::end_passes() const { glDisable(GL_SCISSOR_TEST); }

std::uint64_t SurfaceRaster::memory_bytes(std::size_t triangles, std::size_t cells) const
{
    return triangles_buffer_.bytes_for(triangles) + cells_.bytes_for(cells) + totals_.bytes_for(cells);
}

std::vector<gpu::Totals> SurfaceRaster::total_cells(const std::string& read_defines,
                                                    const std::function<void(GLuint program)>& bind_counts)
{
    const GLuint program = programs_.get("abcd cell totals", {"cell_totals.comp"}, read_defines).id();
    bind_counts(program);
    const GLuint zero = 0;
    glClearNamedBufferSubData(totals_.id(), GL_R32UI, 0, static_cast<GLsizeiptr>(cells_in_use_ * sizeof(gpu::Totals)),
                              GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kCells, cells_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kTotals, totals_.id());
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT);
    glUseProgram(program);
    glDispatchCompute(static_cast<GLuint>(cells_in_use_),
                      static_cast<GLuint>((most_cell_pixels_ + gpu::kCellTotalsChunk - 1) / gpu::kCellTotalsChunk), 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<gpu::Totals> totals(cells_in_use_);
    glGetNamedBufferSubData(totals_.id(), 0, static_cast<GLsizeiptr>(totals.size() * sizeof(gpu::Totals)),
                            totals.data());
    return totals;
}

}  // namespace abcd::detail
