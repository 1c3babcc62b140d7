// abcd-bench: the bundled scenes frame by frame with abcd (each mode, several
// resolutions, one or three views), FCL, Bullet and the exact CGAL
// reference, interleaved, on the same machine in one run; then time against
// triangle count, and the intersection volume's table (volume_table.cpp).
// Wall and process CPU time per frame for every method.
// Writes CSV and JSON under build/bench-results/<machine>-<renderer>/ (or
// --out: docs/results/ for the committed runs) and the charts (gnuplot)
// beside them.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "abcd/context.hpp"
#include "abcd/error.hpp"
#include "abcd/scene.hpp"
#include "abcd/shapes.hpp"
#include "abcd/version.hpp"
#include "abcd/world.hpp"
#include "data_dir.hpp"
#include "peer.hpp"
#include "timing.hpp"
#include "volume_table.hpp"

namespace fs = std::filesystem;

namespace {

using bench::cpu_ms;
using bench::median;
using Clock = std::chrono::steady_clock;

// abcd as a peer: a World brought up to date from the frame's objects.
class AbcdPeer final : public bench::Peer {
public:
    AbcdPeer(const abcd::Context& context, std::string label, const abcd::Options& options)
        : context_(context), label_(std::move(label)), options_(options)
    {}
    std::string name() const override { return label_; }

    bench::FrameResult frame(std::span<const bench::Object> objects) override
    {
        const auto start = Clock::now();
        if (!world_) {
            world_ = std::make_unique<abcd::World>(context_);
            for (const auto& o : objects)
                ids_.push_back(world_->add(abcd::Mesh{{o.mesh.positions.begin(), o.mesh.positions.end()},
                                                      {o.mesh.triangles.begin(), o.mesh.triangles.end()}},
                                           o.pose, o.self_collision));
        } else {
            for (std::size_t i = 0; i < objects.size(); ++i) {
                const auto& o = objects[i];
                world_->set_pose(ids_[i], o.pose);
                if (o.retopologized)
                    world_->set_mesh(ids_[i], abcd::Mesh{{o.mesh.positions.begin(), o.mesh.positions.end()},
                                                         {o.mesh.triangles.begin(), o.mesh.triangles.end()}});
                else if (o.deformed)
                    world_->set_positions(ids_[i], o.mesh.positions);
            }
        }
        const auto update_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        abcd::Frame frame = world_->collide(options_);
        bench::FrameResult out;
        for (auto& hit : frame.collisions) out.collisions.push_back({hit.a, hit.b, std::move(hit.result.pairs)});
        out.ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        out.update_ms = update_ms;
        out.broad_ms = frame.stats.broadphase_ms;
        out.narrow_ms = frame.stats.narrowphase_ms;
        stats_ = frame.stats;
        return out;
    }

