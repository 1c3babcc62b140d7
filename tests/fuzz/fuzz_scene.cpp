// libFuzzer harness for abcd::Scene::load: the JSON is read and checked and
// its first two frames are evaluated (motion, deformation, tearing: CPU
// only, no World and no GL). abcd::Error is the expected answer to a bad
// file; anything else (a crash, a sanitizer report, another exception
// escaping, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <fstream>

#include "abcd/error.hpp"
#include "abcd/scene.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
    // Mesh paths are relative to the scene file: the seed corpus names this
    // tetrahedron, so that objects from files are reached without the cost
    // of loading data/bunny.obj on every run.
    std::ofstream(abcd::fuzz::work_dir() / "tetra.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                                           "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const auto path = abcd::fuzz::write_input("scene.json", data, size);
    try {
        abcd::Scene scene = abcd::Scene::load(path);
        scene.frame(0);
        scene.frame(1);
    } catch (const abcd::Error&) {}
    return 0;
}
