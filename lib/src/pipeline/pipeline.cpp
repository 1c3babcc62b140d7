#include "pipeline/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "gl/gl_state.hpp"
#include "gl/gpu_layout.hpp"
#include "pipeline/narrowphase.hpp"
#include "pipeline/resolution.hpp"

namespace abcd::detail {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// How Options::max_memory_mib is shared out (options.hpp says why).
struct MemoryBudget {
    double abuffer;   // bytes for one render's layers or lists
    std::size_t pcs;  // PCSs one reduction may return
    double prepared;  // bytes of triangles prepared for the GPU before a batch is rendered

    explicit MemoryBudget(const Options& options)
    {
        const double total = double(options.max_memory_mib) * 1024.0 * 1024.0;
        abuffer = total * 5.0 / 8.0;
        pcs = static_cast<std::size_t>(total / 8.0 / (3 * sizeof(std::uint32_t)));
        prepared = total / 8.0;
    }
};

// Resolution 0: the median longest edge of the triangles touching `roi`
// (none: no triangle there, or only points).
std::optional<double> median_edge(const Aabb& roi, const Query& query)
{
    std::vector<double> edges;
    auto collect = [&](std::span<const glm::uvec3> triangles, std::span<const glm::dvec3> world) {
        for (const auto& t : triangles) {
            const glm::dvec3 &p = world[t[0]], &q = world[t[1]], &r = world[t[2]];
            const glm::dvec3 lo = glm::min(p, glm::min(q, r)), hi = glm::max(p, glm::max(q, r));
            if (overlap(roi, {lo, hi}))
                edges.push_back(std::max({glm::length(q - p), glm::length(r - q), glm::length(p - r)}));
        }
    };
    collect(query.triangles_a, query.world_a);
    if (!query.self) collect(query.triangles_b, query.world_b);
    if (edges.empty()) return std::nullopt;
    std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
    const double median = edges[edges.size() / 2];
    if (median <= 0.0) return std::nullopt;
    return median;
}

double longest_side(const glm::dvec3& extent) { return std::max({extent.x, extent.y, extent.z}); }

// The size that sets a query's pixels: the ROI's longest side; for boxes
// that only touch (a ROI that is a point, a segment or a flat box) a
// millionth of the larger object, so that their contact still gets pixels
// that the objects' coordinates resolve.
double roi_scale(const Aabb& roi, const Aabb& box_a, const Aabb& box_b)
{
    const double side = longest_side(roi.extent());
    if (side > 0.0) return side;
    const double objects = 1e-6 * std::max(longest_side(box_a.extent()), longest_side(box_b.extent()));
    if (objects > 0.0) return objects;
    // Two single points: any pixel does; one that their coordinates resolve.
    return std::max({std::abs(roi.lo.x), std::abs(roi.lo.y), std::abs(roi.lo.z), 1e-300}) * 0x1p-40;
}

// Resolution 0's largest side: the pixel budget's.
int most_side(const Options& options)
{
    return std::min(static_cast<int>(std::sqrt(static_cast<double>(options.pixel_budget))), 4096);
}

// Fast mode's side at resolution 0: its hit ratio grows with the side, so
// never below the paper's 128, and finer where the median edge of the ROI's
// triangles would span fewer than edge_pixels pixels. Conservative stencil
// routing: that rule from 16 pixels up.
constexpr int kFastLeastSide = 128, kLeastSide = 16;

// The resolution (cell side) of a view whose box around the ROI has
// `longest` as its longest side. pixel_size and resolution 0 ask for a size
// of pixel, not of cell: a skew view's box is larger than the ROI and gets
// more pixels. Conservative mode at resolution 0 prices each side instead
// (SideChooser).
int resolution_for(const Options& options, double longest, std::optional<double> median)
{
    if (options.pixel_size) return static_cast<int>(std::clamp(std::ceil(longest / *options.pixel_size), 1.0, 4096.0));
    if (options.resolution > 0) return options.resolution;
    const int most = most_side(options);
    if (!median) return most;
    const int least = options.mode == Mode::Fast ? kFastLeastSide : kLeastSide;
    return std::clamp(static_cast<int>(std::ceil(options.edge_pixels * longest / *median)), std::min(least, most),
                      most);
}

// Conservative mode at resolution 0: the side the cost model prices lowest
// for the view of `roi` along `basis`.
int cheapest_side(const Query& q, const Aabb& roi, double scale, const Basis& basis, const Options& options)
{
    SideChooser chooser(roi, scale, basis, most_side(options));
    chooser.add(q.world_a, q.triangles_a);
    if (!q.self) chooser.add(q.world_b, q.triangles_b);
    return chooser.cheapest();
}

}  // namespace