    const abcd::Stats& stats() const { return stats_; }

private:
    const abcd::Context& context_;
    std::string label_;
    abcd::Options options_;
    std::unique_ptr<abcd::World> world_;
    std::vector<abcd::ObjectId> ids_;
    abcd::Stats stats_;
};

struct Method {
    std::string label;   // e.g. "abcd fast 128"
    std::string family;  // the chart's legend: one point shape a family (kFamilies)
    std::function<std::unique_ptr<bench::Peer>()> make;
    bool abcd = false;
};

// The chart's families, in legend order.
const char* const kFamilies[] = {"abcd default",
                                 "abcd conservative (fixed side)",
                                 "abcd fast",
                                 "abcd fast (more views)",
                                 "abcd stencil routing (paper)",
                                 "FCL",
                                 "Bullet",
                                 "CGAL exact"};

std::vector<Method> methods(const abcd::Context& context, bool quick)
{
    std::vector<Method> list;
    // Fragment lists with the compute reduction (the defaults), and the
    // paper's pipeline (stencil routing, transform feedback) beside them.
    auto abcd_method = [&](abcd::Mode mode, int resolution, int views, bool paper = false, bool skew = false) {
        abcd::Options options;
        options.mode = mode;
        options.resolution = resolution;
        options.views = views;
        if (paper) {
            options.abuffer = abcd::ABufferKind::Stencil;
            options.reduction = abcd::Reduction::TransformFeedback;
        }
        if (skew) options.axis = abcd::Axis::Skew;
        const bool fast = mode == abcd::Mode::Fast;
        const std::string name = std::string("abcd ") + (fast ? "fast" : "conservative") +
                                 (views == 3 ? (skew ? " 3 skew views" : " 3 views")
                                  : skew     ? " skew"
                                             : "") +
                                 (paper ? " stencil" : "");
        const std::string label = name + " " + (resolution == 0 ? std::string("auto") : std::to_string(resolution));
        const std::string family = paper                ? kFamilies[4]
                                   : views == 3 || skew ? kFamilies[3]
                                   : fast               ? kFamilies[2]
                                   : resolution == 0    ? kFamilies[0]
                                                        : kFamilies[1];
        const std::string shown = family == kFamilies[0] ? "abcd default (conservative auto)" : label;
        list.push_back({shown, family,
                        [&context, shown, options] { return std::make_unique<AbcdPeer>(context, shown, options); },
                        true});
    };
    abcd_method(abcd::Mode::Conservative, 0, 1);
    for (const int r : quick ? std::vector<int>{64} : std::vector<int>{32, 64, 128})
        abcd_method(abcd::Mode::Conservative, r, 1);
    abcd_method(abcd::Mode::Conservative, quick ? 64 : 0, 1, true);
    for (const int r : quick ? std::vector<int>{128} : std::vector<int>{64, 128, 256})
        abcd_method(abcd::Mode::Fast, r, 1);
    if (!quick) abcd_method(abcd::Mode::Fast, 0, 1);
    abcd_method(abcd::Mode::Fast, 128, 1, true);
    if (!quick) abcd_method(abcd::Mode::Fast, 128, 3);
    abcd_method(abcd::Mode::Fast, 128, 1, false, true);
    if (!quick) abcd_method(abcd::Mode::Fast, 128, 3, false, true);
    list.push_back({"FCL", "FCL", [] { return bench::make_fcl(); }, false});
    list.push_back({"Bullet", "Bullet", [] { return bench::make_bullet(); }, false});
    return list;
}

// --methods: the methods whose label holds one of the comma-separated words.
std::vector<Method> chosen(std::vector<Method> list, const std::string& filter)
{
    if (filter.empty()) return list;
    std::vector<std::string> words;
    for (std::size_t at = 0; at <= filter.size();) {
        const std::size_t comma = std::min(filter.find(',', at), filter.size());
        if (comma > at) words.push_back(filter.substr(at, comma - at));
        at = comma + 1;
    }
    std::erase_if(list, [&](const Method& m) {
        return std::none_of(words.begin(), words.end(),
                            [&](const std::string& w) { return m.label.find(w) != std::string::npos; });
    });
    if (list.empty()) throw std::invalid_argument("--methods " + filter + ": no method's name holds any of these");
    return list;
}

std::vector<bench::Object> objects_of(std::span<const abcd::SceneObject> scene)
{
    std::vector<bench::Object> objects;
    for (const auto& o : scene) objects.push_back({o.mesh, o.pose, o.deformed, o.retopologized, o.self_collision});
    return objects;
}

struct Score {
    std::size_t truth = 0, found = 0, false_positives = 0;
};

// Found / true pairs; none where there was no true pair to find (a scene's
// frames before the first contact): calling that 100% would read as a
// measurement.
std::optional<double> hit_percent(std::size_t found, std::size_t truth)
{
    if (truth == 0) return std::nullopt;
    return 100.0 * double(found) / double(truth);
}

// A hit ratio in a CSV field: empty where there is none.
std::string csv_percent(std::optional<double> percent)
{
    if (!percent) return "";
    std::ostringstream out;
    out << *percent;
    return out.str();
}

Score score(const bench::FrameResult& got, const bench::FrameResult& reference)
{
    std::map<std::pair<std::uint32_t, std::uint32_t>, const std::vector<abcd::TrianglePair>*> truth;
    Score s;
    for (const auto& c : reference.collisions) {
        truth[{c.a, c.b}] = &c.pairs;
        s.truth += c.pairs.size();
    }
    for (const auto& c : got.collisions) {
        const auto it = truth.find({c.a, c.b});
        std::size_t hit = 0;
        if (it != truth.end()) {
            std::vector<abcd::TrianglePair> both;
            std::set_intersection(c.pairs.begin(), c.pairs.end(), it->second->begin(), it->second->end(),
                                  std::back_inserter(both));
            hit = both.size();
        }
        s.found += hit;
        s.false_positives += c.pairs.size() - hit;
    }
    return s;
}

// A progress bar on a terminal, nothing otherwise (CI logs stay clean).
class Progress {
public:
    explicit Progress(std::size_t total) : total_(total), tty_(isatty(STDERR_FILENO) != 0) {}
    void step(const std::string& what)
    {
        ++done_;
        if (!tty_) return;
        const int width = 30;
        const int filled = static_cast<int>(width * done_ / std::max<std::size_t>(total_, 1));
        std::fprintf(stderr, "\r[%s%s] %3zu%% %-40.40s", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), 100 * done_ / std::max<std::size_t>(total_, 1),
                     what.c_str());
        std::fflush(stderr);
    }
    ~Progress()
    {
        if (tty_) std::fprintf(stderr, "\n");
    }

private:
    std::size_t total_, done_ = 0;
    bool tty_;
};

std::string slug(std::string text)
{
    std::string out;
    for (const char c : text) {
        if (std::isalnum(static_cast<unsigned char>(c)))
            out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        else if (!out.empty() && out.back() != '-')
            out += '-';
    }
    while (!out.empty() && out.back() == '-') out.pop_back();
    return out;
}

std::string cpu_model()
{
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown CPU";
}

struct Row {
    std::string scene, method, family;
    int frame = 0;
    double ms = 0, cpu_ms = 0, update_ms = 0, broad_ms = 0, narrow_ms = 0;
    double gpu_surface_ms = 0, gpu_pcs_ms = 0, gpu_wall_ms = 0;  // abcd only
    std::uint64_t pcs = 0, triangles = 0;
    int passes = 0;
    bool complete = true;
    Score score;
};

