// The tests' inspection of the stages (inspect.hpp), linked into abcd-tests
// only. Each reads GPU storage back and stalls the pipeline.
#include "inspect.hpp"

#include <algorithm>
#include <bit>
#include <string>

#include <glm/vec4.hpp>

#include "abcd/error.hpp"
#include "gl/gpu_layout.hpp"

namespace abcd::test {

// tests/glsl, embedded into the tests by cmake/embed_shaders.cmake.
const std::vector<detail::ShaderSource>& shader_sources();

detail::SurfaceReport render(detail::ABuffer& abuffer, const detail::View& view,
                             std::span<const detail::SurfaceVertex> vertices, bool slope_aware, int max_passes,
                             bool conservative)
{
    const detail::Cell cell{0, 0, view};
    detail::RenderBounds bounds;
    bounds.max_passes = max_passes;
    return abuffer.render({&cell, 1}, view.width, view.height, vertices, slope_aware, conservative, bounds);
}

detail::PcsReducer::Report reduce(detail::PcsReducer& reducer, const detail::ABuffer& abuffer,
                                  std::uint32_t max_depth_complexity, float eps, Reduction reduction,
                                  std::vector<glm::uvec2>& out, std::span<const glm::uvec3> self_triangles)
{
    const detail::CellPairing cell{eps, self_triangles};
    std::vector<glm::uvec3> found;
    const detail::PcsReducer::Report report =
        reducer.reduce(abuffer, max_depth_complexity, {&cell, 1}, reduction, found);
    for (const glm::uvec3& pcs : found) out.emplace_back(pcs.y, pcs.z);
    return report;
}

}  // namespace abcd::test

namespace abcd::detail {

namespace {

// Links one of the tests' own shaders (tests/glsl).
Program link_test_program(std::string_view label, std::string_view name)
{
    for (const ShaderSource& source : test::shader_sources())
        if (source.name == name) return link_program(label, std::span(&source, 1));
    throw Error("test shader '" + std::string(name) + "' is not embedded in the tests");
}

// Runs a dump compute shader over the cell into a fresh buffer and reads it.
template <class T>
std::vector<T> dump(GLuint program, std::size_t elements, int width, int height)
{
    Buffer out = make_buffer("abcd dump");
    glNamedBufferStorage(out.id(), static_cast<GLsizeiptr>(std::max<std::size_t>(elements, 1) * sizeof(T)), nullptr, 0);
    glUseProgram(program);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kDump, out.id());
    glDispatchCompute(static_cast<GLuint>((width + 7) / 8), static_cast<GLuint>((height + 7) / 8), 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<T> data(elements);
    glGetNamedBufferSubData(out.id(), 0, static_cast<GLsizeiptr>(elements * sizeof(T)), data.data());
    check_errors("A-buffer dump");
    return data;
}

}  // namespace

std::vector<std::vector<Fragment>> Inspect::fragments(const ABuffer& abuffer)
{
    if (const auto* routing = dynamic_cast<const StencilRouting*>(&abuffer)) return routed(*routing);
    return listed(dynamic_cast<const FragmentLists&>(abuffer));
}

std::vector<std::vector<Fragment>> Inspect::routed(const StencilRouting& a)
{
    const std::size_t per_pixel = a.capacity();
    const std::size_t pixels = static_cast<std::size_t>(a.width_) * a.height_;
    const Program program = link_test_program("abcd A-buffer dump", "tests/glsl/abuffer_dump.comp");
    glProgramUniform2i(program.id(), uniform(program.id(), "u_cell"), a.width_, a.height_);
    glProgramUniform1i(program.id(), uniform(program.id(), "u_samples"), a.samples_);
    glProgramUniform1ui(program.id(), uniform(program.id(), "u_capacity"), static_cast<GLuint>(per_pixel));
    glBindTextureUnit(gpu::kUnitFragments, a.colour_.id());
    glBindTextureUnit(gpu::kUnitCounts, a.counts_.id());
    const auto raw = dump<glm::uvec4>(program.id(), pixels * per_pixel, a.width_, a.height_);
    const auto counts = a.read_counts();
    std::vector<std::vector<Fragment>> pixels_out(pixels);
    for (std::size_t p = 0; p < pixels; ++p) {
        const std::size_t n = std::min<std::size_t>(counts[p], per_pixel);
        for (std::size_t f = 0; f < n; ++f) {
            const glm::uvec4& s = raw[p * per_pixel + f];
            pixels_out[p].push_back({s.x, std::bit_cast<float>(s.y), std::bit_cast<float>(s.z), s.w});
        }
    }
    return pixels_out;
}

std::vector<std::uint8_t> Inspect::stencil(const StencilRouting& a)
{
    const std::size_t pixels = static_cast<std::size_t>(a.width_) * a.height_;
    const Program program = link_test_program("abcd stencil dump", "tests/glsl/stencil_dump.comp");
    glProgramUniform2i(program.id(), uniform(program.id(), "u_cell"), a.width_, a.height_);
    glProgramUniform1i(program.id(), uniform(program.id(), "u_samples"), a.samples_);
    glBindTextureUnit(gpu::kUnitStencil, a.stencil_.id());
    const auto raw = dump<std::uint32_t>(program.id(), pixels * a.samples_, a.width_, a.height_);
    return {raw.begin(), raw.end()};
}

std::uint64_t Inspect::record_capacity(const FragmentLists& lists) { return lists.fragments_.capacity(); }

std::vector<std::vector<Fragment>> Inspect::listed(const FragmentLists& l)
{
    const auto counts = l.read_counts();
    std::vector<std::uint32_t> heads(counts.size());
    glGetNamedBufferSubData(l.heads_.id(), 0, static_cast<GLsizeiptr>(heads.size() * sizeof(std::uint32_t)),
                            heads.data());
    std::vector<glm::uvec4> raw(l.held_);
    if (l.held_ > 0)
        glGetNamedBufferSubData(l.sorted_.id(), 0, static_cast<GLsizeiptr>(l.held_ * gpu::kFragmentBytes), raw.data());
    check_errors("reading fragment lists");
    std::vector<std::vector<Fragment>> pixels(counts.size());
    for (std::size_t p = 0; p < counts.size(); ++p) {
        const std::uint64_t first = heads[p];
        for (std::uint64_t f = first; f < first + counts[p] && f < l.held_; ++f) {
            const glm::uvec4& s = raw[f];
            pixels[p].push_back({s.x, std::bit_cast<float>(s.y), std::bit_cast<float>(s.z), s.w});
        }
    }
    return pixels;
}

}  // namespace abcd::detail
