#include "surface_raster.hpp"

#include <algorithm>
#include <cassert>
#include <string>

#include "abcd/error.hpp"

namespace abcd::detail {

namespace {

// Whether surface_setup.comp may leave a triangle of `vertices` to the draw:
// its box in pixels, counted as the shader counts it (under two pixels of
// slack a side), may pass gpu::kRasterPixels.
bool any_drawn(std::span<const SurfaceVertex> vertices)
{
    for (std::size_t t = 0; t + 2 < vertices.size(); t += 3) {
        const SurfaceVertex &a = vertices[t], &b = vertices[t + 1], &c = vertices[t + 2];
        const float width = std::max({a.x, b.x, c.x}) - std::min({a.x, b.x, c.x});
        const float height = std::max({a.y, b.y, c.y}) - std::min({a.y, b.y, c.y});
        // Not `>`: a NaN extent is drawn.
        if (!((width + 3.5f) * (height + 3.5f) <= float(gpu::kRasterPixels))) return true;
    }
    return false;
}

}  // namespace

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
    const int guard_limit = (max_viewport_ - 6) / 3;
    if (width > guard_limit || height > guard_limit)
        throw Error("A-buffer of " + std::to_string(width) + "x" + std::to_string(height) +
                    " exceeds this GPU's guard band (GL_MAX_VIEWPORT_DIMS " + std::to_string(max_viewport_) +
                    " allows " + std::to_string(guard_limit) + ")");
    width_ = width;
    height_ = height;
    guard_ = (max_viewport_ - std::max(width_, height_)) / 2;
    conservative_ = conservative;
    single_sample_ = single_sample;
    triangles_ = vertices.size() / 3;
    may_draw_ = single_sample && any_drawn(vertices);
    cells_in_use_ = cells.size();

    if (triangles_ > triangle_capacity_) {
        triangle_capacity_ = std::max(triangles_, 2 * triangle_capacity_);
        vertices_ = make_buffer("abcd surface vertices");
        glNamedBufferStorage(vertices_.id(), static_cast<GLsizeiptr>(3 * triangle_capacity_ * sizeof(SurfaceVertex)),
                             nullptr, GL_DYNAMIC_STORAGE_BIT);
        triangles_buffer_ = make_buffer("abcd triangle setup");
        glNamedBufferStorage(triangles_buffer_.id(), static_cast<GLsizeiptr>(triangle_capacity_ * gpu::kTriangleBytes),
                             nullptr, 0);
        draw_list_ = make_buffer("abcd draw list");
        glNamedBufferStorage(draw_list_.id(),
                             static_cast<GLsizeiptr>(gpu::kDrawListHeadBytes + triangle_capacity_ * sizeof(GLuint)),
                             nullptr, GL_DYNAMIC_STORAGE_BIT);
    }
    if (cells.size() > cell_capacity_) {
        cell_capacity_ = std::max(cells.size(), 2 * cell_capacity_);
        cells_ = make_buffer("abcd A-buffer cells");
        glNamedBufferStorage(cells_.id(), static_cast<GLsizeiptr>(cell_capacity_ * sizeof(gpu::Cell)), nullptr,
                             GL_DYNAMIC_STORAGE_BIT);
        totals_ = make_buffer("abcd fragment totals per cell");
        glNamedBufferStorage(totals_.id(), static_cast<GLsizeiptr>(cell_capacity_ * sizeof(gpu::Totals)), nullptr,
                             GL_DYNAMIC_STORAGE_BIT);
    }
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
    if (!vertices.empty())
        glNamedBufferSubData(vertices_.id(), 0, static_cast<GLsizeiptr>(vertices.size_bytes()), vertices.data());

    if (!single_sample_) run_setup(SurfaceTarget::Route, false);
}

