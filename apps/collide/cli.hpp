// collide's exit codes and the checks of its option values.
#pragma once
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstddef>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/option_table.hpp"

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

/// collide's flag for the option `name` of a table: "--", `prefix`, then
/// the name with '-' for '_' ("max_passes" is --max-passes).
std::string flag_of(std::string_view prefix, std::string_view name);

/// Every option of S's table (S::for_each_option) as a flag bound to its
/// field of `options`, in table order, but those named in `skip` (which
/// collide sets or spells itself): a number checked against its row's
/// range, an enum as its words, a bool that is off by default as a flag
/// that turns it on, one that is on as --name true|false. Each help line
/// is `help_prefix` and the row's help. Returns the flags added.
template <class S>
std::vector<std::string> add_table_options(CLI::App& app, S& options, std::string_view prefix,
                                           const std::string& help_prefix, std::initializer_list<std::string_view> skip)
{
    std::vector<std::string> flags;
    S::for_each_option([&](const auto& row) {
        if (std::find(skip.begin(), skip.end(), row.name) != skip.end()) return;
        using Row = std::remove_cvref_t<decltype(row)>;
        const std::string flag = flag_of(prefix, row.name), help = help_prefix + row.help;
        const auto member = row.member;
        const abcd::OptionRange range = row.range;
        const auto in_range = [&](bool whole) { return number_in(range.lo, range.hi, whole, range.above); };
        if constexpr (Row::kind == abcd::OptionKind::Whole) {
            CLI::Option* option =
                app.add_option(flag, options.*member, help)->capture_default_str()->check(in_range(true));
            if (!range.only.empty())
                option->check(CLI::IsMember(std::vector<int>(range.only.begin(), range.only.end())));
        } else if constexpr (Row::kind == abcd::OptionKind::Number) {
            app.add_option(flag, options.*member, help)->capture_default_str()->check(in_range(false));
        } else if constexpr (Row::kind == abcd::OptionKind::MaybeNumber) {
            app.add_option_function<double>(
                   flag, [&options, member](const double& value) { options.*member = value; }, help)
                ->check(in_range(false));
        } else if constexpr (Row::kind == abcd::OptionKind::Flag) {
            if (options.*member)
                app.add_option(flag, options.*member, help)->capture_default_str();
            else
                app.add_flag(flag, options.*member, help);
        } else if constexpr (Row::kind == abcd::OptionKind::Word) {
            const std::vector<std::string> words(row.words.begin(), row.words.end());
            using Enum = std::remove_cvref_t<decltype(options.*member)>;
            app.add_option_function<std::string>(
                   flag,
                   [&options, member, words](const std::string& word) {
                       const auto at = std::find(words.begin(), words.end(), word) - words.begin();
                       options.*member = static_cast<Enum>(at);
                   },
                   help)
                ->default_str(words.at(static_cast<std::size_t>(options.*member)))
                ->check(CLI::IsMember(words));
        } else {
            // A point has no command-line form: name it in `skip`.
            throw std::logic_error(std::string("collide: option ") + row.name + " has no command-line form");
        }
        flags.push_back(flag);
    });
    return flags;
}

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
