// Where abcd-bench and abcd-push-apart find the bundled data: installed
// beside the program, or in the source tree it was built from.
#pragma once
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace bench {

/// $ABCD_DATA_DIR if set; else <prefix>/share/abcd when the program runs
/// from <prefix>/bin and the scenes are there (an installed abcd-bench);
/// else the source tree's data/ (ABCD_SOURCE_DATA_DIR, a build tree's).
inline std::filesystem::path data_dir()
{
    if (const char* dir = std::getenv("ABCD_DATA_DIR"); dir && *dir) return dir;
    std::error_code error;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
    if (!error) {
        const auto installed = exe.parent_path().parent_path() / "share" / "abcd";
        if (std::filesystem::is_directory(installed / "scenes", error)) return installed;
    }
    return ABCD_SOURCE_DATA_DIR;
}

}  // namespace bench
