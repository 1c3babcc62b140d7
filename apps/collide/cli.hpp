// collide's exit codes and the checks of its option values.
#pragma once
#include <CLI/CLI.hpp>

#include <cstddef>
#include <string>
#include <vector>

#include "abcd/detector.hpp"
#include "abcd/error.hpp"

namespace collide {

constexpr int kUsage = 2;            // bad input or usage
constexpr int kCannotRun = 1;        // no EGL display, no OpenGL 4.5, a GL failure
constexpr int kNothingCollides = 3;  // --exit-status: the query ran and no pair collides
constexpr int kInterrupted = 130;    // the shell's 128 + SIGINT

/// An abcd::Error from a query: the input's fault (2) or the machine's (1).
int error_status(const abcd::Error& e);

/// A number in [lo, hi] (or (lo, hi] when `above`), whole when asked.
/// CLI11's numeric ranges let NaN through and print DBL_MAX in full: this
/// check parses the text itself and states its bounds in plain numbers.
CLI::Validator number_in(double lo, double hi, bool whole, bool above = false);

/// A path that must not be empty (an empty one would write or read nothing).
CLI::Validator non_empty_path();

/// Flushes standard output: 0, or kUsage with the OS's reason on stderr when
/// anything written to it was lost (a full disk, a closed pipe).
int check_stdout();

/// "x,y,z" (or "deg,x,y,z") into `count` finite numbers; throws
/// CLI::ValidationError naming `option`.
std::vector<double> numbers(const std::string& text, std::size_t count, const char* option);

/// The pose that turns by rotate = {deg, x, y, z} about the axis (x, y, z)
/// through the origin and then moves by translate = {x, y, z}; an empty one
/// is left out. --rotate-b/--translate-b and --batch's poses, so that both
/// give the same matrix bit for bit. Throws abcd::InputError for a zero axis.
abcd::Pose turn_then_move(const std::vector<double>& translate, const std::vector<double>& rotate);

/// The message for arguments nobody asked for: a mistyped option gets the
/// nearest real one ("unknown option '--resolutoin' (did you mean
/// --resolution?)"), a word left over is named.
std::string unexpected(const CLI::App& app, const std::vector<std::string>& extras);

}  // namespace collide