// Rows of one scene and method together, in frame order: gnuplot draws a
// method's line from consecutive rows only.
void write_rows(const fs::path& file, std::vector<Row> rows, bool with_triangles)
{
    std::vector<std::string> scenes, methods;
    for (const Row& r : rows) {
        if (std::find(scenes.begin(), scenes.end(), r.scene) == scenes.end()) scenes.push_back(r.scene);
        if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
    }
    auto rank = [](const std::vector<std::string>& v, const std::string& x) {
        return std::find(v.begin(), v.end(), x) - v.begin();
    };
    std::stable_sort(rows.begin(), rows.end(), [&](const Row& l, const Row& r) {
        const auto ls = rank(scenes, l.scene), rs = rank(scenes, r.scene);
        if (ls != rs) return ls < rs;
        if (l.triangles != r.triangles) return l.triangles < r.triangles;
        return rank(methods, l.method) < rank(methods, r.method);
    });
    std::ofstream out(file);
    out << (with_triangles ? "triangles," : "scene,") << "frame,method,family,ms,cpu_ms,update_ms,broad_ms,narrow_ms,"
        << "gpu_surface_ms,gpu_pcs_ms,gpu_wall_ms,pcs,passes,complete,true_pairs,found,false_positives\n";
    for (const Row& r : rows) {
        if (with_triangles)
            out << r.triangles;
        else
            out << r.scene;
        out << ',' << r.frame << ',' << r.method << ',' << r.family << ',' << r.ms << ',' << r.cpu_ms << ','
            << r.update_ms << ',' << r.broad_ms << ',' << r.narrow_ms << ',' << r.gpu_surface_ms << ',' << r.gpu_pcs_ms
            << ',' << r.gpu_wall_ms << ',' << r.pcs << ',' << r.passes << ',' << (r.complete ? 1 : 0) << ','
            << r.score.truth << ',' << r.score.found << ',' << r.score.false_positives << '\n';
    }
}

// One run of `frames` frames of a source of objects through every method,
// interleaved: at each frame the methods take turns, starting one further
// each frame, after the exact reference. A warm-up frame 0 first (llvmpipe
// compiles its pipelines at their first draw).
template <class Objects>
std::vector<Row> run_frames(const std::string& scene, int frames, Objects&& objects_at, const std::vector<Method>& list,
                            Progress& progress, std::uint64_t triangles = 0)
{
    std::vector<std::unique_ptr<bench::Peer>> peers;
    for (const Method& m : list) peers.push_back(m.make());
    auto exact = bench::make_exact();
    {
        const auto warm = objects_at(0);
        for (auto& peer : peers) (void)peer->frame(warm);
        (void)exact->frame(warm);
        // Fresh peers for the timed frames: the warm-up must leave nothing built.
        peers.clear();
        for (const Method& m : list) peers.push_back(m.make());
        exact = bench::make_exact();
    }
    std::vector<Row> rows;
    for (int f = 0; f < frames; ++f) {
        const std::vector<bench::Object> objects = objects_at(f);
        double cpu = 0.0;  // the process CPU time of the last frame() timed
        const auto timed = [&](bench::Peer& peer) {
            const double before = cpu_ms();
            bench::FrameResult got = peer.frame(objects);
            cpu = cpu_ms() - before;
            return got;
        };
        const bench::FrameResult reference = timed(*exact);
        auto row_of = [&](const std::string& label, const std::string& family, const bench::FrameResult& got) {
            Row row;
            row.scene = scene;
            row.method = label;
            row.family = family;
            row.frame = f;
            row.ms = got.ms;
            row.cpu_ms = cpu;
            row.update_ms = got.update_ms;
            row.broad_ms = got.broad_ms;
            row.narrow_ms = got.narrow_ms;
            row.triangles = triangles;
            row.score = score(got, reference);
            return row;
        };
        rows.push_back(row_of("CGAL exact", "CGAL exact", reference));
        for (std::size_t k = 0; k < list.size(); ++k) {
            const std::size_t m = (k + static_cast<std::size_t>(f)) % list.size();
            Row row = row_of(list[m].label, list[m].family, timed(*peers[m]));
            if (list[m].abcd) {
                const abcd::Stats& s = static_cast<const AbcdPeer&>(*peers[m]).stats();
                row.gpu_surface_ms = s.gpu_surface_ms;
                row.gpu_pcs_ms = s.gpu_pcs_ms;
                row.gpu_wall_ms = s.gpu_wall_ms;
                row.pcs = s.pcs;
                row.passes = s.passes;
                row.complete = s.complete();
            }
            rows.push_back(row);
        }
        progress.step(scene + " frame " + std::to_string(f + 1) + "/" + std::to_string(frames));
    }
    return rows;
}

struct Summary {
    std::string scene, method, family;
    double median_ms = 0, median_cpu_ms = 0, median_gpu_ms = 0;
    bool front = false;  // on the scene's non-dominated front (mark_front)
    std::size_t truth = 0, found = 0, false_positives = 0;
    int frames = 0;
    bool complete = true;
};

std::vector<Summary> summarise(const std::vector<Row>& rows)
{
    std::vector<Summary> out;
    std::map<std::pair<std::string, std::string>, std::size_t> index;
    std::vector<std::vector<double>> ms, cpu, gpu;
    for (const Row& r : rows) {
        const auto key = std::make_pair(r.scene, r.method);
        auto it = index.find(key);
        if (it == index.end()) {
            it = index.emplace(key, out.size()).first;
            out.push_back({r.scene, r.method, r.family});
            ms.emplace_back();
            cpu.emplace_back();
            gpu.emplace_back();
        }
        Summary& s = out[it->second];
        ms[it->second].push_back(r.ms);
        cpu[it->second].push_back(r.cpu_ms);
        gpu[it->second].push_back(r.gpu_wall_ms);
        s.truth += r.score.truth;
        s.found += r.score.found;
        s.false_positives += r.score.false_positives;
        s.complete = s.complete && r.complete;
        ++s.frames;
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i].median_ms = median(ms[i]);
        out[i].median_cpu_ms = median(cpu[i]);
        out[i].median_gpu_ms = median(gpu[i]);
    }
    return out;
}

