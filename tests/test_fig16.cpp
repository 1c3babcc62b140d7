// The data of the paper's Fig. 16 for abcd (hidden: docs/fig16.sh runs it):
// miss ratio and time against the A-buffer side on a deep interpenetration
// of two real meshes, for each mode, written as CSV to $ABCD_FIG16_CSV.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "abcd/detector.hpp"
#include "gl_fixture.hpp"
#include "poses.hpp"
#include "reference.hpp"
#include "test_options.hpp"

using namespace abcd;

TEST_CASE("Fig. 16: miss ratio and time against A-buffer side", "[.][fig16]")
{
    const char* path = std::getenv("ABCD_FIG16_CSV");
    REQUIRE(path != nullptr);
    std::ofstream csv(path);
    REQUIRE(csv);
    Detector detector(test::context());
    const auto deep = test::deep_interpenetration();
    const auto truth = test::exact_pairs(deep);
    csv << "# " << test::context().renderer() << "; bunny (" << deep.a.triangles.size() << ") x Wuson ("
        << deep.b.triangles.size() << "), " << truth.size() << " colliding pairs; median of 5 runs\n";
    csv << "method,side,miss_ratio,hit_ratio,total_ms,gpu_surface_ms,gpu_pcs_ms,pcs_unique,passes,complete\n";

    struct Method {
        const char* name;
        Mode mode;
        int views;
    };
    const Method methods[] = {
        {"fast-1-view", Mode::Fast, 1}, {"fast-3-views", Mode::Fast, 3}, {"conservative", Mode::Conservative, 1}};
    for (const Method& m : methods)
        for (int side : {0, 32, 64, 128, 256, 512, 1024}) {
            Options options = test::options();
            options.mode = m.mode;
            options.views = m.views;
            options.resolution = side;
            detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);  // warm-up
            std::vector<Result> runs;
            for (int run = 0; run < 5; ++run)
                runs.push_back(detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options));
            std::sort(runs.begin(), runs.end(),
                      [](const Result& l, const Result& r) { return l.stats.total_ms < r.stats.total_ms; });
            const Result& r = runs[2];
            const auto acc = test::accuracy(r.pairs, truth);
            CHECK(acc.false_positives == 0);
            csv << m.name << (side == 0 ? "-auto" : "") << ',' << r.stats.resolution << ',' << 1.0 - acc.hit_ratio()
                << ',' << acc.hit_ratio() << ',' << r.stats.total_ms << ',' << r.stats.gpu_surface_ms << ','
                << r.stats.gpu_pcs_ms << ',' << r.stats.pcs_unique << ',' << r.stats.passes << ','
                << (r.stats.complete() ? 1 : 0) << '\n';
        }
}
