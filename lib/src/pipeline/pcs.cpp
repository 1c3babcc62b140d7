#include "pipeline/pcs.hpp"

#include <algorithm>
#include <string>

#include "abcd/error.hpp"
#include "gl/gl_state.hpp"
#include "gl/gpu_layout.hpp"

namespace abcd::detail {

namespace {
// The index buffer is read as uint[3 * triangles], the output as uvec3s.
static_assert(sizeof(glm::uvec3) == 3 * sizeof(std::uint32_t));
constexpr std::size_t kInitialCapacity = 1 << 16;
// The geometry shader is built for two output limits: a large limit costs
// every invocation (llvmpipe: about 1.5x in the fast mode's shallow pixels),
// a small one costs deep pixels extra rounds (conservative mode: 1.6x). The
// deepest pixel picks the program.
constexpr int kSmallRound = 128;
constexpr int kLargeRound = 512;
// Deepest pixel the geometry-shader reduction takes (stencil routing holds
// 252 fragments a pixel at most; the lists, any number).
constexpr std::uint32_t kFeedbackDepth = 256;

}  // namespace

PcsReducer::PcsReducer()
{
    GLint max_vertices = 0, max_components = 0;
    glGetIntegerv(GL_MAX_GEOMETRY_OUTPUT_VERTICES, &max_vertices);
    glGetIntegerv(GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS, &max_components);
    // Each PCS is one uvec3 point: three components.
    most_per_round_ = std::min<int>(max_vertices, max_components / 3);
    if (most_per_round_ < kSmallRound)
        throw Error("the PCS reduction needs " + std::to_string(kSmallRound) +
                    " geometry-shader output vertices; GL_MAX_GEOMETRY_OUTPUT_VERTICES is " +
                    std::to_string(max_vertices));
    generated_ = make_gl_query(GL_PRIMITIVES_GENERATED);
    written_ = make_gl_query(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN);
    // The surfaceless default framebuffer is incomplete and draws into it
    // fail even under rasterizer discard: an attachment-less one serves.
    framebuffer_ = make_framebuffer("abcd PCS reduction");
    glNamedFramebufferParameteri(framebuffer_.id(), GL_FRAMEBUFFER_DEFAULT_WIDTH, 1);
    glNamedFramebufferParameteri(framebuffer_.id(), GL_FRAMEBUFFER_DEFAULT_HEIGHT, 1);
    empty_array_ = make_vertex_array("abcd PCS points");
    check_errors("PCS reduction set-up");
}

PcsReducer::Report PcsReducer::reduce(const ABuffer& abuffer, std::uint32_t max_depth_complexity,
                                      std::span<const CellPairing> cells, Reduction reduction,
                                      std::vector<glm::uvec3>& out, std::size_t most_pcs)
{
    set_stage_defaults();
    most_pcs = std::clamp<std::size_t>(most_pcs, 1, kUnbounded);
    // Self-collision cells index their object's triangles in one buffer; the
    // views of one object share its copy.
    std::vector<gpu::Pairing> pairings;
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
    // At least one: the shader declares the buffer even when no cell reads it.
    indices_.reserve(std::max<std::size_t>(indices.size(), 1));
    if (!indices.empty())
        glNamedBufferSubData(indices_.id(), 0, static_cast<GLsizeiptr>(indices.size() * sizeof(glm::uvec3)),
                             indices.data());
    pairings_.reserve(pairings.size());
    glNamedBufferSubData(pairings_.id(), 0, static_cast<GLsizeiptr>(pairings.size() * sizeof(gpu::Pairing)),
                         pairings.data());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kIndices, indices_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kPairings, pairings_.id());

    Report report;
    // The fragments the deepest pixel holds. The geometry shader pairs a
    // pixel's fragments in one invocation, which llvmpipe cuts short past
    // 65535 loop iterations: stencil routing's 252 fragments a pixel at most
    // fit, deeper lists go to the compute shader.
    const std::uint64_t n = std::min(max_depth_complexity, abuffer.source().pixel_capacity);
    if (reduction == Reduction::Compute || n > kFeedbackDepth) {
        report = reduce_by_compute(abuffer, max_depth_complexity, out, most_pcs);
        report.by_compute = true;
    } else {
        // Most pairs the deepest pixel can form (pcs_pairs.glsl's most_pairs).
        const std::uint64_t most = self ? n * (n > 0 ? n - 1 : 0) / 2 : (n / 2) * ((n + 1) / 2);
        report = reduce_by_feedback(abuffer, most, out, most_pcs);
    }
    check_errors("PCS reduction");
    return report;
}

