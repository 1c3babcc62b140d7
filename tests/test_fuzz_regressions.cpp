// Inputs the fuzzers of tests/fuzz found trouble with (docs/fuzzing.md), kept
// so that the fix stays: each file either loads or is refused with an
// abcd::Error, quickly. A hang shows up as this case timing out.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "abcd/error.hpp"
#include "abcd/mesh.hpp"
#include "abcd/mesh_file.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kRegressions = fs::path(ABCD_DATA_DIR) / "fuzz-regressions";

// Loads `path`; true if it loaded, false if abcd::Error refused it. Any other
// exception fails the case.
bool loads(const fs::path& path)
{
    try {
        const abcd::Mesh mesh = abcd::load_mesh(path);
        CHECK_NOTHROW(abcd::validate(mesh, path.filename().string()));
        return true;
    } catch (const abcd::Error& e) {
        CHECK(std::string(e.what()).find(path.filename().string()) != std::string::npos);
        return false;
    } catch (const std::exception& e) {
        FAIL("not an abcd::Error: " << e.what());
    }
    return false;
}

}  // namespace

TEST_CASE("fuzz_mesh regressions load or throw abcd::Error", "[fuzz][mesh]")
{
    const fs::path dir = kRegressions / "mesh";
    // assimp 5.2's PLY reader looped for ever on a header without end_header.
    CHECK_THROWS_WITH(abcd::load_mesh(dir / "ply-no-end-header.ply"), Catch::Contains("no end_header"));
    CHECK_THROWS_WITH(abcd::load_mesh(dir / "ply-no-end-header-fuzzed.ply"), Catch::Contains("no end_header"));
    // assimp 5.2's OFF reader wrapped its face count around and crashed on
    // more skipped face lines (0 or over 9 corners) than the header's faces.
    CHECK_THROWS_WITH(abcd::load_mesh(dir / "off-skipped-faces.off"), Catch::Contains("0 or more than 9 corners"));
    CHECK_THROWS_WITH(abcd::load_mesh(dir / "off-skipped-faces-fuzzed.off"),
                      Catch::Contains("0 or more than 9 corners"));
    // The pre-checks must not refuse a good file.
    CHECK(loads(dir / "ply-triangle.ply"));

    int files = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        INFO(entry.path().filename().string());
        loads(entry.path());
        ++files;
    }
    CHECK(files >= 5);
}
