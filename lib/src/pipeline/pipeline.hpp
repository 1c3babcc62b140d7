// The pipeline behind Detector and World: each query's broad phase and
// views, their cells packed into shared A-buffers (partition), surface
// buffering and PCS reduction per A-buffer, the narrow phase per query.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "abcd/options.hpp"
#include "abcd/result.hpp"
#include "gl/gl.hpp"
#include "pipeline/abuffer.hpp"
#include "pipeline/broadphase.hpp"
#include "pipeline/partition.hpp"
#include "pipeline/pcs.hpp"
#include "pipeline/posed_mesh.hpp"

namespace abcd::detail {

/// One collision query: two posed meshes, or (self) one mesh against
/// itself, given as both.
struct Query {
    std::span<const glm::uvec3> triangles_a;
    std::span<const glm::dvec3> world_a;
    Aabb box_a;
    std::span<const glm::uvec3> triangles_b;
    std::span<const glm::dvec3> world_b;
    Aabb box_b;
    bool self = false;
    /// Stats::bytes_copied of this query alone: what posing its meshes for
    /// it copied (a Detector's); 0 where they are posed for many (a World
    /// frame's objects, the Caller's).
    std::uint64_t bytes_copied = 0;

    static Query between(const PosedMesh& a, const PosedMesh& b)
    {
        return {a.triangles.span(), a.world, a.box, b.triangles.span(), b.world, b.box, false};
    }
    static Query self_of(const PosedMesh& mesh)
    {
        return {mesh.triangles.span(), mesh.world, mesh.box, mesh.triangles.span(), mesh.world, mesh.box, true};
    }
};

/// What the caller of a run did before it, for the run's Stats, which
/// Pipeline::run assembles in one place from these and its stages' parts.
struct Caller {
    std::chrono::steady_clock::time_point start;  ///< the public call's start: Stats::total_ms counts from here
    std::uint64_t bytes_copied = 0;               ///< posing shared by the queries (a World frame's objects)
    std::uint64_t queries_skipped = 0;            ///< queries not run (Options::max_queries)
    double broadphase_ms = 0.0;                   ///< the caller's own broad phase (a World's sweep over the boxes)
};

class Pipeline {
public:
    Pipeline();

    struct Run {
        std::vector<Result> results;  ///< results[i] answers queries[i]
        Stats totals;                 ///< all the work, the caller's included, shared A-buffers counted once
        bool stopped = false;         ///< on_result said stop: later queries were not run
    };

    /// Called with each query's result that has pairs, as soon as its narrow
    /// phase is done (queries in order, a batch at a time); false stops the
    /// run there.
    using ResultCallback = std::function<bool(std::size_t query, const Result& result)>;

    /// Runs every query with the same options. Every view of every query's
    /// ROI becomes a cell; the cells are packed into A-buffers of at most
    /// options.abuffer_side pixels a side, each rendered and reduced once.
    /// A query's stats hold its own sizes and the passes and GPU times of the
    /// A-buffers its cells were in (shared with the other queries there),
    /// and the whole call's total_ms; the totals add the caller's part.
    Run run(std::span<const Query> queries, const Options& options, const Caller& caller,
            const ResultCallback& on_result = {});

    /// K, stencil routing's samples a pixel per pass on this context
    /// (Stats::samples), whichever A-buffer runs.
    int samples() const { return samples_; }

private:
    struct CellJob;
    struct Work;

    /// The A-buffer of the kind asked for, built on first use and again when
    /// the kind changes (the other's storage given back).
    ABuffer& abuffer(ABufferKind kind);
    void add_cells(std::size_t query, const Query& q, const Options& options, Stats& stats, Result& result, Work& work);
    void render_prepared(const Options& options, Work& work);
    void render(const ABufferLayout& layout, const Options& options, Work& work);
    void split(const ABufferLayout& layout, const Options& options, Work& work);
    void skip(const ABufferLayout& layout, double least, double memory, Work& work);
    void gather(const ABufferLayout& layout, const Work& work);
    std::optional<SurfaceReport> render_surface(const ABufferLayout& layout, const Options& options, double memory);
    void distribute(const ABufferLayout& layout, const SurfaceReport& surface, const PcsReducer::Report& reduction,
                    const Stats& times, Work& work);

    int samples_ = 0;
    std::unique_ptr<ABuffer> abuffer_;
    PcsReducer reducer_;
    GlQuery timers_[3];
    // Scratch of one render, kept for its storage.
    std::vector<Cell> cells_;
    std::vector<CellPairing> pairings_;
    std::vector<SurfaceVertex> vertices_;
    std::vector<glm::uvec3> pcs_;
};

}  // namespace abcd::detail
