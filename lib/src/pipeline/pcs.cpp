#include "pipeline/pcs.hpp"

#include <algorithm>
#include <bit>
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
// Deepest pixel the geometry-shader reduction takes from fragment lists.
constexpr std::uint32_t kFeedbackDepth = 256;

std::string source_defines(const FragmentSource& source)
{
    return "#define ABUFFER_LISTS " + std::to_string(source.lists ? 1 : 0) + "\n";
}

// `per_pixel`: the program opens pixels (abuffer_read.glsl's open_pixel), so
// it reads the width and the capacity; the compute shader over lists sweeps
// slots instead (u_slots).
void set_source_uniforms(GLuint program, const FragmentSource& source, bool per_pixel)
{
    if (per_pixel) {
        glProgramUniform1i(program, uniform(program, "u_width"), source.width);
        glProgramUniform1ui(program, uniform(program, "u_capacity"), source.capacity);
    }
    if (!source.lists) glProgramUniform1i(program, uniform(program, "u_samples"), source.samples);
}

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

PcsReducer::Report PcsReducer::reduce(const FragmentSource& source, std::uint32_t max_depth_complexity,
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
    const std::size_t index_need = std::max<std::size_t>(indices.size(), 1);
    if (index_need > index_capacity_) {
        index_capacity_ = std::max(index_need, 2 * index_capacity_);
        indices_ = make_buffer("abcd self-collision indices");
        glNamedBufferStorage(indices_.id(), static_cast<GLsizeiptr>(index_capacity_ * sizeof(glm::uvec3)), nullptr,
                             GL_DYNAMIC_STORAGE_BIT);
    }
    if (!indices.empty())
        glNamedBufferSubData(indices_.id(), 0, static_cast<GLsizeiptr>(indices.size() * sizeof(glm::uvec3)),
                             indices.data());
    if (pairings.size() > pairing_capacity_) {
        pairing_capacity_ = std::max(pairings.size(), 2 * pairing_capacity_);
        pairings_ = make_buffer("abcd cell pairings");
        glNamedBufferStorage(pairings_.id(), static_cast<GLsizeiptr>(pairing_capacity_ * sizeof(gpu::Pairing)), nullptr,
                             GL_DYNAMIC_STORAGE_BIT);
    }
    glNamedBufferSubData(pairings_.id(), 0, static_cast<GLsizeiptr>(pairings.size() * sizeof(gpu::Pairing)),
                         pairings.data());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kIndices, indices_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kPairings, pairings_.id());

    Report report;
    // The geometry shader pairs a pixel's fragments in one invocation, which
    // llvmpipe cuts short past 65535 loop iterations: stencil routing's 252
    // fragments a pixel at most fit, deeper lists go to the compute shader.
    if (reduction == Reduction::Compute || (source.lists && max_depth_complexity > kFeedbackDepth)) {
        report = reduce_by_compute(source, max_depth_complexity, out, most_pcs);
        report.by_compute = true;
    } else {
        // Most pairs the deepest pixel can form (pcs_pairs.glsl's most_pairs).
        const std::uint64_t n = source.lists ? max_depth_complexity : std::min(max_depth_complexity, source.capacity);
        const std::uint64_t most = self ? n * (n > 0 ? n - 1 : 0) / 2 : (n / 2) * ((n + 1) / 2);
        report = reduce_by_feedback(source, most, out, most_pcs);
    }
    check_errors("PCS reduction");
    return report;
}

PcsReducer::Report PcsReducer::reduce_by_feedback(const FragmentSource& source, std::uint64_t most,
                                                  std::vector<glm::uvec3>& out, std::size_t most_pcs)
{
    Report report;
    report.per_round =
        most > static_cast<std::uint64_t>(kSmallRound) ? std::min(most_per_round_, kLargeRound) : kSmallRound;
    report.rounds = static_cast<int>(std::max<std::uint64_t>(1, (most + report.per_round - 1) / report.per_round));
    const GLuint program =
        programs_
            .get("abcd PCS reduction (transform feedback)", {"pcs_reduce.vert", "pcs_reduce.geom"},
                 source_defines(source) + "#define PCS_PER_ROUND " + std::to_string(report.per_round) + "\n")
            .id();
    set_source_uniforms(program, source, true);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer_.id());
    glBindVertexArray(empty_array_.id());
    glUseProgram(program);
    glEnable(GL_RASTERIZER_DISCARD);

    const GLsizei points = source.width * source.height;
    GLuint64 generated = 0, written = 0;
    for (;;) {
        if (feedback_capacity_ == 0 || feedback_capacity_ > most_pcs) {
            feedback_capacity_ = std::min(kInitialCapacity, most_pcs);
            feedback_ = make_buffer("abcd PCS feedback");
            glNamedBufferStorage(feedback_.id(), static_cast<GLsizeiptr>(feedback_capacity_ * sizeof(glm::uvec3)),
                                 nullptr, 0);
        }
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
        if (generated <= feedback_capacity_) break;
        // A full buffer drops the rest silently in GL: grow it and run
        // again, or at the bound keep what fits and count the rest.
        if (feedback_capacity_ == most_pcs) {
            report.dropped = generated - written;
            break;
        }
        ++report.regrows;
        feedback_capacity_ = std::min(std::bit_ceil(static_cast<std::size_t>(generated)), most_pcs);
        feedback_ = make_buffer("abcd PCS feedback");
        glNamedBufferStorage(feedback_.id(), static_cast<GLsizeiptr>(feedback_capacity_ * sizeof(glm::uvec3)), nullptr,
                             0);
    }
    glDisable(GL_RASTERIZER_DISCARD);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, gpu::kFeedbackBuffer, 0);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    if (written != generated && written != feedback_capacity_)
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

