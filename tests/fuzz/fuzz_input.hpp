// libFuzzer harnesses: the library reads files by path only, so each input is
// written to a file of a directory private to the fuzzing process.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace abcd::fuzz {

// A fresh directory under $TMPDIR (or /tmp), removed at exit. mkdtemp, not a
// fixed name: fuzzers with -jobs or -fork run several processes at once.
// Never destroyed, so that the atexit handler still finds it.
inline const std::filesystem::path& work_dir()
{
    static const std::filesystem::path* dir = [] {
        std::string name = (std::filesystem::temp_directory_path() / "abcd-fuzz-XXXXXX").string();
        if (!mkdtemp(name.data())) std::abort();
        auto* made = new std::filesystem::path(name);
        std::atexit([] { std::filesystem::remove_all(work_dir()); });
        return made;
    }();
    return *dir;
}

inline std::filesystem::path write_input(const std::string& filename, const std::uint8_t* data, std::size_t size)
{
    const std::filesystem::path path = work_dir() / filename;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    if (!out) std::abort();
    return path;
}

}  // namespace abcd::fuzz