// The scene's non-dominated methods: none other is at least as fast (median
// wall ms), finds at least as many pairs and reports no more false
// positives, and better in one of them. Rows without a hit ratio (no true
// pair) take no part.
void mark_front(std::vector<Summary>& summary)
{
    for (Summary& s : summary) {
        if (s.truth == 0) continue;
        s.front = std::none_of(summary.begin(), summary.end(), [&](const Summary& o) {
            if (&o == &s || o.scene != s.scene || o.truth == 0) return false;
            const bool no_worse =
                o.median_ms <= s.median_ms && o.found >= s.found && o.false_positives <= s.false_positives;
            const bool better = o.median_ms < s.median_ms || o.found > s.found || o.false_positives < s.false_positives;
            return no_worse && better;
        });
    }
}

// Two UV spheres of about `triangles` triangles each, the second offset by
// 0.6 radius and turning a little each frame: rigid motion, so FCL and
// Bullet build once and then only move.
struct SpherePair {
    abcd::Mesh a, b;
    explicit SpherePair(std::uint64_t triangles)
    {
        const int rings = std::max(3, static_cast<int>(std::round(std::sqrt(double(triangles) / 4.0))));
        const int segments = static_cast<int>(std::round(double(triangles) / (2.0 * (rings - 1))));
        a = abcd::uv_sphere({0.5, rings, std::max(3, segments)});
        b = a;
    }
    std::vector<bench::Object> at(int f) const
    {
        const abcd::Pose turn = glm::rotate(glm::translate(abcd::Pose(1.0), {0.3, 0.02, 0.01}),
                                            glm::radians(7.0 + 3.0 * f), glm::dvec3(0.3, 1.0, 0.2));
        return {{a, abcd::Pose(1.0), f == 0, f == 0, false}, {b, turn, f == 0, f == 0, false}};
    }
};

// (i) Pareto: median ms per frame against hit ratio, one panel per scene: a
// point shape and colour per family (kFamilies), the non-dominated methods
// ringed and named (not a line: with false positives as a third measure
// the front is not monotone in these two), and every false positive count
// written beside its point. A method with no true pair to find has no
// point (no hit ratio, an empty field), a scene without one a panel that
// says so (gnuplot refuses a log axis over no point at all).
void pareto_chart(std::ostream& g, const std::vector<std::string>& scenes, const std::vector<Summary>& summary,
                  const std::string& layout, const std::string& machine)
{
    g << "set output 'pareto.png'\nset multiplot layout " << layout
      << " title 'median wall time per frame against hit ratio; ringed and named: the non-dominated methods ("
      << machine << ")'\nset logscale x\nset xlabel 'median ms per frame'\nset ylabel 'hit ratio %'\n"
      << "set yrange [0:112]\nset key off\n";
    const std::size_t slots = scenes.size() > 4 ? 6 : scenes.size() > 2 ? 4 : scenes.size();
    for (std::size_t k = 0; k < scenes.size(); ++k) {
        const std::string in = "strcol(1) eq '" + scenes[k] + "'";
        g << "set title '" << scenes[k] << "'\n"
          << (k + 1 == scenes.size() && slots == scenes.size() ? "set key outside right font ',8'\n" : "");
        const bool truth = std::any_of(summary.begin(), summary.end(),
                                       [&](const Summary& s) { return s.scene == scenes[k] && s.truth > 0; });
        if (truth)
            g << "plot for [i=1:|F|] 'summary.csv' using (" << in
              << " && strcol(3) eq F[i] ? $4 : 1/0):8 with points pt PT[i] ps 1.6 lc rgb C[i] title F[i], \\\n"
              << "  'front.csv' using (" << in << " ? $2 : 1/0):3 with points pt 6 ps 3 lc rgb '#404040' notitle, \\\n"
              << "  'front.csv' using (" << in
              << " ? $2 : 1/0):3:4 with labels left offset char 0.6,0.6 font ',7' notitle, \\\n"
              << "  'summary.csv' using (" << in
              << " && $9 > 0 ? $4 : 1/0):8:(sprintf('%d FP', $9)) with labels offset char 0,-1 font ',7' "
                 "tc rgb '#c00000' notitle\n";
        else
            g << "unset logscale\nset xrange [0:1]\nset label 1 'no true pair in these frames: no hit ratio' at "
                 "graph 0.5,0.5 center\nplot NaN notitle\nunset label 1\nset xrange [*:*]\nset logscale x\n";
    }
    if (slots > scenes.size())
        g << "set key center center font ',9' maxrows 20\nunset border\nunset tics\nunset xlabel\nunset ylabel\n"
             "set title ''\nunset logscale\nset xrange [0:1]\nset yrange [0:1]\n"
             "plot for [i=1:|F|] NaN with points pt PT[i] ps 1.6 lc rgb C[i] title F[i], NaN with points pt 6 ps 3 "
             "lc rgb '#404040' title 'non-dominated (time, pairs, FP), named'\n"
             "set border\nset tics\nset xrange [*:*]\n";
    g << "unset multiplot\nunset logscale\nset yrange [*:*]\nset key outside right font ',8'\n";
}

