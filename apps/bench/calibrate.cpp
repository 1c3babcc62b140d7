// abcd-calibrate: measures resolution 0's cost model on this renderer. For a
// set of mesh pairs it times warm conservative queries (fragment lists) at
// every side the model prices (SideChooser), refits the model's prices per
// item by least squares on relative error, and reports per pair the fastest
// side measured, the side the library chooses and the side the refit prices
// would choose. The prices in lib/src/pipeline/resolution.cpp came from this program
// on llvmpipe (docs/settings.md, "The resolution"); on another renderer its
// output says whether they still choose well, and what to put there.
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "abcd/context.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/mesh_file.hpp"
#include "abcd/scene.hpp"
#include "abcd/shapes.hpp"
#include "data_dir.hpp"
#include "pipeline/broadphase.hpp"
#include "pipeline/resolution.hpp"
#include "pipeline/view.hpp"
#include "poses.hpp"
#include "shapes.hpp"

namespace {

using namespace abcd;
using namespace abcd::detail;
using test::box_mesh;
using test::fit;

double now_ms()
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

std::vector<glm::dvec3> posed(const Mesh& m, const Pose& p)
{
    std::vector<glm::dvec3> out;
    for (const glm::vec3& v : m.positions) out.push_back(glm::dvec3(p * glm::dvec4(glm::dvec3(v), 1.0)));
    return out;
}

struct Case {
    std::string name;
    Mesh a, b;
    Pose pose_a{1.0}, pose_b{1.0};
    bool self = false;
};

std::vector<Case> cases(const std::filesystem::path& models)
{
    const Mesh bunny = load_mesh(bench::data_dir() / "bunny.obj");
    std::vector<Case> list;
    list.push_back({"bunny x turned bunny", bunny, bunny, Pose(1.0),
                    glm::rotate(glm::translate(Pose(1.0), {0.4, 0.05, 0.1}), glm::radians(40.0), glm::dvec3(0, 1, 0))});
    list.push_back({"bunny x bunny, grazing", bunny, bunny, Pose(1.0), glm::translate(Pose(1.0), {1.2, 0.1, 0.0})});
    if (std::filesystem::exists(models / "OFF/Wuson.off")) {
        const Mesh wuson = load_mesh(models / "OFF/Wuson.off"), spider = load_mesh(models / "OBJ/spider.obj");
        list.push_back({"Wuson x spider", wuson, spider, fit(wuson, 2.0, {0, 0, 0}),
                        fit(spider, 2.0, {0.6, 0.2, 0.0}, 30.0, {1, 1, 0})});
        list.push_back(
            {"bunny x Wuson, deep", bunny, wuson, fit(bunny, 2.0, {0, 0, 0}), fit(wuson, 2.0, {0.05, 0.02, 0}, 90.0)});
    }
    for (const int n : {2000, 20000, 80000}) {
        const int rings = static_cast<int>(std::sqrt(n / 4.0));
        const Mesh s = uv_sphere({0.5, rings, static_cast<int>(n / (2.0 * (rings - 1)))});
        list.push_back(
            {"spheres of " + std::to_string(s.triangles.size()), s, s, Pose(1.0),
             glm::rotate(glm::translate(Pose(1.0), {0.3, 0.02, 0.01}), glm::radians(7.0), glm::dvec3(0.3, 1.0, 0.2))});
    }
    const Mesh c = capsule();
    list.push_back({"capsules of 360", c, c, Pose(1.0),
                    glm::rotate(glm::translate(Pose(1.0), {0.15, 0.1, 0.0}), glm::radians(30.0), glm::dvec3(0, 0, 1))});
    list.push_back({"bunny on a ground", bunny, ground_grid(), fit(bunny, 1.0, {0, 0.3, 0}), Pose(1.0)});
    Mesh t1, t2;
    t1.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    t1.triangles = {{0, 1, 2}};
    t2.positions = {{0.2f, 0.2f, -0.5f}, {0.3f, 0.2f, 0.5f}, {0.2f, 0.35f, 0.5f}};
    t2.triangles = {{0, 1, 2}};
    list.push_back({"two triangles", t1, t2});
    list.push_back({"boxes of 12", box_mesh({0, 0, 0}, {1, 1, 1}), box_mesh({0.5f, 0.3f, 0.2f}, {1.5f, 1.3f, 1.2f})});
    const Mesh grid = ground_grid({1.0, 1.0, 16, 16});
    list.push_back(
        {"grids of 512, crossing", grid, grid, Pose(1.0),
         glm::rotate(glm::translate(Pose(1.0), {0.05, 0.0, 0.02}), glm::radians(10.0), glm::dvec3(1, 0, 0))});
    list.push_back({"spike through a cloth", spike(), cloth_patch({1.0, 1.0, 41, 41}),
                    glm::translate(Pose(1.0), {0.0, -0.2, 0.0}), Pose(1.0)});
    Scene scene = Scene::load(bench::data_dir() / "scenes/d_cloth_self.json");
    const SceneObject& cloth = scene.frame(40)[0];
    const Mesh folded{{cloth.mesh.positions.begin(), cloth.mesh.positions.end()},
                      {cloth.mesh.triangles.begin(), cloth.mesh.triangles.end()}};
    list.push_back({"cloth folded on itself", folded, folded, cloth.pose, cloth.pose, true});
    return list;
}

struct Point {
    std::size_t case_index;
    CellEstimate estimate;
    double ms = 0.0;
};

// Least squares of ms * 1000 on [1, triangles, fragments, pixels, pair
// steps], each row weighted by 1 / its time (relative error), by the normal
// equations.
std::array<double, 5> fit_prices(const std::vector<Point>& points)
{
    double a[5][6] = {};
    for (const Point& p : points) {
        const double us = p.ms * 1000.0, w = 1.0 / us;
        const double x[5] = {w, p.estimate.triangles * w, p.estimate.fragments * w, p.estimate.pixels * w,
                             p.estimate.pair_steps * w};
        for (int i = 0; i < 5; ++i) {
            for (int j = 0; j < 5; ++j) a[i][j] += x[i] * x[j];
            a[i][5] += x[i] * us * w;
        }
    }
    for (int c = 0; c < 5; ++c) {
        int pivot = c;
        for (int r = c + 1; r < 5; ++r)
            if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
        std::swap(a[c], a[pivot]);
        for (int r = 0; r < 5; ++r) {
            if (r == c || a[c][c] == 0.0) continue;
            const double f = a[r][c] / a[c][c];
            for (int k = c; k < 6; ++k) a[r][k] -= f * a[c][k];
        }
    }
    std::array<double, 5> out{};
    for (int i = 0; i < 5; ++i) out[i] = a[i][i] != 0.0 ? a[i][5] / a[i][i] : 0.0;
    return out;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app{"abcd-calibrate: resolution 0's cost model against measured query times on this renderer"};
    std::string models = "/usr/share/assimp/models", csv;
    int repeats = 15;
    app.add_option("--models", models, "assimp's test models (Wuson, spider), if installed")->capture_default_str();
    app.add_option("--repeat", repeats, "warm queries timed per side (median)")->capture_default_str();
    app.add_option("--csv", csv, "also write every measured point to this file");
    CLI11_PARSE(app, argc, argv);
    try {
        Context context = Context::create();
        Detector detector(context);
        const std::vector<Case> list = cases(models);
        std::vector<Point> points;
        std::vector<int> chosen;
        for (std::size_t i = 0; i < list.size(); ++i) {
            const Case& c = list[i];
            const auto world_a = posed(c.a, c.pose_a), world_b = posed(c.b, c.pose_b);
            const Aabb roi = c.self ? bounds(world_a) : *overlap(bounds(world_a), bounds(world_b));
            const glm::dvec3 extent = roi.extent();
            SideChooser chooser(roi, std::max({extent.x, extent.y, extent.z}), view_bases(roi, Axis::Auto, 1).front(),
                                512);
            chooser.add(world_a, c.a.triangles);
            if (!c.self) chooser.add(world_b, c.b.triangles);
            chosen.push_back(chooser.cheapest());
            const bool large = c.a.triangles.size() > 30000;
            int k = 0;
            for (const CellEstimate& e : chooser.estimates()) {
                const bool thinned = large && k++ % 2 && e.side != chosen.back();
                if (e.side > 256 || thinned) continue;
                Options options;
                options.resolution = e.side;
                std::vector<double> times;
                for (int r = 0; r < (large ? 5 : repeats) + 2; ++r) {
                    const double start = now_ms();
                    (void)(c.self ? detector.collide_self(c.a, c.pose_a, options)
                                  : detector.collide(c.a, c.pose_a, c.b, c.pose_b, options));
                    if (r >= 2) times.push_back(now_ms() - start);
                }
                points.push_back({i, e, median(times)});
            }
        }
        const auto prices = fit_prices(points);
        std::printf("%s\nrefit prices, us: per query %.3g, triangle %.3g, fragment %.3g, pixel %.3g, pair step %.3g\n",
                    context.renderer().c_str(), prices[0], prices[1], prices[2], prices[3], prices[4]);
        std::printf("%-26s %18s %24s %24s\n", "pair", "fastest side, ms", "library's side, ms, x",
                    "refit's side, ms, x");
        double worst = 1.0;
        for (std::size_t i = 0; i < list.size(); ++i) {
            const Point *best = nullptr, *library = nullptr, *refit = nullptr;
            double lowest = HUGE_VAL;
            for (const Point& p : points) {
                if (p.case_index != i) continue;
                if (!best || p.ms < best->ms) best = &p;
                if (p.estimate.side == chosen[i]) library = &p;
                const CellEstimate& e = p.estimate;
                const double cost =
                    prices[1] * e.triangles + prices[2] * e.fragments + prices[3] * e.pixels + prices[4] * e.pair_steps;
                if (e.fragments >= 3.5 * e.triangles && cost < lowest) {
                    lowest = cost;
                    refit = &p;
                }
            }
            if (!best) continue;
            const auto shown = [&](const Point* p) {
                char text[64];
                if (p)
                    std::snprintf(text, sizeof text, "%4d %9.3f %5.2f", p->estimate.side, p->ms, p->ms / best->ms);
                else
                    std::snprintf(text, sizeof text, "%4d (not timed)", chosen[i]);
                return std::string(text);
            };
            if (library) worst = std::max(worst, library->ms / best->ms);
            std::printf("%-26s %4d %13.3f %24s %24s\n", list[i].name.c_str(), best->estimate.side, best->ms,
                        shown(library).c_str(), shown(refit).c_str());
        }
        std::printf("library's side: at most %.2f times the fastest side measured\n", worst);
        if (!csv.empty()) {
            std::ofstream out(csv);
            out << "pair,side,ms,triangles,fragments,pixels,pair_steps,estimated_us,chosen\n";
            for (const Point& p : points)
                out << list[p.case_index].name << ',' << p.estimate.side << ',' << p.ms << ',' << p.estimate.triangles
                    << ',' << p.estimate.fragments << ',' << p.estimate.pixels << ',' << p.estimate.pair_steps << ','
                    << p.estimate.cost_us << ',' << chosen[p.case_index] << '\n';
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "abcd-calibrate: %s\n", e.what());
        return 1;
    }
    return 0;
}