PcsReducer::Report PcsReducer::reduce_by_compute(const FragmentSource& source, std::uint32_t max_depth_complexity,
                                                 std::vector<glm::uvec3>& out, std::size_t most_pcs)
{
    Report report;
    report.rounds = 1;
    const GLuint program =
        programs_.get("abcd PCS reduction (compute)", {"pcs_reduce.comp"}, source_defines(source)).id();
    set_source_uniforms(program, source, !source.lists);
    if (source.lists)
        glProgramUniform1ui(program, uniform(program, "u_slots"), source.capacity);
    else
        glProgramUniform1i(program, uniform(program, "u_height"), source.height);
    glUseProgram(program);
    const GLuint zeros[2] = {0, 0};
    constexpr GLsizeiptr kHeader = 2 * sizeof(std::uint32_t);  // pcs_count, pcs_cut
    std::uint32_t header[2] = {0, 0};
    for (;;) {
        if (appended_capacity_ == 0 || appended_capacity_ > most_pcs) {
            appended_capacity_ = std::min(kInitialCapacity, most_pcs);
            appended_ = make_buffer("abcd PCS output");
            glNamedBufferStorage(appended_.id(),
                                 static_cast<GLsizeiptr>(kHeader + appended_capacity_ * sizeof(glm::uvec3)), nullptr,
                                 GL_DYNAMIC_STORAGE_BIT);
        }
        glClearNamedBufferSubData(appended_.id(), GL_RG32UI, 0, kHeader, GL_RG_INTEGER, GL_UNSIGNED_INT, zeros);
        glProgramUniform1ui(program, uniform(program, "u_pcs_capacity"), static_cast<GLuint>(appended_capacity_));
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kPcs, appended_.id());
        if (source.lists) {
            // pcs_reduce.comp: 64 slots a workgroup, rows of 65535 workgroups,
            // and a layer per chunk of later fragments of the deepest pixel.
            const std::uint64_t groups = std::max<std::uint64_t>((source.capacity + 63) / 64, 1);
            const std::uint64_t columns = std::min<std::uint64_t>(groups, 65535);
            glDispatchCompute(
                static_cast<GLuint>(columns), static_cast<GLuint>((groups + columns - 1) / columns),
                std::max<GLuint>(1, (max_depth_complexity + gpu::kPcsReduceChunk - 1) / gpu::kPcsReduceChunk));
        } else {
            glDispatchCompute(static_cast<GLuint>((source.width + 7) / 8), static_cast<GLuint>(source.height), 1);
        }
        glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
        glGetNamedBufferSubData(appended_.id(), 0, kHeader, header);
        if (header[1] == 0) break;
        // Invocations stopped at a full buffer: how many PCSs they had left is
        // not known, so the buffer at least doubles, more the more were cut
        // (to its bound), and the reduction runs again; at the bound what
        // fits is kept and the cut counted.
        if (appended_capacity_ == most_pcs) {
            report.dropped = header[1];
            break;
        }
        ++report.regrows;
        appended_capacity_ = std::min(std::bit_ceil(2 * appended_capacity_ + 4 * std::size_t(header[1])), most_pcs);
        appended_ = make_buffer("abcd PCS output");
        glNamedBufferStorage(appended_.id(), static_cast<GLsizeiptr>(kHeader + appended_capacity_ * sizeof(glm::uvec3)),
                             nullptr, GL_DYNAMIC_STORAGE_BIT);
    }
    const std::uint32_t written = std::min<std::uint32_t>(header[0], static_cast<std::uint32_t>(appended_capacity_));
    report.pcs = written;
    const std::size_t start = out.size();
    out.resize(start + written);
    if (written > 0)
        glGetNamedBufferSubData(appended_.id(), kHeader, static_cast<GLsizeiptr>(written * sizeof(glm::uvec3)),
                                out.data() + start);
    return report;
}

}  // namespace abcd::detail
