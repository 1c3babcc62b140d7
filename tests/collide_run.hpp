// Runs collide as a user runs it, for the command-line tests.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace abcd::test {

struct Run {
    int status = -1;  ///< exit status, -1 if it did not exit
    std::string out, err;
};

inline std::string slurp(const std::string& path)
{
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

/// A file name of its own in the temporary folder: ctest runs test cases in
/// parallel processes.
inline std::string scratch(const std::string& suffix)
{
    static int files = 0;
    return (std::filesystem::temp_directory_path() /
            ("abcd-cli-test-" + std::to_string(getpid()) + "-" + std::to_string(files++) + suffix))
        .string();
}

/// collide with `arguments` (shell words), after the `environment`
/// assignments, reading standard input from `input`.
inline Run collide(const std::string& arguments, const std::string& environment = "",
                   const std::string& input = "/dev/null")
{
    const std::string out = scratch(".out"), err = scratch(".err");
    const std::string command =
        environment + " " + ABCD_COLLIDE_EXE + " " + arguments + " >" + out + " 2>" + err + " <" + input;
    const int raw = std::system(command.c_str());
    Run run;
    run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    run.out = slurp(out);
    run.err = slurp(err);
    std::remove(out.c_str());
    std::remove(err.c_str());
    return run;
}

}  // namespace abcd::test