void SurfaceRaster::run_setup(SurfaceTarget target, bool slope_aware)
{
    const bool raster = single_sample_;
    std::string defines = "#define CONSERVATIVE " + std::to_string(conservative_ ? 1 : 0) + "\n#define SINGLE_SAMPLE " +
                          std::to_string(single_sample_ ? 1 : 0) + "\n#define RASTER " + std::to_string(raster ? 1 : 0);
    if (raster)
        defines += "\n#define SLOPE_AWARE " + std::to_string(slope_aware ? 1 : 0) + "\n#define TARGET " +
                   std::to_string(static_cast<int>(target));
    const GLuint setup = programs_.get("abcd triangle setup", {"surface_setup.comp"}, defines).id();
    // The guard band: where the viewport ends, in A-buffer pixels.
    const float band_lo = static_cast<float>(1 - guard_);
    glProgramUniform1ui(setup, uniform(setup, "u_count"), static_cast<GLuint>(triangles_));
    glProgramUniform2f(setup, uniform(setup, "u_band_lo"), band_lo, band_lo);
    glProgramUniform2f(setup, uniform(setup, "u_band_hi"), static_cast<float>(width_ + guard_ - 1),
                       static_cast<float>(height_ + guard_ - 1));
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kVertices, vertices_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kTriangles, triangles_buffer_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kCells, cells_.id());
    if (raster) {
        glProgramUniform1i(setup, uniform(setup, "u_width"), width_);
        glProgramUniform1ui(setup, uniform(setup, "u_capacity"), list_capacity_);
        // An empty draw list: no vertices, one instance.
        const GLuint head[4] = {0, 1, 0, 0};
        glNamedBufferSubData(draw_list_.id(), 0, sizeof head, head);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kDrawList, draw_list_.id());
    }
    glUseProgram(setup);
    glDispatchCompute(static_cast<GLuint>((triangles_ + 63) / 64), 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | (raster ? GL_COMMAND_BARRIER_BIT : 0));
}

void SurfaceRaster::list_pass(SurfaceTarget target, bool slope_aware, GLuint capacity)
{
    assert(single_sample_ && (target == SurfaceTarget::ListRecord || target == SurfaceTarget::ListScatter));
    list_capacity_ = capacity;
    run_setup(target, slope_aware);
    // Even an empty draw costs llvmpipe some 20 us.
    if (!may_draw_) return;
    begin_pass(target, slope_aware);
    glBindBuffer(GL_DRAW_INDIRECT_BUFFER, draw_list_.id());
    glDrawArraysIndirect(GL_TRIANGLES, nullptr);
    glBindBuffer(GL_DRAW_INDIRECT_BUFFER, 0);
    end_passes();
}

GLuint SurfaceRaster::begin_pass(SurfaceTarget target, bool slope_aware)
{
    const bool listed = target == SurfaceTarget::ListRecord || target == SurfaceTarget::ListScatter;
    const std::string defines = "#define CONSERVATIVE " + std::to_string(conservative_ ? 1 : 0) +
                                "\n#define SLOPE_AWARE " + std::to_string(slope_aware ? 1 : 0) + "\n#define TARGET " +
                                std::to_string(static_cast<int>(target)) + "\n#define CULLED " +
                                std::to_string(target == SurfaceTarget::Route ? 1 : 0) + "\n#define LISTED " +
                                std::to_string(listed ? 1 : 0);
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
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kTriangles, triangles_buffer_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kCells, cells_.id());
    if (listed) {
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kDrawList, draw_list_.id());
        glProgramUniform1i(program, uniform(program, "u_width"), width_);
        glProgramUniform1ui(program, uniform(program, "u_capacity"), list_capacity_);
    }
    glBindVertexArray(empty_array_.id());
    glUseProgram(program);
    return program;
}

void SurfaceRaster::draw() const { glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(3 * triangles_)); }

void SurfaceRaster::end_passes() const { glDisable(GL_SCISSOR_TEST); }

std::vector<gpu::Totals> SurfaceRaster::total_cells(bool lists, GLuint counts)
{
    const GLuint program =
        programs_
            .get("abcd cell totals", {"cell_totals.comp"}, std::string("#define ABUFFER_LISTS ") + (lists ? "1" : "0"))
            .id();
    if (lists) {
        glProgramUniform1i(program, uniform(program, "u_width"), width_);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kListCounts, counts);
    } else {
        glBindTextureUnit(1, counts);
    }
    const GLuint zero = 0;
    glClearNamedBufferSubData(totals_.id(), GL_R32UI, 0, static_cast<GLsizeiptr>(cells_in_use_ * sizeof(gpu::Totals)),
                              GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kCells, cells_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kTotals, totals_.id());
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT);
    glUseProgram(program);
    // cell_totals.comp's chunks: 4096 pixels a workgroup.
    glDispatchCompute(static_cast<GLuint>(cells_in_use_), static_cast<GLuint>((most_cell_pixels_ + 4095) / 4096), 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<gpu::Totals> totals(cells_in_use_);
    glGetNamedBufferSubData(totals_.id(), 0, static_cast<GLsizeiptr>(totals.size() * sizeof(gpu::Totals)),
                            totals.data());
    return totals;
}

}  // namespace abcd::detail
