// abcd-early-exit: Options::first_contact ("do they touch at all?") against
// the full query, frame by frame on the bundled scenes, in one World each,
// interleaved and repeated; only frames where something collides count.
// Checks that early exit reports the same colliding object pairs, each with
// the full query's first pair, and writes one CSV row a frame and mode.
//   abcd-early-exit [--frames N] [--repeat R] [--out FILE] [scenes...]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "abcd/context.hpp"
#include "abcd/error.hpp"
#include "abcd/scene.hpp"
#include "abcd/world.hpp"
#include "data_dir.hpp"

namespace {

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double ms(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// What the command line asks for.
struct Settings {
    std::vector<std::string> files;
    int frames = 0, repeat = 5;
    std::string out = "early_exit.csv";
};

// The exit status where the command line ends the run (--help, a bad
// option); none where the run goes on.
std::optional<int> parse(int argc, char** argv, Settings& s)
{
    CLI::App app{"abcd-early-exit: first_contact against the full query on the bundled scenes"};
    app.add_option("scenes", s.files, "scene files (default: the bundled scenes)");
    app.add_option("--frames", s.frames, "frames a scene (default: the scene's count)")->check(CLI::PositiveNumber);
    app.add_option("--repeat", s.repeat, "queries a frame and variant, alternating (median kept)")
        ->capture_default_str()
        ->check(CLI::Range(1, 1000));
    app.add_option("--out", s.out, "the CSV file")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    return std::nullopt;
}

// What early exit promises: the full query's colliding object pairs, each
// with the full query's first pair.
bool agrees(const abcd::Frame& full, const abcd::Frame& first)
{
    bool same = full.collisions.size() == first.collisions.size();
    for (std::size_t k = 0; same && k < full.collisions.size(); ++k)
        same = full.collisions[k].a == first.collisions[k].a && full.collisions[k].b == first.collisions[k].b &&
               first.collisions[k].result.pairs.size() == 1 &&
               first.collisions[k].result.pairs[0] == full.collisions[k].result.pairs[0];
    return same;
}

// Medians of one frame's repeated queries: wall and narrow-phase ms, full and first contact.
struct Times {
    double full_ms, first_ms, full_narrow_ms, first_narrow_ms;
};

// The worlds stand at the frame to time: only the queries repeat.
Times time_frame(abcd::World& full_world, const abcd::Options& full, abcd::World& first_world,
                 const abcd::Options& first, int repeat)
{
    std::vector<double> tf, te, nf, ne;
    for (int r = 0; r < repeat; ++r) {
        // Alternate which goes first, so neither always finds a warm cache.
        for (int k = 0; k < 2; ++k) {
            const bool early = (k == 0) == (r % 2 == 1);
            const auto start = std::chrono::steady_clock::now();
            const abcd::Frame frame = early ? first_world.collide(first) : full_world.collide(full);
            (early ? te : tf).push_back(ms(start));
            (early ? ne : nf).push_back(frame.stats.narrowphase_ms);
        }
    }
    return {median(tf), median(te), median(nf), median(ne)};
}

// One scene in one mode: a CSV row per colliding frame and a line of medians
// on stdout; false (and why on stderr) where first_contact disagrees, which
// ends the run.
bool compare(const abcd::Context& context, const std::string& file, abcd::Mode mode, const Settings& s,
             std::ostream& csv)
{
    // A scene follows one world: one each.
    abcd::Scene scene = abcd::Scene::load(file), scene_first = abcd::Scene::load(file);
    abcd::World full_world(context), first_world(context);
    abcd::Options full;
    full.mode = mode;
    full.resolution = mode == abcd::Mode::Fast ? 128 : 64;
    abcd::Options first = full;
    first.first_contact = true;
    const char* mode_name = mode == abcd::Mode::Fast ? "fast 128" : "conservative 64";
    const int count = s.frames > 0 ? std::min(s.frames, scene.frames()) : scene.frames();
    std::vector<double> full_ms, first_ms, ratios;
    for (int f = 0; f < count; ++f) {
        scene.apply(f, full_world);
        scene_first.apply(f, first_world);
        abcd::Frame a = full_world.collide(full), b = first_world.collide(first);  // warm-up
        if (a.collisions.empty()) continue;
        if (!agrees(a, b)) {
            std::fprintf(stderr, "abcd-early-exit: %s frame %d: first_contact disagrees with the full query\n",
                         file.c_str(), f);
            return false;
        }
        const Times t = time_frame(full_world, full, first_world, first, s.repeat);
        std::size_t pairs = 0;
        for (const auto& c : a.collisions) pairs += c.result.pairs.size();
        full_ms.push_back(t.full_ms);
        first_ms.push_back(t.first_ms);
        ratios.push_back(first_ms.back() / full_ms.back());
        csv << scene.name() << ',' << mode_name << ',' << f << ',' << a.collisions.size() << ',' << pairs << ','
            << full_ms.back() << ',' << first_ms.back() << ',' << t.full_narrow_ms << ',' << t.first_narrow_ms << '\n';
    }
    std::printf("%-14s %-14s %7zu %10.2f %10.2f %7.3f\n", scene.name().c_str(), mode_name, full_ms.size(),
                median(full_ms), median(first_ms), median(ratios));
    std::fflush(stdout);
    return true;
}

}  // namespace

int main(int argc, char** argv)
{
    Settings settings;
    if (const std::optional<int> status = parse(argc, argv, settings)) return *status;
    try {
        if (settings.files.empty()) {
            for (const auto& entry : std::filesystem::directory_iterator(bench::data_dir() / "scenes"))
                if (entry.path().extension() == ".json") settings.files.push_back(entry.path().string());
            std::sort(settings.files.begin(), settings.files.end());
        }
        abcd::Context context = abcd::Context::create();
        std::ofstream csv(settings.out);
        csv << "scene,mode,frame,object_pairs,full_pairs,full_ms,first_contact_ms,full_narrow_ms,first_contact_narrow_"
               "ms\n";
        std::printf("%-14s %-14s %7s %10s %10s %7s\n", "scene", "mode", "frames", "full ms", "first ms", "ratio");
        for (const auto& file : settings.files)
            for (const abcd::Mode mode : {abcd::Mode::Fast, abcd::Mode::Conservative})
                if (!compare(context, file, mode, settings, csv)) return 1;
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "abcd-early-exit: %s\n", e.what());
        return 1;
    }
    return 0;
}