// (ii) time per frame through each scene (the paper's Fig. 11).
void frames_chart(std::ostream& g, const std::vector<std::string>& scenes, const std::string& layout,
                  const std::string& machine)
{
    g << "set output 'frames.png'\nset multiplot layout " << layout << " title 'time per frame (" << machine
      << ")'\nset logscale y\nset xlabel 'frame'\nset ylabel 'ms'\n";
    for (std::size_t k = 0; k < scenes.size(); ++k)
        g << "set title '" << scenes[k] << "'\n"
          << (k + 1 == scenes.size() ? "set key outside right\n" : "unset key\n")
          << "plot for [i=1:|M|] 'frames.csv' using (strcol(1) eq '" << scenes[k]
          << "' && strcol(3) eq M[i] ? $2 : 1/0):5 with lines lt i title M[i]\n";
    g << "unset multiplot\n";
}

// Writes charts.gnuplot for the data this run wrote: no scene, no scene
// charts; no sweep (--no-scaling), no scaling chart (gnuplot stops at a
// missing file and leaves an empty PNG, and an old scaling-summary.csv in the
// folder would be another run's). Returns the PNGs it draws.
std::vector<std::string> write_charts(const fs::path& dir, const std::vector<std::string>& scenes,
                                      const std::vector<Summary>& summary, const std::vector<std::string>& labels,
                                      const std::string& machine, bool scaling)
{
    std::vector<std::string> charts;
    std::ofstream g(dir / "charts.gnuplot");
    g << "# Written by abcd-bench; run in this folder: gnuplot charts.gnuplot\n"
      << "set datafile separator ','\nset terminal pngcairo noenhanced size 1500,950 font ',10'\nset grid\n";
    // A colour per method (gnuplot's default cycle repeats after 8).
    const char* colours[] = {"#9400d3", "#009e73", "#56b4e9", "#e69f00", "#f0e442", "#0072b2",
                             "#e51e10", "#000000", "#8b4513", "#ff69b4", "#708090", "#2e8b57",
                             "#4b0082", "#b8860b", "#00ced1", "#dc143c", "#556b2f", "#1e90ff"};
    for (std::size_t i = 0; i < std::size(colours); ++i)
        g << "set linetype " << i + 1 << " lc rgb '" << colours[i] << "' lw 1.5\n";
    g << "array M[" << labels.size() << "]\n";
    for (std::size_t i = 0; i < labels.size(); ++i) g << "M[" << i + 1 << "] = '" << labels[i] << "'\n";
    // The Pareto chart's families: a shape and a colour each.
    const int shapes[] = {7, 5, 9, 11, 13, 2, 3, 1};
    const char* family_colours[] = {"#e51e10", "#0072b2", "#009e73", "#56b4e9",
                                    "#9400d3", "#e69f00", "#000000", "#8b4513"};
    const std::size_t families = std::size(kFamilies);
    g << "array F[" << families << "]\narray PT[" << families << "]\narray C[" << families << "]\n";
    for (std::size_t i = 0; i < families; ++i)
        g << "F[" << i + 1 << "] = '" << kFamilies[i] << "'\nPT[" << i + 1 << "] = " << shapes[i] << "\nC[" << i + 1
          << "] = '" << family_colours[i] << "'\n";
    const std::string layout = scenes.size() > 4   ? "2,3"
                               : scenes.size() > 2 ? "2,2"
                                                   : "1," + std::to_string(scenes.size());
    if (!scenes.empty()) {
        charts.push_back("pareto.png");
        pareto_chart(g, scenes, summary, layout, machine);
        charts.push_back("frames.png");
        frames_chart(g, scenes, layout, machine);
    }
    g << "set key outside right\n";
    if (scaling) {
        // (iii) time against triangle count.
        charts.push_back("scaling.png");
        g << "set output 'scaling.png'\nset title 'two overlapping spheres in rigid motion: median ms per frame after "
             "the first ("
          << machine << ")'\nset logscale xy\nset xlabel 'triangles per object'\nset ylabel 'ms'\n"
          << "plot for [i=1:|M|] 'scaling-summary.csv' using (strcol(2) eq M[i] ? $1 : 1/0):3 with linespoints "
             "lt i title M[i]\n";
    }
    if (!scenes.empty()) {
        // (iv) abcd's stages.
        charts.push_back("stages.png");
        g << "set output 'stages.png'\nunset logscale\nunset xlabel\nset title 'abcd per stage, median frame ("
          << machine << ")'\nset style data histograms\nset style histogram rowstacked\nset style fill solid 0.8\n"
          << "set boxwidth 0.8\nset xtics rotate by -35 font ',8'\nset ylabel 'ms'\n"
          << "plot 'stages.csv' using 3:xtic(sprintf('%s, %s', strcol(1), strcol(2))) title 'CPU: broad phase, "
             "cells', '' using 4 title 'GPU stages (as the CPU waited for them)', '' using 5 title 'CPU: narrow "
             "phase', '' using 6 title 'World updates, rest'\n";
    }
    return charts;
}

// What the command line asks for.
struct Settings {
    std::vector<std::string> scene_files;
    std::string out_dir, methods;
    bool quick = false, charts = true, scaling = true, volume = true, volume_only = false;
    int frames = 0;
};

