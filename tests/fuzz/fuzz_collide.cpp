// libFuzzer harness for conservative mode's promise: the bytes make two small
// meshes over one shared pool of vertices (so that they touch at shared
// vertices and edges, the cases image-space methods lose), at scales from
// 1e-6 to 1e6, and a setting (view, A-buffer, resolution). The pairs of a
// conservative query must be exactly those of the exact reference
// (tests/support/reference.hpp, CGAL's exact predicates) and the result complete;
// abcd::Error is the expected answer to a mesh it refuses (every triangle
// degenerate). Anything else is a finding: a mismatch aborts.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "abcd/context.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "reference.hpp"

namespace {

// Reads the input a byte at a time, zeros past its end.
struct Bytes {
    const std::uint8_t* data;
    std::size_t size, at = 0;
    std::uint8_t next() { return at < size ? data[at++] : 0; }
};

abcd::Detector& detector()
{
    static abcd::Context context = abcd::Context::create();
    static abcd::Detector instance(context);
    return instance;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    Bytes in{data, size};
    abcd::Options options;
    options.mode = abcd::Mode::Conservative;
    constexpr std::array<abcd::Axis, 5> kAxes{abcd::Axis::Auto, abcd::Axis::X, abcd::Axis::Y, abcd::Axis::Z,
                                              abcd::Axis::Skew};
    const std::uint8_t view = in.next();
    options.axis = kAxes[view % kAxes.size()];
    options.views = (view / 5) % 2 ? 3 : 1;
    const std::uint8_t setting = in.next();
    constexpr std::array<int, 8> kResolutions{0, 1, 2, 3, 16, 64, 256, 1024};
    const bool stencil = setting & 1;
    options.abuffer = stencil ? abcd::ABufferKind::Stencil : abcd::ABufferKind::Lists;
    options.reduction = stencil ? abcd::Reduction::TransformFeedback : abcd::Reduction::Compute;
    options.resolution = kResolutions[(setting >> 1) % (stencil ? 6 : kResolutions.size())];

    // A pool of up to 8 vertices, each coordinate a signed byte times a
    // scale; then each mesh's triangles (1 to 4) as pool indices.
    const double scale = std::pow(10.0, static_cast<int>(in.next() % 13) - 6);
    const std::size_t pool = 3 + in.next() % 6;
    std::vector<glm::vec3> vertices;
    for (std::size_t v = 0; v < pool; ++v) {
        glm::vec3 p;
        for (int k = 0; k < 3; ++k) p[k] = static_cast<float>(static_cast<std::int8_t>(in.next()) * scale);
        vertices.push_back(p);
    }
    abcd::Mesh a, b;
    a.positions = b.positions = vertices;
    for (abcd::Mesh* m : {&a, &b}) {
        const int triangles = 1 + in.next() % 4;
        for (int t = 0; t < triangles; ++t)
            m->triangles.push_back({in.next() % pool, in.next() % pool, in.next() % pool});
    }
    abcd::Result result;
    try {
        result = detector().collide(a, abcd::Pose(1.0), b, abcd::Pose(1.0), options);
    } catch (const abcd::Error&) {
        return 0;
    }
    const auto truth = abcd::test::exact_pairs(a, abcd::Pose(1.0), b, abcd::Pose(1.0));
    if (result.pairs != truth || !result.stats.complete()) {
        std::fprintf(stderr, "fuzz_collide: %zu pairs found, %zu exact, complete %d\n", result.pairs.size(),
                     truth.size(), int(result.stats.complete()));
        std::abort();
    }
    return 0;
}
