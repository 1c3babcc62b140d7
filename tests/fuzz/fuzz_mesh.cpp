// libFuzzer harness for abcd::load_mesh. The first byte picks the file's
// extension (assimp chooses its reader by extension first, by content only
// when no reader claims the extension), the rest is the file. abcd::Error is
// the expected answer to a bad file; anything else (a crash, a sanitizer
// report, another exception escaping, a hang) is a finding.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "abcd/error.hpp"
#include "abcd/mesh.hpp"
#include "abcd/mesh_file.hpp"
#include "fuzz_input.hpp"

namespace {

// The formats docs/meshes.md and tests/test_mesh_io.cpp rely on. The seed
// corpus names them by letter (o, p, s, f, d); other bytes wrap around.
constexpr std::array<std::pair<char, const char*>, 5> kFormats{
    {{'o', ".obj"}, {'p', ".ply"}, {'s', ".stl"}, {'f', ".off"}, {'d', ".dae"}}};

const char* extension(std::uint8_t selector)
{
    for (const auto& [letter, ext] : kFormats)
        if (selector == std::uint8_t(letter)) return ext;
    return kFormats[selector % kFormats.size()].second;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    if (size < 1) return 0;
    const auto path = abcd::fuzz::write_input(std::string("input") + extension(data[0]), data + 1, size - 1);
    try {
        abcd::LoadReport report;
        const abcd::Mesh mesh = abcd::load_mesh(path, &report);
        abcd::validate(mesh, "fuzz input");  // load_mesh promises a mesh that passes
    } catch (const abcd::Error&) {}
    return 0;
}
