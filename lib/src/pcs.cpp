#include "pcs.hpp"

#include <algorithm>
#include <bit>
#include <string>

#include "abcd/error.hpp"

namespace abcd::detail {

namespace {
// The index buffer is read as uint[3 * triangles] (pcs_reduce.geom).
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
    // Each PCS is one uvec2 point: two components.
    const int most = std::min<int>(max_vertices, max_components / 2);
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

PcsReducer::Report PcsReducer::reduce(const ABuffer& abuffer, std::uint32_t max_count, float eps,
                                      std::vector<glm::uvec2>& out, std::span<const glm::uvec3> self_triangles)
{
    Report report;
    const bool self = !self_triangles.empty();
    const std::uint32_t n = std::min(max_count, abuffer.capacity());
    // Most pairs n fragments can form: floor(n/2) * ceil(n/2) across two
    // objects, n(n-1)/2 within one.
    const std::uint64_t most = self ? static_cast<std::uint64_t>(n) * (n > 0 ? n - 1 : 0) / 2
                                    : static_cast<std::uint64_t>(n / 2) * ((n + 1) / 2);
    if (self) {
        if (self_triangles.size() > index_capacity_) {
            index_capacity_ = std::max(self_triangles.size(), 2 * index_capacity_);
            indices_ = make_buffer("abcd self-collision indices");
            glNamedBufferStorage(indices_.id(), static_cast<GLsizeiptr>(index_capacity_ * sizeof(glm::uvec3)),
                                 nullptr, GL_DYNAMIC_STORAGE_BIT);
        }
        glNamedBufferSubData(indices_.id(), 0, static_cast<GLsizeiptr>(self_triangles.size_bytes()),
                             self_triangles.data());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, indices_.id());
    }
    const Variant& variant = most > static_cast<std::uint64_t>(small_.per_round) ? large_ : small_;
    report.per_round = variant.per_round;
    report.rounds = static_cast<int>(std::max<std::uint64_t>(1, (most + variant.per_round - 1) / variant.per_round));

    const GLuint program = variant.program.id();
    glProgramUniform1i(program, uniform(program, "u_width"), abuffer.width());
    glProgramUniform1i(program, uniform(program, "u_samples"), abuffer.samples());
    glProgramUniform1ui(program, uniform(program, "u_capacity"), abuffer.capacity());
    glProgramUniform1f(program, uniform(program, "u_eps"), eps);
    glProgramUniform1i(program, uniform(program, "u_self"), self ? 1 : 0);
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
            glNamedBufferStorage(feedback_.id(), static_cast<GLsizeiptr>(capacity_ * sizeof(glm::uvec2)),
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
        glNamedBufferStorage(feedback_.id(), static_cast<GLsizeiptr>(capacity_ * sizeof(glm::uvec2)),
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
        glGetNamedBufferSubData(feedback_.id(), 0, static_cast<GLsizeiptr>(written * sizeof(glm::uvec2)),
                                out.data() + start);
    check_errors("PCS reduction");
    return report;
}

} // namespace abcd::detail