PcsReducer::Report PcsReducer::reduce_by_feedback(const ABuffer& abuffer, std::uint64_t most,
                                                  std::vector<glm::uvec3>& out, std::size_t most_pcs)
{
    Report report;
    report.per_round =
        most > static_cast<std::uint64_t>(kSmallRound) ? std::min(most_per_round_, kLargeRound) : kSmallRound;
    report.rounds = static_cast<int>(std::max<std::uint64_t>(1, (most + report.per_round - 1) / report.per_round));
    const GLuint program =
        programs_
            .get("abcd PCS reduction (transform feedback)", {"pcs_reduce.vert", "pcs_reduce.geom"},
                 abuffer.read_defines() + "#define PCS_PER_ROUND " + std::to_string(report.per_round) + "\n")
            .id();
    abuffer.bind_for_reading(program);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer_.id());
    glBindVertexArray(empty_array_.id());
    glUseProgram(program);
    glEnable(GL_RASTERIZER_DISCARD);

    const FragmentSource source = abuffer.source();
    const GLsizei points = source.width * source.height;
    GLuint64 generated = 0, written = 0;
    feedback_.reserve(std::min(kInitialCapacity, most_pcs), most_pcs);
    for (;;) {
        glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, gpu::kFeedbackBuffer, feedback_.id());
        glBeginQuery(GL_PRIMITIVES_GENERATED, generated_.id());
        glBeginQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN, written_.id());
        glBeginTransformFeedback(GL_POINTS);
        glDrawArraysInstanced(GL_POINTS, 0, points, report.rounds);
        glEndTransformFeedback();
        glEndQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN);
        glEndQuery(GL_PRIMITIVES_GENERATED);
        glGetQueryObjectui64v(generated_.id(), GL_QUERY_RESULT, &generated);
        glGetQueryObjectui64v(written_.id(), GL_QUERY_RESULT, &written);
        if (generated <= feedback_.capacity()) break;
        // A full buffer drops the rest silently in GL: grow it and run
        // again, or at the bound keep what fits and count the rest.
        if (feedback_.capacity() >= most_pcs) {
            report.dropped = generated - written;
            break;
        }
        ++report.regrows;
        feedback_.reserve(static_cast<std::size_t>(generated), most_pcs);
    }
    glDisable(GL_RASTERIZER_DISCARD);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, gpu::kFeedbackBuffer, 0);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    if (written != generated && written != feedback_.capacity())
        throw Error("transform feedback wrote " + std::to_string(written) + " of " + std::to_string(generated) +
                    " PCSs into a buffer that holds them all");

    report.pcs = written;
    const std::size_t start = out.size();
    out.resize(start + written);
    if (written > 0)
        glGetNamedBufferSubData(feedback_.id(), 0, static_cast<GLsizeiptr>(written * sizeof(glm::uvec3)),
                                out.data() + start);
    return report;
}

PcsReducer::Report PcsReducer::reduce_by_compute(const ABuffer& abuffer, std::uint32_t max_depth_complexity,
                                                 std::vector<glm::uvec3>& out, std::size_t most_pcs)
{
    Report report;
    report.rounds = 1;
    const GLuint program =
        programs_.get("abcd PCS reduction (compute)", {"pcs_reduce.comp"}, abuffer.read_defines()).id();
    const GLuint zeros[2] = {0, 0};
    constexpr GLsizeiptr kHeader = 2 * sizeof(std::uint32_t);  // pcs_count, pcs_cut
    std::uint32_t header[2] = {0, 0};
    appended_.reserve(std::min(kInitialCapacity, most_pcs), most_pcs);
    for (;;) {
        glClearNamedBufferSubData(appended_.id(), GL_RG32UI, 0, kHeader, GL_RG_INTEGER, GL_UNSIGNED_INT, zeros);
        glProgramUniform1ui(program, uniform(program, "u_pcs_capacity"), static_cast<GLuint>(appended_.capacity()));
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kPcs, appended_.id());
        abuffer.dispatch_reduction(program, max_depth_complexity);
        glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
        glGetNamedBufferSubData(appended_.id(), 0, kHeader, header);
        if (header[1] == 0) break;
        // Invocations stopped at a full buffer: how many PCSs they had left is
        // not known, only that each had one more at least (four are counted),
        // and the reduction runs again in a buffer grown by the one policy;
        // at the bound what fits is kept and the cut counted.
        if (appended_.capacity() >= most_pcs) {
            report.dropped = header[1];
            break;
        }
        ++report.regrows;
        appended_.reserve(appended_.capacity() + 4 * std::size_t(header[1]), most_pcs);
    }
    const std::uint32_t written = std::min<std::uint32_t>(header[0], static_cast<std::uint32_t>(appended_.capacity()));
    report.pcs = written;
    const std::size_t start = out.size();
    out.resize(start + written);
    if (written > 0)
        glGetNamedBufferSubData(appended_.id(), kHeader, static_cast<GLsizeiptr>(written * sizeof(glm::uvec3)),
                                out.data() + start);
    return report;
}

}  // namespace abcd::detail
