// Determinism: every frame of every bundled scene, run in one World with each
// A-buffer, gives the pairs whose hashes are committed in
// tests/data/scene_hashes.txt (made on llvmpipe; another renderer rasterizes
// differently, so there only the two A-buffers are compared with each other).
// ABCD_WRITE_SCENE_HASHES=FILE writes the file instead of comparing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "abcd/scene.hpp"
#include "abcd/world.hpp"
#include "gl_fixture.hpp"

using namespace abcd;

namespace {

// FNV-1a over the frame's object pairs and their sorted triangle pairs.
struct Hash {
    std::uint64_t value = 14695981039346656037ull;
    void add(std::uint32_t x)
    {
        for (int i = 0; i < 4; ++i) value = (value ^ ((x >> (8 * i)) & 0xffu)) * 1099511628211ull;
    }
};

std::uint64_t frame_hash(const Frame& frame)
{
    Hash h;
    for (const ObjectResult& c : frame.collisions) {
        h.add(c.a);
        h.add(c.b);
        h.add(static_cast<std::uint32_t>(c.result.pairs.size()));
        for (const auto& p : c.result.pairs) {
            h.add(p.a);
            h.add(p.b);
        }
    }
    return h.value;
}

// "scene frame hash" lines, keyed by "scene frame".
std::map<std::string, std::string> scene_hashes(const std::string& path, std::string& renderer)
{
    std::map<std::string, std::string> out;
    std::ifstream in(path);
    std::string line;
    std::getline(in, renderer);  // "# renderer ..."
    while (std::getline(in, line)) {
        std::istringstream fields(line);
        std::string scene, frame, hash;
        if (fields >> scene >> frame >> hash) out[scene + " " + frame] = hash;
    }
    return out;
}

}  // namespace

TEST_CASE("every frame of every bundled scene gives the committed pairs, with both A-buffers", "[determinism][slow]")
{
    const std::string committed = std::string(ABCD_SOURCE_DIR) + "/tests/data/scene_hashes.txt";
    const char* write = std::getenv("ABCD_WRITE_SCENE_HASHES");
    std::string file_renderer;
    const auto expected = scene_hashes(committed, file_renderer);
    const std::string renderer = "# renderer " + test::context().renderer();
    const bool compare_to_file = !write && file_renderer == renderer;
    if (!write) REQUIRE(!expected.empty());
    std::ostringstream made;
    made << renderer << '\n';
    std::size_t frames = 0;
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(ABCD_DATA_DIR) + "/scenes"))
        if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const auto& path : files) {
        const std::string name = path.stem().string();
        std::map<int, std::uint64_t> lists;
        for (ABufferKind kind : {ABufferKind::Lists, ABufferKind::Stencil}) {
            Scene scene = Scene::load(path);
            World world(test::context());
            // The paper's fast mode at its 128 pixels, as when the hashes were
            // committed: its pairs depend on every stage of the pipeline.
            Options options;
            options.mode = Mode::Fast;
            options.resolution = 128;
            options.abuffer = kind;
            for (int f = 0; f < scene.frames(); ++f) {
                scene.apply(f, world);
                const Frame frame = world.collide(options);
                INFO(name << " frame " << f << (kind == ABufferKind::Lists ? " lists" : " stencil"));
                // No bound reached: only the fast mode's own sampling.
                REQUIRE(frame.stats.incomplete_reasons().size() == (frame.stats.point_sampled ? 1u : 0u));
                const std::uint64_t hash = frame_hash(frame);
                if (kind == ABufferKind::Lists) {
                    lists[f] = hash;
                    char text[32];
                    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
                    made << name << ' ' << f << ' ' << text << '\n';
                    if (compare_to_file) {
                        const auto it = expected.find(name + " " + std::to_string(f));
                        REQUIRE(it != expected.end());
                        CHECK(it->second == text);
                    }
                    ++frames;
                } else {
                    CHECK(hash == lists[f]);
                }
            }
        }
    }
    CHECK(frames > 300);
    if (compare_to_file) CHECK(frames == expected.size());
    if (write) std::ofstream(write) << made.str();
}