/// One view of one query's ROI, with its triangles ready for the GPU.
struct Pipeline::CellJob {
    std::size_t query;
    View view;
    float eps;
    std::span<const glm::uvec3> self_triangles;  ///< self-collision: the object's triangles
    std::vector<SurfaceVertex> vertices;
    std::size_t triangles_a, triangles_b;  ///< the bounds of the IDs that come back
};

/// A run's state between its steps.
struct Pipeline::Work {
    std::vector<CellJob> jobs;                      ///< cells prepared and not yet rendered
    double prepared_bytes = 0.0;                    ///< their vertices' size
    std::vector<Stats> shared;                      ///< per query: the A-buffer work its cells were in
    std::vector<std::vector<std::uint64_t>> found;  ///< per query: its PCSs (pcs_key), sorted and distinct
    Stats abuffers;                                 ///< every A-buffer's work, once
};

Pipeline::Pipeline() : samples_(stencil_samples())
{
    for (auto& timer : timers_) timer = make_gl_query(GL_TIMESTAMP);
}

ABuffer& Pipeline::abuffer(ABufferKind kind)
{
    if (!abuffer_ || abuffer_->kind() != kind) {
        abuffer_.reset();
        abuffer_ = ABuffer::make(kind);
    }
    return *abuffer_;
}

Pipeline::Run Pipeline::run(std::span<const Query> queries, const Options& options, const Caller& caller,
                            const ResultCallback& on_result)
{
    // The timer queries are read to client memory (no query buffer).
    set_stage_defaults();
    const MemoryBudget budget(options);
    Work work;
    work.shared.resize(queries.size());
    work.found.resize(queries.size());
    std::vector<Stats> own(queries.size());  // each query's sizes and CPU times

    Run run;
    run.results.resize(queries.size());
    // A query's stats: its own sizes and times and its share of the
    // A-buffers (complete once its narrow phase is done).
    const auto query_stats = [&](std::size_t i) {
        own[i].samples = samples();
        own[i].bytes_copied = queries[i].bytes_copied;
        Stats stats = own[i];
        stats.add(work.shared[i]);
        return stats;
    };
    // The narrow phase of every query whose cells are all rendered, its
    // PCSs freed then: a frame's PCSs never pile up beyond a batch's.
    std::size_t narrowed = 0;
    const auto narrow_up_to = [&](std::size_t end) {
        for (; narrowed < end; ++narrowed) {
            const std::size_t i = narrowed;
            const Query& q = queries[i];
            Result& result = run.results[i];
            const auto narrow_start = Clock::now();
            own[i].pcs_unique = narrow_phase(work.found[i], q.world_a, q.triangles_a, q.world_b, q.triangles_b,
                                             {options.first_contact, options.normals}, result);
            std::vector<std::uint64_t>().swap(work.found[i]);
            own[i].collisions = result.pairs.size();
            own[i].narrowphase_ms = ms_since(narrow_start);
            // The callback sees the query's stats as they stand, total_ms
            // the frame's time so far; the Frame's are final.
            result.stats = query_stats(i);
            result.stats.total_ms = ms_since(caller.start);
            if (on_result && !result.pairs.empty() && !on_result(i, result)) {
                run.stopped = true;
                return;
            }
        }
    };

    // Cells for a batch of queries whose prepared triangles fit their memory
    // share, then the A-buffers that hold them, then those queries' narrow
    // phase.
    for (std::size_t i = 0; i < queries.size(); ++i) {
        const auto query_start = Clock::now();
        add_cells(i, queries[i], options, own[i], run.results[i], work);
        own[i].broadphase_ms = ms_since(query_start);
        if (work.prepared_bytes > budget.prepared) {
            render_prepared(options, work);
            narrow_up_to(i + 1);
            if (run.stopped) break;
        }
    }
    if (!run.stopped) {
        render_prepared(options, work);
        narrow_up_to(queries.size());
    }

    // The totals from every A-buffer once, every query's own and the
    // caller's part; each query's stats again, final.
    Stats& totals = run.totals;
    totals.samples = samples();
    totals.bytes_copied = caller.bytes_copied;
    totals.queries_skipped = caller.queries_skipped;
    totals.broadphase_ms = caller.broadphase_ms;
    totals.add(work.abuffers);
    for (std::size_t i = 0; i < queries.size(); ++i) {
        run.results[i].stats = query_stats(i);
        totals.add(own[i]);
    }
    totals.total_ms = ms_since(caller.start);
    for (Result& result : run.results) result.stats.total_ms = totals.total_ms;
    return run;
}

