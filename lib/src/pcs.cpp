#include "pcs.hpp"

#include <algorithm>
#include <bit>
#include <string>

#include "abcd/error.hpp"

namespace abcd::detail {

namespace {
// The index buffer is read as uint[3 * triangles], the feedback as uvec3
// (pcs_reduce.geom).
static_assert(sizeof(glm::uvec3) == 3 * sizeof(std::uint32_t));
constexpr std::size_t kInitialCapacity = 1 << 16;
constexpr int kSmallRound = 128;
constexpr int kLargeRound = 512;
} // namespace

PcsReducer::PcsReducer()
{
    GLint max_vertices = 0, max_components = 0;
    glGetIntegerv(GL_MAX_GEOMETRY_OUTPUT_VERTICES, &max_vertices);
    glGetIntegerv(GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS, &max_components);
    // Each PCS is one uvec3 point: three components.
    const int most = std::min<int>(max_vertices, max_components / 3);
    if (most < kSmallRound)
        throw Error("the PCS reduction needs " + std::to_string(kSmallRound) +
                    " geometry-shader output vertices; GL_MAX_GEOMETRY_OUTPUT_VERTICES is " +
                    std::to_string(max_vertices));
    auto build = [](int per_round) {
        const std::string defines = "#define PCS_PER_ROUND " + std::to_string(per_round) +
                                    "\n#define OBJECT_BIT " + std::to_string(kObjectBit) + "u\n";
        return Variant{link_program("abcd PCS reduction", {"pcs_reduce.vert", "pcs_reduce.geom"}, defines),
                       per_round};
    };
    small_ = build(kSmallRound);
    large_ = build(std::min(most, kLargeRound));
    generated_ = make_query(GL_PRIMITIVES_GENERATED);
    written_ = make_query(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN);
    // The surfaceless default framebuffer is incomplete and draws into it
    // fail even under rasterizer discard: an attachment-less one serves.
    framebuffer_ = make_framebuffer("abcd PCS reduction");
    glNamedFramebufferParameteri(framebuffer_.id(), GL_FRAMEBUFFER_DEFAULT_WIDTH, 1);
    glNamedFramebufferParameteri(framebuffer_.id(), GL_FRAMEBUFFER_DEFAULT_HEIGHT, 1);
    empty_array_ = make_vertex_array("abcd PCS points");
    check_errors("PCS reduction set-up");
}

namespace {

// std430 Pairing of pcs_reduce.geom.
struct GpuPairing {
    float eps;
    std::int32_t self_offset;
};

} // namespace

PcsReducer::Report PcsReducer::reduce(const ABuffer& abuffer, std::uint32_t max_count, float eps,
                                      std::vector<glm::uvec2>& out, std::span<const glm::uvec3> self_triangles)
{
    const CellPairing cell{eps, self_triangles};
    one_cell_.clear();
    const Report report = reduce(abuffer, max_count, {&cell, 1}, one_cell_);
    for (const glm::uvec3& pcs : one_cell_) out.emplace_back(pcs.y, pcs.z);
    return report;
}

PcsReducer::Report PcsReducer::reduce(const ABuffer& abuffer, std::uint32_t max_count,
                                      std::span<const CellPairing> cells, std::vector<glm::uvec3>& out)
{
    Report report;
    // Self-collision cells index their object's triangles in one buffer; the
    // views of one object share its copy.
    std::vector<GpuPairing> pairings;
    std::vector<glm::uvec3> indices;
    std::vector<std::pair<const glm::uvec3*, std::int32_t>> copied;
    bool self = false;
    for (const CellPairing& cell : cells) {
        std::int32_t offset = -1;
        if (!cell.self_triangles.empty()) {
            self = true;
            const auto it = std::find_if(copied.begin(), copied.end(),
                                         [&](const auto& c) { return c.first == cell.self_triangles.data(); });
            if (it != copied.end()) {
                offset = it->second;
            } else {
                offset = static_cast<std::int32_t>(indices.size());
                indices.insert(indices.end(), cell.self_triangles.begin(), cell.self_triangles.end());
                copied.emplace_back(cell.self_triangles.data(), offset);
            }
        }
        pairings.push_back({cell.eps, offset});
    }
    const std::uint32_t n = std::min(max_count, abuffer.capacity());
    // Most pairs n fragments can form: floor(n/2) * ceil(n/2) across two
    // objects, n(n-1)/2 within one.
    const std::uint64_t most = self ? static_cast<std::uint64_t>(n) * (n > 0 ? n - 1 : 0) / 2
                                    : static_cast<std::uint64_t>(n / 2) * ((n + 1) / 2);
    // At least one: the shader declares the buffer even when no cell reads it.
    const std::size_t index_need = std::max<std::size_t>(indices.size(), 1);
    if (index_need > index_capacity_) {
        index_capacity_ = std::max(index_need, 2 * index_capacity_);
        indices_ = make_buffer("abcd self-collision indices");
        glNamedBufferStorage(indices_.id(), static_cast<GLsizeiptr>(index_capacity_ * sizeof(glm::uvec3)),
                             nullptr, GL_DYNAMIC_STORAGE_BIT);
    }
    if (!indices.empty())
        glNamedBufferSubData(indices_.id(), 0, static_cast<GLsizeiptr>(indices.size() * sizeof(glm::uvec3)),
                             indices.data());
    if (pairings.size() > pairing_capacity_) {
        pairing_capacity_ = std::max(pairings.size(), 2 * pairing_capacity_);
        pairings_ = make_buffer("abcd cell pairings");
        glNamedBufferStorage(pairings_.id(), static_cast<GLsizeiptr>(pairing_capacity_ * sizeof(GpuPairing)),
                             nullptr, GL_DYNAMIC_STORAGE_BIT);
    }
    glNamedBufferSubData(pairings_.id(), 0, static_cast<GLsizeiptr>(pairings.size() * sizeof(GpuPairing)),
                         pairings.data());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, indices_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 7, pairings_.id());
    const Variant& variant = most > static_cast<std::uint64_t>(small_.per_round) ? large_ : small_;
    report.per_round = variant.per_round;
    report.rounds = static_cast<int>(std::max<std::uint64_t>(1, (most + variant.per_round - 1) / variant.per_round));

