#include "volume_table.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <numbers>
#include <optional>
#include <vector>

#include "abcd/detector.hpp"
#include "abcd/mesh_file.hpp"
#include "abcd/shapes.hpp"
#include "data_dir.hpp"
#include "exact_volume.hpp"
#include "shapes.hpp"  // tests/: box_mesh
#include "timing.hpp"

namespace fs = std::filesystem;

namespace bench {
namespace {

using Clock = std::chrono::steady_clock;

struct Pair {
    std::string name;
    abcd::Mesh a, b;
    abcd::Pose pose_a{1.0}, pose_b{1.0};
    std::optional<double> analytic;  // the closed form, where there is one (the spheres' lens)
};

// The lens of two balls of radius r whose centres are d apart (d < 2r).
double lens_volume(double r, double d) { return std::numbers::pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12.0; }

// A UV sphere of radius 0.5 and about `triangles` triangles, its rings and
// segments in the ratio that keeps its quads square at the equator.
abcd::Mesh sphere_of(std::size_t triangles)
{
    const int rings = std::max(3, static_cast<int>(std::round(std::sqrt(double(triangles) / 4.0))));
    const int segments = static_cast<int>(std::round(double(triangles) / (2.0 * (rings - 1))));
    return abcd::uv_sphere({0.5, rings, std::max(3, segments)});
}

// The accuracy tests' kinds of pair: the bunny against a moved and turned
// copy, the same deeper, two spheres of known lens and two boxes, one
// turned off the view axes (an axis-aligned pair would be exact at any
// resolution and say nothing).
std::vector<Pair> pairs(bool quick)
{
    const abcd::Mesh bunny = abcd::load_mesh(data_dir() / "bunny.obj");
    std::vector<Pair> list;
    list.push_back({"bunny pair", bunny, bunny, abcd::Pose(1.0),
                    abcd::translation({2.0, 1.0, 0.5}) * abcd::rotation(30.0, {0.2, 1.0, 0.1}), std::nullopt});
    if (!quick)
        list.push_back({"deep bunny pair", bunny, bunny, abcd::Pose(1.0),
                        abcd::translation({0.6, 0.3, 0.2}) * abcd::rotation(12.0, {1.0, 0.4, 0.2}), std::nullopt});
    if (!quick) {
        // Fine enough that the mesh's lens is within 0.1% of the ball's, so
        // that both references can be shown.
        const double r = 0.5, d = 0.5;
        const abcd::Mesh sphere = abcd::uv_sphere({r, 96, 192});
        list.push_back({"spheres", sphere, sphere, abcd::Pose(1.0),
                        abcd::translation({d, 0.0, 0.0}) * abcd::rotation(17.0, {0.3, 1.0, 0.2}), lens_volume(r, d)});
    }
    const abcd::Mesh box = abcd::test::box_mesh({0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f});
    list.push_back({"boxes", box, box, abcd::Pose(1.0),
                    abcd::translation({0.5, 0.3, 0.2}) * abcd::rotation(30.0, {1.0, 2.0, 3.0}), std::nullopt});
    return list;
}

// A method's wall and process CPU ms over the timed rounds.
struct Timing {
    std::vector<double> ms, cpu;
    void add(double wall, double process)
    {
        ms.push_back(wall);
        cpu.push_back(process);
    }
};

// Times `run` once, into `timing` when `keep`.
void timed(const std::function<void()>& run, Timing& timing, bool keep)
{
    const double cpu = cpu_ms();
    const auto start = Clock::now();
    run();
    const double wall = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    if (keep) timing.add(wall, cpu_ms() - cpu);
}

// Rounds of every method in turn, the first one further along each round
// (so that none always follows the same), after a warm-up round that is
// not kept: llvmpipe compiles its pipelines at their first draw.
void interleave(const std::vector<std::function<void()>>& methods, std::vector<Timing>& timings, int rounds)
{
    timings.assign(methods.size(), {});
    for (int round = 0; round <= rounds; ++round)
        for (std::size_t k = 0; k < methods.size(); ++k) {
            const std::size_t m = (k + static_cast<std::size_t>(round)) % methods.size();
            timed(methods[m], timings[m], round > 0);
        }
}

struct Row {
    std::string pair;
    std::size_t triangles_a = 0, triangles_b = 0;
    int resolution = 0;
    double ms = 0, cpu_ms = 0;
    abcd::VolumeResult result;
    double exact = 0, cgal_ms = 0, cgal_cpu_ms = 0, collide_ms = 0;
    double setup_ms = 0, gpu_wall_ms = 0, gradient_ms = 0;  // the volume's stages (VolumeStats), medians
    std::optional<double> analytic;