// Broad phase of one query: the ROI is where the world boxes overlap (for
// self-collision, the object's own box), then a cell per view.
void Pipeline::add_cells(std::size_t query, const Query& q, const Options& options, Stats& stats, Result& result,
                         Work& work)
{
    const auto roi0 = overlap(q.box_a, q.box_b);
    if (!roi0) return;
    result.roi = BoundingBox{roi0->lo, roi0->hi};
    const bool conservative = options.mode == Mode::Conservative;
    const double scale = roi_scale(*roi0, q.box_a, q.box_b);
    const bool automatic = options.resolution == 0 && !options.pixel_size;
    // Only where the cost model fits the A-buffer's costs (prices_sides).
    const bool priced = automatic && conservative && abuffer(options.abuffer).prices_sides();
    const std::vector<Basis> bases = view_bases(*roi0, options.axis, options.views);
    const std::optional<double> median = automatic && !priced ? median_edge(*roi0, q) : std::nullopt;
    const int resolution =
        priced ? cheapest_side(q, *roi0, scale, bases.front(), options) : resolution_for(options, scale, median);
    stats.resolution = resolution;
    const double pixel0 = scale / resolution;
    const double eps = options.eps.value_or(conservative ? 1e-4 * pixel0 * resolution : pixel0);
    // Where two triangles meet lies in both boxes, so roi0 holds every
    // intersection; a pixel's margin keeps fragments whose interval reaches
    // just past its sides. Not eps: a large eps would coarsen the pixels.
    const Aabb roi = roi0->grown(pixel0);
    stats.eps = eps;
    for (const Basis& basis : bases) {
        // For an axis view the box is roi0 itself, and the side `resolution`.
        const int side = priced
                             ? (&basis == &bases.front() ? resolution : cheapest_side(q, *roi0, scale, basis, options))
                             : resolution_for(options, std::max(scale, longest_side(extent_in(*roi0, basis))), median);
        const View view = make_view(roi, side, basis);
        // The GPU compares depths in pixels.
        CellJob job{query,
                    view,
                    static_cast<float>(eps / view.pixel),
                    q.self ? q.triangles_a : std::span<const glm::uvec3>{},
                    {},
                    q.triangles_a.size(),
                    q.triangles_b.size()};
        const std::size_t in_a = append_surface(q.world_a, q.triangles_a, roi, job.view, 0, job.vertices);
        const std::size_t in_b =
            q.self ? in_a : append_surface(q.world_b, q.triangles_b, roi, job.view, kObjectBit, job.vertices);
        // No triangle of one mesh reaches into the ROI: nothing can collide.
        if (in_a == 0 || in_b == 0 || (q.self && in_a < 2)) break;
        const View& v = job.view;
        result.cells.push_back({v.origin, v.basis.u, v.basis.v, v.basis.w, v.pixel, v.width, v.height, v.depth});
        if (stats.views++ == 0) {
            stats.point_sampled = !conservative;
            stats.triangles_rendered = q.self ? in_a : in_a + in_b;
            stats.width = job.view.width;
            stats.height = job.view.height;
            stats.axis = job.view.axis();
            stats.pixel_size = job.view.pixel;
        }
        work.prepared_bytes += double(job.vertices.size() * sizeof(SurfaceVertex));
        work.jobs.push_back(std::move(job));
    }
}

