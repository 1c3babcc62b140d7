// collide's inputs and outputs at their limits: a write that fails is exit 2
// with the OS's reason, an empty path is refused, and JSON that nlohmann
// would take silently or could not take safely (numbers out of range,
// nesting past the limit, duplicate keys, NUL in strings, lines past their
// bound) is an error naming the line, never a crash.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <string>

#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "collide_run.hpp"

namespace {

using abcd::test::Run;

const std::string bunny = std::string(ABCD_DATA_DIR) + "/bunny.obj";
const std::string pair = bunny + " " + bunny + " --translate-b 0.4,0,0";

// collide with standard output on /dev/full (a device that is always full).
Run to_full_device(const std::string& arguments)
{
    const std::string err = abcd::test::scratch(".err");
    const int raw =
        std::system((std::string(ABCD_COLLIDE_EXE) + " " + arguments + " >/dev/full 2>" + err + " </dev/null").c_str());
    Run run;
    run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    run.err = abcd::test::slurp(err);
    std::remove(err.c_str());
    return run;
}

std::string file_with(const std::string& suffix, const std::string& text)
{
    const std::string path = abcd::test::scratch(suffix);
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

// The one error line a batch of one line gives, and its exit status.
nlohmann::json batch_error(const std::string& line, int& status)
{
    const std::string path = file_with(".jsonl", line + "\n");
    const Run run = abcd::test::collide("--batch " + path);
    std::remove(path.c_str());
    status = run.status;
    const auto parsed = nlohmann::json::parse(run.out);
    return parsed;
}

}  // namespace

TEST_CASE("collide: a failed write to standard output is exit 2 with the OS's reason", "[cli]")
{
    for (const std::string& arguments :
         {pair, pair + " --json",
          "--scene " + std::string(ABCD_DATA_DIR) + "/scenes/a_bunnies.json --frames 2 --json"}) {
        INFO(arguments);
        const Run run = to_full_device(arguments);
        CHECK(run.status == 2);
        CHECK(run.err.find("writing to standard output failed: No space left on device") != std::string::npos);
    }
    const std::string batch = file_with(".jsonl", "{\"a\": \"" + bunny + "\", \"b\": \"" + bunny + "\"}\n");
    const Run run = to_full_device("--batch " + batch);
    std::remove(batch.c_str());
    CHECK(run.status == 2);
    CHECK(run.err.find("No space left on device") != std::string::npos);
}

TEST_CASE("collide: --export to a full device fails, and empty output paths are refused", "[cli]")
{
    const std::string link = abcd::test::scratch(".ply");
    REQUIRE(std::system(("ln -s /dev/full " + link).c_str()) == 0);
    const Run full = abcd::test::collide(pair + " --export " + link);
    std::remove(link.c_str());
    CHECK(full.status == 2);
    CHECK(full.err.find("No space left on device") != std::string::npos);
    for (const char* option : {"--picture", "--export", "--batch", "--scene"}) {
        INFO(option);
        const Run run = abcd::test::collide(pair + " " + option + " ''");
        CHECK(run.status == 2);
        CHECK(run.err.find(std::string(option) + ": an empty path") != std::string::npos);
    }
}

TEST_CASE("collide --batch: JSON out of range, too deep, with duplicate keys or NUL is an error line", "[cli][batch]")
{
    const std::string meshes = "\"a\": \"" + bunny + "\", \"b\": \"" + bunny + "\"";
    const struct {
        std::string line, says;
    } cases[] = {
        {"{" + meshes + ", \"pose_b\": {\"translate\": [1e309, 0, 0]}}", "number overflow"},
        {"{" + meshes + ", \"pose_b\": " + std::string(70000, '[') + std::string(70000, ']') + "}",
         "nested deeper than 64"},
        {"{" + meshes + ", \"a\": \"other.obj\"}", "duplicate key \"a\""},
        {"{\"a\": \"" + bunny + "\\u0000.obj\", \"b\": \"" + bunny + "\"}", "NUL character"},
        {"{" + meshes + ", \"x\": \"" + std::string(1 << 20, 'x') + "\"}", "longer than 1048576 bytes"},
    };
    for (const auto& c : cases) {
        INFO(c.says);
        int status = -1;
        const nlohmann::json error = batch_error(c.line, status);
        CHECK(status == 2);
        CHECK(error["line"] == 1);
        CHECK(error["error"].get<std::string>().find(c.says) != std::string::npos);
    }
}

TEST_CASE("collide --scene: strict JSON and a bound on the triangles before anything is made", "[cli][scene]")
{
    const struct {
        std::string text, says;
    } cases[] = {
        {R"({"objects": [{"shape": {"type": "sphere"}, "position": )" + std::string(100000, '[') +
             std::string(100000, ']') + "}]}",
         "nested deeper than 64"},
        {R"({"frames": 2, "frames": 3, "objects": [{"shape": {"type": "sphere"}}]})", "duplicate key \"frames\""},
        {R"({"objects": [{"shape": {"type": "sphere"}, "position": [1e999, 0, 0]}]})", "number overflow"},
        {R"({"objects": [{"shape": {"type": "cloth", "vertices": [2048, 2048]}, "copies": {"count": 10000}}]})",
         "more than 67108864"},
    };
    for (const auto& c : cases) {
        INFO(c.says);
        const std::string path = file_with(".json", c.text);
        const Run run = abcd::test::collide("--scene " + path + " --frames 1");
        std::remove(path.c_str());
        CHECK(run.status == 2);
        CHECK(run.err.find(c.says) != std::string::npos);
    }
}
