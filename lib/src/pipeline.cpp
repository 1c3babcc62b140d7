#include "pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "broadphase.hpp"
#include "gpu_layout.hpp"
#include "narrowphase.hpp"
#include "partition.hpp"

namespace abcd::detail {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Resolution 0: the median longest edge of the triangles touching `roi`
// (none: no triangle there, or only points).
std::optional<double> median_edge(const Aabb& roi, const Task& task)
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
    collect(task.triangles_a, task.world_a);
    if (!task.self) collect(task.triangles_b, task.world_b);
    if (edges.empty()) return std::nullopt;
    std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
    const double median = edges[edges.size() / 2];
    if (median <= 0.0) return std::nullopt;
    return median;
}

double longest_side(const glm::dvec3& extent) { return std::max({extent.x, extent.y, extent.z}); }

// The size that sets a task's pixels: the ROI's longest side; for boxes that
// only touch (a ROI that is a point, a segment or a flat box) a millionth of
// the larger object, so that their contact still gets pixels that the
// objects' coordinates resolve.
double roi_scale(const Aabb& roi, const Aabb& box_a, const Aabb& box_b)
{
    const double side = longest_side(roi.extent());
    if (side > 0.0) return side;
    const double objects = 1e-6 * std::max(longest_side(box_a.extent()), longest_side(box_b.extent()));
    if (objects > 0.0) return objects;
    // Two single points: any pixel does; one that their coordinates resolve.
    return std::max({std::abs(roi.lo.x), std::abs(roi.lo.y), std::abs(roi.lo.z), 1e-300}) * 0x1p-40;
}

// The cell side of a view whose box around the ROI has `longest` as its
// longest side. pixel_size and resolution 0 ask for a size of pixel, not of
// cell: a skew view's box is larger than the ROI and gets more pixels.
int cell_side(const Options& options, double longest, std::optional<double> median)
{
    if (options.pixel_size) return static_cast<int>(std::clamp(std::ceil(longest / *options.pixel_size), 1.0, 4096.0));
    if (options.resolution > 0) return options.resolution;
    // Resolution 0: the median edge spans edge_pixels pixels, within the budget.
    const int most = static_cast<int>(std::sqrt(static_cast<double>(options.pixel_budget)));
    if (!median) return most;
    return std::clamp(static_cast<int>(std::ceil(options.edge_pixels * longest / *median)), 16, std::min(most, 4096));
}

} // namespace

std::string number(double x)
{
    char text[32];
    std::snprintf(text, sizeof text, "%g", x);
    return text;
}

void check_pose(const Pose& pose, const std::string& name)
{
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(pose[c][r])) throw InputError("pose of " + name + " is not finite");
    if (pose[0][3] != 0.0 || pose[1][3] != 0.0 || pose[2][3] != 0.0 || pose[3][3] != 1.0)
        throw InputError("pose of " + name + " is not affine (projective last row)");
}

PackedTriangles::PackedTriangles(const TriangleArray& triangles) : view_(triangles.packed())
{
    if (!view_.empty() || triangles.size() == 0) return;
    copy_.resize(triangles.size());
    for (std::size_t i = 0; i < copy_.size(); ++i) copy_[i] = triangles[i];
    view_ = copy_;
}

std::vector<glm::dvec3> to_world(const PositionArray& positions, const Pose& pose, const std::string& name)
{
    std::vector<glm::dvec3> world(positions.size());
    for (std::size_t i = 0; i < world.size(); ++i) {
        world[i] = glm::dvec3(pose * glm::dvec4(positions[i], 1.0));
        const glm::dvec3& p = world[i];
        // A finite pose can still overflow a position, and past the range the
        // ROI's extents, squared in the narrow phase, leave doubles.
        if (!(std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate && std::abs(p.z) <= kMaxCoordinate))
            throw InputError(name + ": vertex " + std::to_string(i) + " is at (" + number(p.x) + ", " + number(p.y) +
                        ", " + number(p.z) + ") after its pose; abcd accepts coordinates within +-1e18");
    }
    return world;
}

/// One view of one task's ROI, with its triangles ready for the GPU.
struct Pipeline::CellJob {
    std::size_t task;
    View view;
    float eps;
    std::span<const glm::uvec3> self_triangles;  ///< self-collision: the object's triangles
    std::vector<SurfaceVertex> vertices;
    std::size_t triangles_a, triangles_b;        ///< the bounds of the IDs that come back
};