// The exit status where the command line ends the run (--help, a bad
// option); none where the run goes on.
std::optional<int> parse(int argc, char** argv, Settings& s)
{
    CLI::App app{"abcd-bench: abcd against FCL, Bullet and the exact CGAL reference, frame by frame"};
    app.set_version_flag("--version",
                         std::string("abcd-bench ") + ABCD_VERSION_STRING + " (abcd " + abcd::version() + ")");
    app.add_option("scenes", s.scene_files,
                   "scene files (default: the bundled scenes, data/scenes/*.json or, installed, share/abcd/scenes)");
    app.add_flag("--quick", s.quick, "a smoke run in under a minute: 2 frames a scene, fewer settings, small spheres");
    app.add_option("--frames", s.frames, "frames per scene (default: the scene's own count)")
        ->check(CLI::PositiveNumber);
    app.add_option("--out", s.out_dir,
                   "output folder (default: build/bench-results/<machine>-<renderer>, --quick: build/bench-quick; "
                   "the committed runs are in docs/results/)");
    app.add_option("--methods", s.methods,
                   "only the methods whose name holds one of these comma-separated words (e.g. 'default,FCL')");
    app.add_flag("!--no-charts", s.charts, "skip running gnuplot");
    app.add_flag("!--no-scaling", s.scaling, "skip the triangle-count sweep");
    app.add_flag("!--no-volume", s.volume, "skip the intersection-volume table");
    app.add_flag("--volume-only", s.volume_only,
                 "the intersection-volume table alone (its files only: the scenes' files in --out stay)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "abcd-bench: %s\n", e.what());
        return 2;
    }
    return std::nullopt;
}

// The defaults that need a look at the disk or at --quick: the bundled
// scenes when none are named, 2 frames a scene for a smoke run.
void fill_defaults(Settings& s)
{
    if (s.scene_files.empty()) {
        for (const auto& entry : fs::directory_iterator(bench::data_dir() / "scenes"))
            if (entry.path().extension() == ".json") s.scene_files.push_back(entry.path().string());
        std::sort(s.scene_files.begin(), s.scene_files.end());
    }
    if (s.quick && s.frames == 0) s.frames = 2;
}

// Names the results folder, so that runs on different machines and
// renderers sit side by side.
std::string machine_name(const std::string& renderer)
{
    return slug(cpu_model()) + "-" + std::to_string(std::thread::hardware_concurrency()) + "c-" +
           slug(renderer.substr(0, renderer.find(' ')));
}

// --out, else a folder in the build tree: only a run asked for with --out
// goes into the published results.
fs::path out_folder(const Settings& s, const std::string& machine)
{
    return !s.out_dir.empty() ? fs::path(s.out_dir)
           : s.quick          ? fs::path("build/bench-quick")
                              : fs::path("build/bench-results") / machine;
}

// The same count for the progress bar as for the run: --frames, else the scene's own.
int frames_of(const abcd::Scene& scene, int frames) { return frames > 0 ? frames : scene.frames(); }

// The sweep's sizes (triangles per sphere) and frames, one place for the run and the progress bar's count.
std::vector<std::uint64_t> sweep_sizes(bool quick)
{
    return quick ? std::vector<std::uint64_t>{1000, 4000}
                 : std::vector<std::uint64_t>{1000, 4000, 16000, 64000, 200000};
}
constexpr int kSweepFrames = 3;

// All scenes load before any runs: a bad file fails the run at once, not
// after the scenes before it.
std::vector<abcd::Scene> load_scenes(const std::vector<std::string>& files)
{
    std::vector<abcd::Scene> scenes;
    for (const auto& file : files) scenes.push_back(abcd::Scene::load(file));
    return scenes;
}

// The progress bar's length: a step a frame, of the scenes and of the sweep.
std::size_t steps(const std::vector<abcd::Scene>& scenes, const Settings& s)
{
    std::size_t n = 0;
    for (const abcd::Scene& scene : scenes) n += static_cast<std::size_t>(frames_of(scene, s.frames));
    if (s.scaling) n += sweep_sizes(s.quick).size() * kSweepFrames;
    return n;
}

// The charts name their panels after the scenes.
std::vector<std::string> names_of(const std::vector<abcd::Scene>& scenes)
{
    std::vector<std::string> names;
    for (const abcd::Scene& scene : scenes) names.push_back(scene.name());
    return names;
}

// A scene at a time, each with fresh peers (run_frames): no method carries
// state from one scene into the next.
std::vector<Row> run_scenes(std::vector<abcd::Scene>& scenes, int frames, const std::vector<Method>& list,
                            Progress& progress)
{
    std::vector<Row> rows;
    for (abcd::Scene& scene : scenes) {
        auto more = run_frames(
            scene.name(), frames_of(scene, frames), [&](int f) { return objects_of(scene.frame(f)); }, list, progress);
        rows.insert(rows.end(), more.begin(), more.end());
    }
    return rows;
}

// Rigid spheres of growing size: how each method's time grows with the
// triangle count, apart from what the scenes' motions cost.
std::vector<Row> run_sweep(const std::vector<Method>& list, bool quick, Progress& progress)
{
    // Fewer settings for the sweep: at 200K triangles a fixed side of 64
    // or 128 buries each pixel under hundreds of fragments, past the
    // pass bound, for minutes a frame; one fixed side shows that, and
    // the per-ROI side is what a user would take there.
    std::vector<Method> sweep;
    for (const Method& m : list)
        if (quick || !m.abcd || m.label == "abcd fast 128" || m.label.find("auto") != std::string::npos)
            sweep.push_back(m);
    std::vector<Row> rows;
    for (const std::uint64_t n : sweep_sizes(quick)) {
        const SpherePair pair(n);
        auto more = run_frames(
            "spheres", kSweepFrames, [&](int f) { return pair.at(f); }, sweep, progress, pair.a.triangles.size());
        rows.insert(rows.end(), more.begin(), more.end());
    }
    return rows;
}

// A method's colour in summary.csv and the charts is its place here: the
// methods in their order, then the exact reference.
std::vector<std::string> colour_labels(const std::vector<Method>& list)
{
    std::vector<std::string> labels;
    for (const Method& m : list) labels.push_back(m.label);
    labels.push_back("CGAL exact");
    return labels;
}