    const GLuint program = variant.program.id();
    glProgramUniform1i(program, uniform(program, "u_width"), abuffer.width());
    glProgramUniform1i(program, uniform(program, "u_samples"), abuffer.samples());
    glProgramUniform1ui(program, uniform(program, "u_capacity"), abuffer.capacity());
    glBindTextureUnit(0, abuffer.fragments_texture());
    glBindTextureUnit(1, abuffer.counts_texture());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer_.id());
    glBindVertexArray(empty_array_.id());
    glUseProgram(program);
    glEnable(GL_RASTERIZER_DISCARD);

    const GLsizei points = abuffer.width() * abuffer.height();
    GLuint64 generated = 0, written = 0;
    for (;;) {
        if (capacity_ == 0) {
            capacity_ = kInitialCapacity;
            feedback_ = make_buffer("abcd PCS feedback");
            glNamedBufferStorage(feedback_.id(), static_cast<GLsizeiptr>(capacity_ * sizeof(glm::uvec3)),
                                 nullptr, 0);
        }
        glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, feedback_.id());
        glBeginQuery(GL_PRIMITIVES_GENERATED, generated_.id());
        glBeginQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN, written_.id());
        glBeginTransformFeedback(GL_POINTS);
        glDrawArraysInstanced(GL_POINTS, 0, points, report.rounds);
        glEndTransformFeedback();
        glEndQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN);
        glEndQuery(GL_PRIMITIVES_GENERATED);
        glGetQueryObjectui64v(generated_.id(), GL_QUERY_RESULT, &generated);
        glGetQueryObjectui64v(written_.id(), GL_QUERY_RESULT, &written);
        if (generated <= capacity_) break;
        // A full buffer drops the rest silently in GL: grow it and run again.
        ++report.regrows;
        capacity_ = std::bit_ceil(static_cast<std::size_t>(generated));
        feedback_ = make_buffer("abcd PCS feedback");
        glNamedBufferStorage(feedback_.id(), static_cast<GLsizeiptr>(capacity_ * sizeof(glm::uvec3)),
                             nullptr, 0);
    }
    glDisable(GL_RASTERIZER_DISCARD);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    if (written != generated)
        throw Error("transform feedback wrote " + std::to_string(written) + " of " +
                    std::to_string(generated) + " PCSs into a buffer that holds them all");

    report.pcs = written;
    const std::size_t start = out.size();
    out.resize(start + written);
    if (written > 0)
        glGetNamedBufferSubData(feedback_.id(), 0, static_cast<GLsizeiptr>(written * sizeof(glm::uvec3)),
                                out.data() + start);
    check_errors("PCS reduction");
    return report;
}

} // namespace abcd::detail