// The prepared cells packed into A-buffers, each rendered and reduced.
void Pipeline::render_prepared(const Options& options, Work& work)
{
    std::vector<glm::ivec2> sizes;
    for (const CellJob& job : work.jobs) sizes.emplace_back(job.view.width, job.view.height);
    for (const ABufferLayout& layout : partition(sizes, options.abuffer_side)) render(layout, options, work);
    work.jobs.clear();
    work.prepared_bytes = 0.0;
}

// One A-buffer: surface buffering and PCS reduction of the cells in
// `layout` (indices into work.jobs), their PCSs given to their queries.
void Pipeline::render(const ABufferLayout& layout, const Options& options, Work& work)
{
    const MemoryBudget budget(options);
    std::size_t triangles = 0;
    for (const std::size_t c : layout.cells) triangles += work.jobs[c].vertices.size() / 3;
    const double least =
        double(abuffer(options.abuffer).least_bytes(layout.width, layout.height, triangles, layout.cells.size()));
    if (least > budget.abuffer) {
        if (layout.cells.size() > 1) return split(layout, options, work);
        return skip(layout, least, budget.abuffer, work);
    }

    gather(layout, work);
    const auto start = Clock::now();
    if (options.gpu_timings) glQueryCounter(timers_[0].id(), GL_TIMESTAMP);
    const std::optional<SurfaceReport> surface = render_surface(layout, options, budget.abuffer);
    if (options.gpu_timings) glQueryCounter(timers_[1].id(), GL_TIMESTAMP);
    // Memory, not the pass bound, ran out for this many cells.
    if (!surface) return split(layout, options, work);
    if (surface->overflowed_pixels > 0)
        log(LogLevel::Warning, std::to_string(surface->overflowed_pixels) +
                                   " pixels lost fragments (max_passes or max_memory_mib reached): some PCSs may "
                                   "be missed");

    pcs_.clear();
    const auto reduction =
        reducer_.reduce(*abuffer_, surface->max_depth_complexity, pairings_, options.reduction, pcs_, budget.pcs);
    if (reduction.dropped > 0)
        log(LogLevel::Warning, "the PCS buffer reached its share of max_memory_mib (" + std::to_string(budget.pcs) +
                                   " PCSs): " + std::to_string(reduction.dropped) +
                                   (options.reduction == Reduction::Compute ? " or more" : "") +
                                   " PCSs dropped, some pairs may be missed");
    Stats times;
    if (options.gpu_timings) {
        glQueryCounter(timers_[2].id(), GL_TIMESTAMP);
        GLuint64 t[3] = {0, 0, 0};
        for (int i = 0; i < 3; ++i) glGetQueryObjectui64v(timers_[i].id(), GL_QUERY_RESULT, &t[i]);
        times.gpu_surface_ms = static_cast<double>(t[1] - t[0]) * 1e-6;
        times.gpu_pcs_ms = static_cast<double>(t[2] - t[1]) * 1e-6;
    }
    times.gpu_wall_ms = ms_since(start);
    distribute(layout, *surface, reduction, times, work);
}

// Half of the cells at a time need less memory.
void Pipeline::split(const ABufferLayout& layout, const Options& options, Work& work)
{
    const std::span<const std::size_t> cells = layout.cells;
    const std::size_t half = cells.size() / 2;
    for (const auto part : {cells.first(half), cells.subspan(half)}) {
        std::vector<glm::ivec2> sizes;
        for (const std::size_t c : part) sizes.emplace_back(work.jobs[c].view.width, work.jobs[c].view.height);
        for (ABufferLayout piece : partition(sizes, std::max(layout.width, layout.height))) {
            for (std::size_t& c : piece.cells) c = part[c];
            render(piece, options, work);
        }
    }
}

// A single cell whose first layer or list header alone passes the budget.
void Pipeline::skip(const ABufferLayout& layout, double least, double memory, Work& work)
{
    work.shared[work.jobs[layout.cells[0]].query].cells_skipped += 1;
    work.abuffers.cells_skipped += 1;
    log(LogLevel::Warning, "a " + std::to_string(layout.width) + "x" + std::to_string(layout.height) + " cell needs " +
                               std::to_string(static_cast<long long>(least / (1024 * 1024))) +
                               " MiB before its first fragment, more than max_memory_mib's A-buffer share (" +
                               std::to_string(static_cast<long long>(memory / (1024 * 1024))) +
                               " MiB): not rendered, its pairs are missed");
}