// A scene's median for `method` (0 where it did not run or took no time).
double median_of(const std::vector<Summary>& summary, const Summary& s, const std::string& method, bool cpu)
{
    for (const Summary& t : summary)
        if (t.scene == s.scene && t.method == method) return cpu ? t.median_cpu_ms : t.median_ms;
    return 0.0;
}

// s's median over another method's in its scene; 0 where that took no time.
double ratio(const std::vector<Summary>& summary, const Summary& s, const std::string& method, bool cpu = false)
{
    const double base = median_of(summary, s, method, cpu);
    return base > 0 ? (cpu ? s.median_cpu_ms : s.median_ms) / base : 0.0;
}

// The threads a method runs on: abcd the calling thread and llvmpipe's
// workers, the CPU libraries one.
int threads_of(const Summary& s, int renderer_threads)
{
    return s.method.rfind("abcd", 0) == 0 ? 1 + std::max(renderer_threads, 0) : 1;
}

// summary.csv: per scene and method, medians of wall, process CPU and GPU
// wall ms a frame, the counts, the threads, ratios to the exact reference
// (wall, CPU) and to FCL (wall), and whether it is on the scene's front.
void write_summary(const fs::path& file, const std::vector<Summary>& summary, int renderer_threads)
{
    std::ofstream out(file);
    out << "scene,method,family,median_ms,median_cpu_ms,median_gpu_wall_ms,frames,hit_percent,false_positives,"
           "true_pairs,complete,threads,ratio_to_exact,ratio_to_exact_cpu,ratio_to_fcl,front\n";
    for (const Summary& s : summary)
        out << s.scene << ',' << s.method << ',' << s.family << ',' << s.median_ms << ',' << s.median_cpu_ms << ','
            << s.median_gpu_ms << ',' << s.frames << ',' << csv_percent(hit_percent(s.found, s.truth)) << ','
            << s.false_positives << ',' << s.truth << ',' << (s.complete ? 1 : 0) << ','
            << threads_of(s, renderer_threads) << ',' << ratio(summary, s, "CGAL exact") << ','
            << ratio(summary, s, "CGAL exact", true) << ',' << ratio(summary, s, "FCL") << ',' << (s.front ? 1 : 0)
            << '\n';
}

// front.csv: each scene's non-dominated methods by time, for the chart's line.
void write_front(const fs::path& file, std::vector<Summary> summary)
{
    std::erase_if(summary, [](const Summary& s) { return !s.front; });
    std::stable_sort(summary.begin(), summary.end(), [](const Summary& l, const Summary& r) {
        return l.scene != r.scene ? l.scene < r.scene : l.median_ms < r.median_ms;
    });
    std::ofstream out(file);
    out << "scene,median_ms,hit_percent,method\n";
    for (const Summary& s : summary)
        out << s.scene << ',' << s.median_ms << ',' << csv_percent(hit_percent(s.found, s.truth)) << ',' << s.method
            << '\n';
}

// stages.csv: abcd's median frame per scene split into stages: the CPU's
// broad phase and cells, the GPU stages as the CPU waited for them, the
// narrow phase, and the rest (the World's updates, read-backs).
void write_stages(const fs::path& file, const std::vector<Summary>& summary, const std::vector<Row>& rows)
{
    std::ofstream out(file);
    out << "scene,method,cpu_broad_ms,gpu_wall_ms,cpu_narrow_ms,other_ms\n";
    for (const Summary& s : summary) {
        if (s.method.rfind("abcd default", 0) != 0 && s.method != "abcd fast 128") continue;
        std::vector<const Row*> mine;
        for (const Row& r : rows)
            if (r.scene == s.scene && r.method == s.method) mine.push_back(&r);
        std::sort(mine.begin(), mine.end(), [](const Row* l, const Row* r) { return l->ms < r->ms; });
        const Row& m = *mine[mine.size() / 2];
        const double other = std::max(0.0, m.ms - m.broad_ms - m.gpu_wall_ms - m.narrow_ms);
        out << s.scene << ',' << s.method << ',' << m.broad_ms << ',' << m.gpu_wall_ms << ',' << m.narrow_ms << ','
            << other << '\n';
    }
}

// scaling-summary.csv: per method and size, the first frame apart from the
// later ones, since it builds what they only move.
void write_scaling_summary(const fs::path& file, const std::vector<Row>& scale_rows)
{
    std::ofstream out(file);
    out << "triangles,method,median_ms_after_first,first_frame_ms,hit_percent,false_positives,complete\n";
    // By method, then size: a method's points on consecutive rows make its line.
    std::map<std::pair<std::string, std::uint64_t>, std::vector<const Row*>> groups;
    for (const Row& r : scale_rows) groups[{r.method, r.triangles}].push_back(&r);
    for (const auto& [key, group] : groups) {
        std::vector<double> later;
        Score total;
        bool complete = true;
        for (const Row* r : group) {
            complete = complete && r->complete;
            if (r->frame > 0) later.push_back(r->ms);
            total.truth += r->score.truth;
            total.found += r->score.found;
            total.false_positives += r->score.false_positives;
        }
        out << key.second << ',' << key.first << ',' << median(later) << ',' << group.front()->ms << ','
            << csv_percent(hit_percent(total.found, total.truth)) << ',' << total.false_positives << ','
            << (complete ? 1 : 0) << '\n';
    }
}