Pipeline::Pipeline()
{
    for (auto& timer : timers_) timer = make_query(GL_TIMESTAMP);
}

Pipeline::Run Pipeline::run(std::span<const Task> tasks, const Options& options)
{
    const auto start = Clock::now();
    Run run;
    run.results.resize(tasks.size());
    run.totals.samples = samples();
    const bool conservative = options.mode == Mode::Conservative;

    // Surface buffering and PCS reduction, one A-buffer per sheet of cells,
    // for a batch of cells whose prepared triangles fit their memory share.
    const MemoryBudget budget(options);
    std::vector<CellJob> jobs;
    std::vector<std::vector<glm::uvec2>> found(tasks.size());
    double prepared = 0.0;
    auto render_jobs = [&] {
        std::vector<glm::ivec2> sizes;
        for (const CellJob& job : jobs) sizes.emplace_back(job.view.width, job.view.height);
        for (const Sheet& sheet : partition(sizes, options.abuffer_side))
            render(sheet.cells, sheet.corners, sheet.width, sheet.height, jobs, options, run, found);
        jobs.clear();
        prepared = 0.0;
    };

    // Broad phase per task: the ROI is where the world boxes overlap (for
    // self-collision, the object's own box), then a cell per view.
    for (std::size_t i = 0; i < tasks.size(); ++i) {
        const auto task_start = Clock::now();
        const Task& task = tasks[i];
        Stats& stats = run.results[i].stats;
        stats.samples = samples();
        const Aabb box_a = bounds(task.world_a), box_b = bounds(task.world_b);
        const auto roi0 = overlap(box_a, box_b);
        if (!roi0) {
            stats.broadphase_ms = ms_since(task_start);
            continue;
        }
        const double scale = roi_scale(*roi0, box_a, box_b);
        const std::optional<double> median =
            options.resolution == 0 && !options.pixel_size ? median_edge(*roi0, task) : std::nullopt;
        const int resolution = cell_side(options, scale, median);
        stats.resolution = resolution;
        const double pixel0 = scale / resolution;
        const double eps = options.eps.value_or(conservative ? 1e-4 * pixel0 * resolution : pixel0);
        // Where two triangles meet lies in both boxes, so roi0 holds every
        // intersection; a pixel's margin keeps fragments whose interval reaches
        // just past its sides. Not eps: a large eps would coarsen the pixels.
        const Aabb roi = roi0->grown(pixel0);
        stats.eps = eps;
        for (const Basis& basis : view_bases(roi, options.axis, options.views)) {
            // For an axis view the box is roi0 itself, and the side `resolution`.
            const int side = cell_side(options, std::max(scale, longest_side(extent_in(*roi0, basis))), median);
            const View view = make_view(roi, side, basis);
            // The GPU compares depths in pixels.
            CellJob job{i, view, static_cast<float>(eps / view.pixel),
                        task.self ? task.triangles_a : std::span<const glm::uvec3>{}, {},
                        task.triangles_a.size(), task.triangles_b.size()};
            const std::size_t in_a = append_surface(task.world_a, task.triangles_a, roi, job.view, 0, job.vertices);
            const std::size_t in_b =
                task.self ? in_a
                          : append_surface(task.world_b, task.triangles_b, roi, job.view, kObjectBit, job.vertices);
            // No triangle of one mesh reaches into the ROI: nothing can collide.
            if (in_a == 0 || in_b == 0 || (task.self && in_a < 2)) break;
            if (stats.views++ == 0) {
                stats.triangles_rendered = task.self ? in_a : in_a + in_b;
                stats.width = job.view.width;
                stats.height = job.view.height;
                stats.axis = job.view.axis();
                stats.pixel_size = job.view.pixel;
            }
            prepared += double(job.vertices.size() * sizeof(SurfaceVertex));
            jobs.push_back(std::move(job));
        }
        stats.broadphase_ms = ms_since(task_start);
        if (prepared > budget.prepared) render_jobs();
    }
    render_jobs();

    for (std::size_t i = 0; i < tasks.size(); ++i) {
        const Task& task = tasks[i];
        Result& result = run.results[i];
        Stats& stats = result.stats;
        const auto narrow_start = Clock::now();
        stats.pcs_unique = narrow_phase(found[i], task.world_a, task.triangles_a, task.world_b, task.triangles_b,
                                        {options.first_contact, options.normals}, result);
        stats.collisions = result.pairs.size();
        stats.narrowphase_ms = ms_since(narrow_start);

        Stats& totals = run.totals;
        totals.views += stats.views;
        totals.triangles_rendered += stats.triangles_rendered;
        totals.pcs_unique += stats.pcs_unique;
        totals.collisions += stats.collisions;
        totals.broadphase_ms += stats.broadphase_ms;
        totals.narrowphase_ms += stats.narrowphase_ms;
    }
    run.totals.total_ms = ms_since(start);
    for (Result& result : run.results) result.stats.total_ms = run.totals.total_ms;
    return run;
}