    double error() const { return std::abs(result.volume - exact) / exact; }
    double bracket() const { return (result.upper - result.lower) / exact; }
    bool holds() const { return result.lower <= exact && exact <= result.upper; }
};

// The resolution the conservative pair query runs at for the ratio: the
// volume's default, so that the two are compared at the same pixels.
constexpr int kCollideResolution = 128;

// One pair: CGAL, the pair query at kCollideResolution and the volume at
// each resolution, interleaved; a row a resolution.
std::vector<Row> measure(abcd::Detector& detector, const Pair& p, const std::vector<int>& resolutions, int rounds,
                         bool collide)
{
    std::vector<Row> rows(resolutions.size());
    std::vector<std::vector<abcd::VolumeStats>> stats(resolutions.size());  // a round each, the warm-up first
    double exact = 0.0;
    std::vector<std::function<void()>> methods;
    methods.push_back([&] { exact = exact_intersection_volume(p.a, p.pose_a, p.b, p.pose_b); });
    if (collide)
        methods.push_back([&] {
            abcd::Options options;
            options.resolution = kCollideResolution;
            (void)detector.collide(p.a, p.pose_a, p.b, p.pose_b, options);
        });
    for (std::size_t i = 0; i < resolutions.size(); ++i)
        methods.push_back([&, i] {
            abcd::VolumeOptions options;
            options.resolution = resolutions[i];
            rows[i].result = detector.intersection_volume(p.a, p.pose_a, p.b, p.pose_b, options);
            stats[i].push_back(rows[i].result.stats);
        });
    std::vector<Timing> t;
    interleave(methods, t, rounds);
    const std::size_t first = collide ? 2 : 1;
    for (std::size_t i = 0; i < resolutions.size(); ++i) {
        Row& r = rows[i];
        r.pair = p.name;
        r.triangles_a = p.a.triangles.size();
        r.triangles_b = p.b.triangles.size();
        r.resolution = resolutions[i];
        r.ms = median(t[first + i].ms);
        r.cpu_ms = median(t[first + i].cpu);
        r.exact = exact;
        r.cgal_ms = median(t[0].ms);
        r.cgal_cpu_ms = median(t[0].cpu);
        r.collide_ms = collide ? median(t[1].ms) : 0.0;
        r.analytic = p.analytic;
        auto stage = [&](double abcd::VolumeStats::*field) {
            std::vector<double> v;
            for (std::size_t k = 1; k < stats[i].size(); ++k) v.push_back(stats[i][k].*field);
            return median(v);
        };
        r.setup_ms = stage(&abcd::VolumeStats::setup_ms);
        r.gpu_wall_ms = stage(&abcd::VolumeStats::gpu_wall_ms);
        r.gradient_ms = stage(&abcd::VolumeStats::gradient_ms);
    }
    return rows;
}

// Times, the volume's among them (setup, GPU wall, gradient ms), are
// medians over the rounds; deep_pixels is the last round's query's.
void write_table(const fs::path& file, const std::vector<Row>& rows)
{
    std::ofstream out(file);
    out << "pair,triangles_a,triangles_b,resolution,time_ms,cpu_ms,volume,lower,upper,exact,rel_error,bracket_rel,"
           "holds,analytic,cgal_ms,cgal_cpu_ms,collide128_ms,time_over_collide128,cgal_over_time,deep_pixels,"
           "setup_ms,gpu_wall_ms,gradient_ms\n";
    out.precision(10);
    for (const Row& r : rows) {
        out << r.pair << ',' << r.triangles_a << ',' << r.triangles_b << ',' << r.resolution << ',' << r.ms << ','
            << r.cpu_ms << ',' << r.result.volume << ',' << r.result.lower << ',' << r.result.upper << ',' << r.exact
            << ',' << r.error() << ',' << r.bracket() << ',' << (r.holds() ? 1 : 0) << ',';
        if (r.analytic) out << *r.analytic;
        out << ',' << r.cgal_ms << ',' << r.cgal_cpu_ms << ',' << r.collide_ms << ','
            << (r.collide_ms > 0 ? r.ms / r.collide_ms : 0.0) << ',' << r.cgal_ms / r.ms << ','
            << r.result.stats.deep_pixels << ',' << r.setup_ms << ',' << r.gpu_wall_ms << ',' << r.gradient_ms << '\n';
    }
}

void write_sizes(const fs::path& file, const std::vector<Row>& rows)
{
    std::ofstream out(file);
    out << "triangles_a,triangles_b,resolution,time_ms,cpu_ms,cgal_ms,cgal_cpu_ms,cgal_over_time,rel_error,"
           "bracket_rel,holds\n";
    for (const Row& r : rows)
        out << r.triangles_a << ',' << r.triangles_b << ',' << r.resolution << ',' << r.ms << ',' << r.cpu_ms << ','
            << r.cgal_ms << ',' << r.cgal_cpu_ms << ',' << r.cgal_ms / r.ms << ',' << r.error() << ',' << r.bracket()
            << ',' << (r.holds() ? 1 : 0) << '\n';
}

// Three panels: the estimate's error and the bracket's width against time
// (a line a pair, a point a resolution), and both methods' time against
// the triangle count. Errors below 1e-6 are drawn at 1e-6: a log axis has
// no zero.
void write_chart(const fs::path& file, const std::vector<std::string>& names, const std::string& machine)
{
    std::ofstream g(file);
    g << "# Written by abcd-bench; run in this folder: gnuplot volume.gnuplot\n"
      << "set datafile separator ','\nset terminal pngcairo noenhanced size 1500,500 font ',10'\nset grid\n"
      << "set format y '%g'\nset output 'volume.png'\nset multiplot layout 1,3 title 'intersection volume against CGAL "
         "corefinement ("
      << machine << "); points: resolutions 32, 64, 128, 256'\nset logscale xy\nset key bottom left font ',9'\n"
      << "array P[" << names.size() << "]\n";
    for (std::size_t i = 0; i < names.size(); ++i) g << "P[" << i + 1 << "] = '" << names[i] << "'\n";
    g << "set xlabel 'median ms (volume + gradient)'\nset ylabel 'relative error of the estimate'\n"
      << "set title 'estimate against the exact volume'\n"
      << "plot for [i=1:|P|] 'volume.csv' using (strcol(1) eq P[i] ? $5 : 1/0):($11 > 1e-6 ? $11 : 1e-6) with "
         "linespoints lw 1.5 pt 7 title P[i], 0.01 with lines dt 2 lc rgb '#808080' title '1%'\n"
      << "set ylabel 'bracket width / exact volume'\nset title 'the bracket [lower, upper]'\n"
      << "plot for [i=1:|P|] 'volume.csv' using (strcol(1) eq P[i] ? $5 : 1/0):12 with linespoints lw 1.5 pt 7 "
         "title P[i]\n"
      << "set xlabel 'triangles of the growing sphere'\nset ylabel 'median ms'\n"
      << "set title 'a growing sphere against a fixed one'\nset key top left\n"
      << "plot 'volume-sizes.csv' using 1:4 with linespoints lw 1.5 pt 7 title 'abcd volume + gradient', '' using "
         "1:6 with linespoints lw 1.5 pt 5 title 'CGAL corefinement + volume'\n"
      << "unset multiplot\n";
}

void print(const std::vector<Row>& rows, const std::vector<Row>& sizes, const fs::path& dir)
{
    std::printf("\n%-16s %7s %5s %9s %9s %9s %9s %8s %6s %9s %9s %8s\n", "volume pair", "tris", "res", "wall ms",
                "CPU ms", "error %", "bracket %", "holds", "", "CGAL ms", "/pair128", "CGAL/us");
    for (const Row& r : rows)
        std::printf("%-16s %7zu %5d %9.2f %9.2f %9.4f %9.3f %8s %6s %9.2f %9.2f %8.2f\n", r.pair.c_str(),
                    r.triangles_a + r.triangles_b, r.resolution, r.ms, r.cpu_ms, 100 * r.error(), 100 * r.bracket(),
                    r.holds() ? "yes" : "NO", "", r.cgal_ms, r.collide_ms > 0 ? r.ms / r.collide_ms : 0.0,
                    r.cgal_ms / r.ms);
    std::printf("\n%-10s %-10s %9s %9s %9s\n", "sphere A", "sphere B", "abcd ms", "CGAL ms", "CGAL/us");
    for (const Row& r : sizes)
        std::printf("%-10zu %-10zu %9.2f %9.2f %9.2f\n", r.triangles_a, r.triangles_b, r.ms, r.cgal_ms,
                    r.cgal_ms / r.ms);
    std::printf("volume results in %s\n", dir.string().c_str());
}

}  // namespace

void run_volume_table(const abcd::Context& context, bool quick, const fs::path& dir, const std::string& machine)
{
    abcd::Detector detector(context);
    const std::vector<int> resolutions = quick ? std::vector<int>{64} : std::vector<int>{32, 64, 128, 256};
    std::vector<Row> rows;
    std::vector<std::string> names;
    for (const Pair& p : pairs(quick)) {
        auto more = measure(detector, p, resolutions, quick ? 2 : 7, true);
        rows.insert(rows.end(), more.begin(), more.end());
        names.push_back(p.name);
    }
    // The sweep: a sphere of growing size against a fixed one of 20K
    // triangles (80K against it: 100K in all, near the 82K + 20K), at the default
    // resolution. Fewer rounds: CGAL takes seconds at the top.
    std::vector<Row> sizes;
    const abcd::Mesh fixed = sphere_of(quick ? 2000 : 20000);
    for (const std::size_t n :
         quick ? std::vector<std::size_t>{2000} : std::vector<std::size_t>{2000, 8000, 32000, 80000, 128000}) {
        const Pair p{"sweep",
                     sphere_of(n),
                     fixed,
                     abcd::Pose(1.0),
                     abcd::translation({0.45, 0.2, 0.1}) * abcd::rotation(17.0, {0.3, 1.0, 0.2}),
                     std::nullopt};
        auto more = measure(detector, p, {128}, quick ? 1 : 3, false);
        sizes.insert(sizes.end(), more.begin(), more.end());
    }
    write_table(dir / "volume.csv", rows);
    write_sizes(dir / "volume-sizes.csv", sizes);
    write_chart(dir / "volume.gnuplot", names, machine);
    print(rows, sizes, dir);
}

bool draw_volume_chart(const fs::path& dir)
{
    const std::string command = "cd '" + dir.string() + "' && gnuplot volume.gnuplot";
    if (std::system(command.c_str()) == 0) return true;
    std::fprintf(stderr, "abcd-bench: gnuplot failed (%s, its message above); volume.png not drawn\n", command.c_str());
    return false;
}

}  // namespace bench