// run.json: what the numbers beside it were measured on and with.
void write_run_json(const fs::path& file, const abcd::Context& context, const std::string& machine, const Settings& s,
                    const std::vector<Method>& list)
{
    nlohmann::json meta = {{"machine", machine},
                           {"cpu", cpu_model()},
                           {"cores", std::thread::hardware_concurrency()},
                           {"renderer", context.renderer()},
                           {"gl", context.version()},
                           {"platform", context.platform()},
                           {"renderer_threads", context.renderer_threads()},
                           {"quick", s.quick},
                           {"scenes", s.scene_files}};
    std::vector<std::string> peer_names;
    for (const Method& m : list) peer_names.push_back(m.make()->name());
    meta["methods"] = peer_names;
    std::ofstream(file) << meta.dump(2) << '\n';
}

// The table a reader wants first: per scene and method, median wall and CPU
// ms a frame, hit ratio, false positives, and the ratios to the exact
// reference; * marks the scene's non-dominated front.
void print_table(const std::vector<Summary>& summary, const fs::path& dir, const std::string& renderer)
{
    std::printf("%-14s %-34s %9s %9s %7s %7s %8s %8s\n", "scene", "method", "wall ms", "CPU ms", "hit %", "FP",
                "/exact", "CPU/ex.");
    bool no_truth = false;
    for (const Summary& s : summary) {
        const std::optional<double> hit = hit_percent(s.found, s.truth);
        no_truth = no_truth || !hit;
        char hit_text[16];
        std::snprintf(hit_text, sizeof hit_text, hit ? "%.1f" : "-", hit.value_or(0.0));
        std::printf("%-14s %-34s %9.2f %9.2f %7s %7zu %8.2f %8.2f%s%s\n", s.scene.c_str(), s.method.c_str(),
                    s.median_ms, s.median_cpu_ms, hit_text, s.false_positives, ratio(summary, s, "CGAL exact"),
                    ratio(summary, s, "CGAL exact", true), s.front ? " *" : "", s.complete ? "" : "  (incomplete)");
    }
    if (no_truth)
        std::printf("hit %% -: no true pair in these frames, so no hit ratio (empty hit_percent in summary.csv)\n");
    std::printf("* on the scene's non-dominated front; results in %s (renderer: %s; CPU: %s)\n", dir.string().c_str(),
                renderer.c_str(), cpu_model().c_str());
}

// Runs gnuplot on the charts it is given; abcd-bench's exit status: 1 where
// gnuplot failed, with the charts it did not draw.
int draw_charts(const fs::path& dir, const std::vector<std::string>& scenes, const std::vector<Summary>& summary,
                const std::vector<std::string>& labels, const std::string& machine, bool scaling)
{
    const auto drawn = write_charts(dir, scenes, summary, labels, machine, scaling);
    const std::string command = "cd '" + dir.string() + "' && gnuplot charts.gnuplot";
    if (std::system(command.c_str()) == 0) return 0;
    // gnuplot opens a chart's file before it reads the data: an
    // empty PNG is a chart it did not draw.
    std::string missing;
    for (const std::string& png : drawn)
        if (std::error_code e; !fs::exists(dir / png) || fs::file_size(dir / png, e) == 0) {
            fs::remove(dir / png, e);
            missing += " " + png;
        }
    std::fprintf(stderr,
                 "abcd-bench: gnuplot failed (%s, its message above); not drawn:%s; the CSV "
                 "files are there\n",
                 command.c_str(), missing.empty() ? " none" : missing.c_str());
    return 1;
}

}  // namespace

int main(int argc, char** argv)
{
    Settings settings;
    if (const std::optional<int> status = parse(argc, argv, settings)) return *status;
    try {
        fill_defaults(settings);
        abcd::Context context = abcd::Context::create();
        const std::string renderer = context.renderer();
        const std::string machine = machine_name(renderer);
        const fs::path dir = out_folder(settings, machine);
        fs::create_directories(dir);
        if (settings.volume_only) {
            bench::run_volume_table(context, settings.quick, dir, machine);
            return settings.charts && !bench::draw_volume_chart(dir) ? 1 : 0;
        }
        const auto list = chosen(methods(context, settings.quick), settings.methods);
        std::vector<abcd::Scene> scenes = load_scenes(settings.scene_files);
        Progress progress(steps(scenes, settings));

        const std::vector<Row> rows = run_scenes(scenes, settings.frames, list, progress);
        write_rows(dir / "frames.csv", rows, false);
        auto summary = summarise(rows);
        mark_front(summary);
        const std::vector<Row> scale_rows =
            settings.scaling ? run_sweep(list, settings.quick, progress) : std::vector<Row>();

        const std::vector<std::string> labels = colour_labels(list);
        write_summary(dir / "summary.csv", summary, context.renderer_threads());
        write_front(dir / "front.csv", summary);
        write_stages(dir / "stages.csv", summary, rows);
        if (settings.scaling) {
            write_rows(dir / "scaling.csv", scale_rows, true);
            write_scaling_summary(dir / "scaling-summary.csv", scale_rows);
        }
        write_run_json(dir / "run.json", context, machine, settings, list);
        print_table(summary, dir, renderer);
        if (settings.volume) bench::run_volume_table(context, settings.quick, dir, machine);
        if (settings.charts) {
            const int status = draw_charts(dir, names_of(scenes), summary, labels, machine, settings.scaling);
            return settings.volume && !bench::draw_volume_chart(dir) ? 1 : status;
        }
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "abcd-bench: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "abcd-bench: %s\n", e.what());
        return 1;
    }
    return 0;
}