void Pipeline::render(std::span<const std::size_t> cells, std::span<const glm::ivec2> corners, int width, int height,
                      std::vector<CellJob>& jobs, const Options& options, Run& run,
                      std::vector<std::vector<glm::uvec2>>& found)
{
    const bool conservative = options.mode == Mode::Conservative;
    std::vector<Cell> placed;
    std::vector<CellPairing> pairings;
    vertices_.clear();
    for (std::size_t k = 0; k < cells.size(); ++k) {
        CellJob& job = jobs[cells[k]];
        placed.push_back({corners[k].x, corners[k].y, job.view});
        pairings.push_back({job.eps, job.self_triangles});
        for (SurfaceVertex v : job.vertices) {
            v.cell = static_cast<std::uint32_t>(k);
            vertices_.push_back(v);
        }
    }

    const auto gpu_start = Clock::now();
    const bool lists = options.abuffer == ABufferKind::Lists;
    const MemoryBudget budget(options);
    const double memory = budget.abuffer;
    // Half of the cells at a time need less memory.
    auto split = [&] {
        const std::size_t half = cells.size() / 2;
        for (const auto part : {cells.first(half), cells.subspan(half)}) {
            std::vector<glm::ivec2> sizes;
            for (const std::size_t c : part) sizes.emplace_back(jobs[c].view.width, jobs[c].view.height);
            for (const Sheet& sheet : partition(sizes, std::max(width, height))) {
                std::vector<std::size_t> ids;
                for (const std::size_t s : sheet.cells) ids.push_back(part[s]);
                render(ids, sheet.corners, sheet.width, sheet.height, jobs, options, run, found);
            }
        }
    };
    // What a render needs before its first fragment: the per-pixel counts and
    // heads of the lists, one layer of stencil routing.
    const double least = lists ? double(width) * height * 2.0 * sizeof(std::uint32_t)
                               : double(width) * height * samples() * gpu::kFragmentBytes;
    if (least > memory) {
        if (cells.size() > 1) return split();
        Stats& stats = run.results[jobs[cells[0]].task].stats;
        stats.cells_skipped += 1;
        run.totals.cells_skipped += 1;
        log(LogLevel::Warning, "a " + std::to_string(width) + "x" + std::to_string(height) + " cell needs " +
                                   std::to_string(static_cast<long long>(least / (1024 * 1024))) +
                                   " MiB before its first fragment, more than max_memory_mib's A-buffer share (" +
                                   std::to_string(static_cast<long long>(memory / (1024 * 1024))) +
                                   " MiB): not rendered, its pairs are missed");
        return;
    }
    glQueryCounter(timers_[0].id(), GL_TIMESTAMP);
    ABuffer::Report surface;
    bool short_of_memory = false;
    if (lists) {
        // The memory bound holds the per-pixel heads and counts and the fragments.
        const double per_pixel = 2.0 * sizeof(std::uint32_t);
        const double room = std::max(0.0, memory - double(width) * height * per_pixel);
        const auto most = static_cast<std::uint64_t>(room / gpu::kListFragmentBytes);
        surface = lists_.render(placed, width, height, vertices_, options.slope_aware, conservative, most,
                                cells.size() > 1);
        short_of_memory = surface.fragments > most && cells.size() > 1;
    } else {
        // The pass bound, lowered so that the layers fit max_memory_mib.
        const double layer = double(width) * height * samples() * gpu::kFragmentBytes;
        const int fit = static_cast<int>(memory / layer);
        const int pass_bound = std::min(options.max_passes, abuffer_.max_passes());
        const int passes = std::max(1, std::min(pass_bound, fit));
        surface = abuffer_.render(placed, width, height, vertices_, options.slope_aware, passes, conservative);
        short_of_memory = surface.needed_passes > passes && passes < pass_bound && cells.size() > 1;
    }
    glQueryCounter(timers_[1].id(), GL_TIMESTAMP);

    // Memory, not the pass bound, ran out for this many cells.
    if (short_of_memory) return split();
    if (surface.overflowed_pixels > 0)
        log(LogLevel::Warning, std::to_string(surface.overflowed_pixels) +
                                   " pixels lost fragments (max_passes or max_memory_mib reached): some PCSs may "
                                   "be missed");

    pcs_.clear();
    const FragmentSource source = lists ? lists_.bind_for_reading() : abuffer_.bind_for_reading();
    const auto reduction = reducer_.reduce(source, surface.max_count, pairings, options.reduction, pcs_, budget.pcs);
    if (reduction.dropped > 0)
        log(LogLevel::Warning, "the PCS buffer reached its share of max_memory_mib (" + std::to_string(budget.pcs) +
                                   " PCSs): " + std::to_string(reduction.dropped) +
                                   (options.reduction == Reduction::Compute ? " or more" : "") +
                                   " PCSs dropped, some pairs may be missed");
    glQueryCounter(timers_[2].id(), GL_TIMESTAMP);
    GLuint64 t[3] = {0, 0, 0};
    for (int i = 0; i < 3; ++i) glGetQueryObjectui64v(timers_[i].id(), GL_QUERY_RESULT, &t[i]);
    const double surface_ms = static_cast<double>(t[1] - t[0]) * 1e-6;
    const double pcs_ms = static_cast<double>(t[2] - t[1]) * 1e-6;
    const double wall_ms = ms_since(gpu_start);

    for (const glm::uvec3& pcs : pcs_) {
        // The narrow phase indexes the meshes with these: a GPU that returned
        // garbage must not make it read out of bounds.
        if (pcs.x >= cells.size() || pcs.y >= jobs[cells[pcs.x]].triangles_a ||
            pcs.z >= jobs[cells[pcs.x]].triangles_b)
            throw Error("internal error: the GPU returned a PCS (cell " + std::to_string(pcs.x) + ", triangles " +
                        std::to_string(pcs.y) + ", " + std::to_string(pcs.z) + ") outside the query");
        const std::size_t task = jobs[cells[pcs.x]].task;
        found[task].emplace_back(pcs.y, pcs.z);
        run.results[task].stats.pcs += 1;
    }

    // Per task: its cells' sizes, and the sheet's passes and times once.
    std::vector<std::size_t> seen;
    for (std::size_t k = 0; k < cells.size(); ++k) {
        const std::size_t task = jobs[cells[k]].task;
        Stats& stats = run.results[task].stats;
        const SurfaceReport::CellReport& cell = surface.cells[k];
        stats.fragments += cell.fragments;
        stats.fragments_captured += cell.captured;
        stats.max_depth_complexity = std::max(stats.max_depth_complexity, cell.max_count);
        stats.overflowed_pixels += cell.overflowed_pixels;
        if (std::find(seen.begin(), seen.end(), task) != seen.end()) continue;
        seen.push_back(task);
        sort_unique(found[task]);  // only distinct pairs are kept from render to render
        stats.pcs_dropped += reduction.dropped;
        stats.abuffers += 1;
        stats.passes += surface.passes;
        stats.feedback_regrows += reduction.regrows;
        stats.gpu_surface_ms += surface_ms;
        stats.gpu_pcs_ms += pcs_ms;
        stats.gpu_wall_ms += wall_ms;
    }

    Stats& totals = run.totals;
    totals.abuffers += 1;
    totals.passes += surface.passes;
    totals.fragments += surface.fragments;
    totals.fragments_captured += surface.captured;
    totals.max_depth_complexity = std::max(totals.max_depth_complexity, surface.max_count);
    totals.overflowed_pixels += surface.overflowed_pixels;
    totals.pcs += reduction.pcs;
    totals.pcs_dropped += reduction.dropped;
    totals.feedback_regrows += reduction.regrows;
    totals.gpu_surface_ms += surface_ms;
    totals.gpu_pcs_ms += pcs_ms;
    totals.gpu_wall_ms += wall_ms;
    if (totals.width == 0) {
        totals.width = width;
        totals.height = height;
    }
}

} // namespace abcd::detail