// The layout's cells, pairings and vertices as the GPU stages take them.
void Pipeline::gather(const ABufferLayout& layout, const Work& work)
{
    cells_.clear();
    pairings_.clear();
    vertices_.clear();
    for (std::size_t k = 0; k < layout.cells.size(); ++k) {
        const CellJob& job = work.jobs[layout.cells[k]];
        cells_.push_back({layout.corners[k].x, layout.corners[k].y, job.view});
        pairings_.push_back({job.eps, job.self_triangles});
        for (SurfaceVertex v : job.vertices) {
            v.cell = static_cast<std::uint32_t>(k);
            vertices_.push_back(v);
        }
    }
}

// Surface buffering of the gathered cells, within `memory` bytes; nullopt
// when those bytes, not the pass bound, cost fragments and the layout has
// cells to split.
std::optional<SurfaceReport> Pipeline::render_surface(const ABufferLayout& layout, const Options& options,
                                                      double memory)
{
    const bool many = layout.cells.size() > 1;
    const RenderBounds bounds{memory, options.max_passes, many};
    SurfaceReport surface = abuffer(options.abuffer)
                                .render(cells_, layout.width, layout.height, vertices_, options.slope_aware,
                                        options.mode == Mode::Conservative, bounds);
    if (surface.short_of_memory && many) return std::nullopt;
    return surface;
}

// Each PCS to its query; each query's cells' sizes, and the A-buffer's
// passes, drops and times once per query that had a cell in it.
void Pipeline::distribute(const ABufferLayout& layout, const SurfaceReport& surface,
                          const PcsReducer::Report& reduction, const Stats& times, Work& work)
{
    for (const glm::uvec3& pcs : pcs_) {
        // The narrow phase indexes the meshes with these: a GPU that returned
        // garbage must not make it read out of bounds.
        if (pcs.x >= layout.cells.size() || pcs.y >= work.jobs[layout.cells[pcs.x]].triangles_a ||
            pcs.z >= work.jobs[layout.cells[pcs.x]].triangles_b)
            throw Error("internal error: the GPU returned a PCS (cell " + std::to_string(pcs.x) + ", triangles " +
                        std::to_string(pcs.y) + ", " + std::to_string(pcs.z) + ") outside the query");
        const std::size_t query = work.jobs[layout.cells[pcs.x]].query;
        work.found[query].push_back(pcs_key(pcs.y, pcs.z));
        work.shared[query].pcs += 1;
    }

    Stats once = times;
    once.abuffers = 1;
    once.passes = surface.passes;
    once.pcs_dropped = reduction.dropped;
    once.feedback_regrows = reduction.regrows;
    std::vector<std::size_t> seen;
    for (std::size_t k = 0; k < layout.cells.size(); ++k) {
        const std::size_t query = work.jobs[layout.cells[k]].query;
        const SurfaceReport::CellReport& cell = surface.cells[k];
        Stats& stats = work.shared[query];
        stats.fragments += cell.fragments;
        stats.fragments_captured += cell.fragments_captured;
        stats.max_depth_complexity = std::max(stats.max_depth_complexity, cell.max_depth_complexity);
        stats.overflowed_pixels += cell.overflowed_pixels;
        if (std::find(seen.begin(), seen.end(), query) != seen.end()) continue;
        seen.push_back(query);
        sort_unique(work.found[query]);  // only distinct pairs are kept from render to render
        stats.add(once);
    }

    Stats whole = once;
    whole.width = layout.width;
    whole.height = layout.height;
    whole.fragments = surface.fragments;
    whole.fragments_captured = surface.fragments_captured;
    whole.max_depth_complexity = surface.max_depth_complexity;
    whole.overflowed_pixels = surface.overflowed_pixels;
    whole.pcs = reduction.pcs;
    work.abuffers.add(whole);
}

}  // namespace abcd::detail
