// The pipeline behind Detector and World: each query's broad phase and
// views, their cells packed into shared A-buffers (partition), surface
// buffering and PCS reduction per A-buffer, the narrow phase per query.
#pragma once

#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "abcd/detector.hpp"
#include "abuffer.hpp"
#include "fragment_lists.hpp"
#include "gl.hpp"
#include "pcs.hpp"

namespace abcd::detail {

/// One collision query: two meshes' triangles with their world-space
/// positions, or (self) one mesh against itself, given as both.
struct Task {
    std::span<const glm::uvec3> triangles_a;
    std::span<const glm::dvec3> world_a;
    std::span<const glm::uvec3> triangles_b;
    std::span<const glm::dvec3> world_b;
    bool self = false;
};

/// A mesh's triangles as packed 32-bit indices, the layout the stages read:
/// the caller's array itself when it is stored so, else one copy.
class PackedTriangles {
public:
    explicit PackedTriangles(const TriangleArray& triangles);
    std::span<const glm::uvec3> span() const { return view_; }
    std::size_t bytes_copied() const { return copy_.size() * sizeof(glm::uvec3); }

private:
    std::vector<glm::uvec3> copy_;
    std::span<const glm::uvec3> view_;
};

/// How Options::max_memory_mib is shared out (options.hpp says why).
struct MemoryBudget {
    double abuffer;            ///< bytes for one render's layers or lists
    std::size_t pcs;           ///< PCSs one reduction may return
    double prepared;           ///< bytes of triangles prepared for the GPU before a batch is rendered

    explicit MemoryBudget(const Options& options)
    {
        const double total = double(options.max_memory_mib) * 1024.0 * 1024.0;
        abuffer = total * 5.0 / 8.0;
        pcs = static_cast<std::size_t>(total / 8.0 / (3 * sizeof(std::uint32_t)));
        prepared = total / 8.0;
    }
};

/// `x` as printf's %g writes it, for messages.
std::string number(double x);

/// Throws abcd::Error unless `pose` is finite and affine.
void check_pose(const Pose& pose, const std::string& name);
/// The mesh's positions posed, in doubles. Throws abcd::Error naming `name`
/// and the vertex if one lies outside +-kMaxCoordinate.
std::vector<glm::dvec3> to_world(const PositionArray& positions, const Pose& pose, const std::string& name);

class Pipeline {
public:
    Pipeline();

    struct Run {
        std::vector<Result> results;  ///< results[i] answers tasks[i]
        Stats totals;                 ///< all the work, shared A-buffers counted once
    };

    /// Runs every task with the same options. Every view of every task's ROI
    /// becomes a cell; the cells are packed into A-buffers of at most
    /// options.abuffer_side pixels a side, each rendered and reduced once.
    /// A task's stats hold its own sizes and the passes and GPU times of the
    /// A-buffers its cells were in (shared with the other tasks there).
    Run run(std::span<const Task> tasks, const Options& options);

    int samples() const { return abuffer_.samples(); }

private:
    struct CellJob;
    void render(std::span<const std::size_t> cells, std::span<const glm::ivec2> corners, int width, int height,
                std::vector<CellJob>& jobs, const Options& options, Run& run,
                std::vector<std::vector<glm::uvec2>>& found);

    ABuffer abuffer_;
    FragmentLists lists_;
    PcsReducer reducer_;
    Query timers_[3];
    std::vector<SurfaceVertex> vertices_;
    std::vector<glm::uvec3> pcs_;
};

} // namespace abcd::detail
