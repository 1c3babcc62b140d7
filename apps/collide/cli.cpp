#include "cli.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

namespace collide {

std::string flag_of(std::string_view prefix, std::string_view name)
{
    std::string flag = "--" + std::string(prefix) + std::string(name);
    std::replace(flag.begin(), flag.end(), '_', '-');
    return flag;
}

CLI::Validator non_empty_path()
{
    return CLI::Validator([](std::string& path) { return path.empty() ? std::string("an empty path") : std::string(); },
                          "PATH");
}

int check_stdout()
{
    // A write that already failed left its reason in errno, with nothing
    // since to clear it where the caller checks right after writing.
    if (std::cout.good() && !std::ferror(stdout)) errno = 0;
    std::cout.flush();
    // printf's writes too: ferror stays set after a failed write.
    if (std::cout.good() && std::fflush(stdout) == 0 && !std::ferror(stdout)) return 0;
    std::fprintf(stderr, "collide: writing to standard output failed: %s\n",
                 errno != 0 ? std::strerror(errno) : "an I/O error");
    return kUsage;
}

int error_status(const abcd::Error& e)
{
    return dynamic_cast<const abcd::InputError*>(&e) != nullptr ? kUsage : kCannotRun;
}

namespace {
std::string plain(double x)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", x);
    return text;
}
}  // namespace

CLI::Validator number_in(double lo, double hi, bool whole, bool above)
{
    const std::string bounds =
        above ? "above " + plain(lo) + " and at most " + plain(hi) : "from " + plain(lo) + " to " + plain(hi);
    return CLI::Validator(
        [=](std::string& text) -> std::string {
            char* end = nullptr;
            const double value = std::strtod(text.c_str(), &end);
            if (text.empty() || *end != '\0' || !std::isfinite(value) || (whole && value != std::floor(value)))
                return "'" + text + "' is not " + (whole ? "a whole number" : "a finite number");
            if (value < lo || (above && value == lo) || value > hi) return "'" + text + "' is not " + bounds;
            return {};
        },
        (whole ? "INT " : "NUMBER ") + bounds);
}

std::vector<double> numbers(const std::string& text, std::size_t count, const char* option)
{
    std::vector<double> values;
    std::stringstream in(text);
    std::string item;
    const auto refuse = [&] {
        return CLI::ValidationError(option,
                                    "'" + text + "' is not " + std::to_string(count) + " comma-separated numbers");
    };
    while (std::getline(in, item, ',')) {
        std::size_t used = 0;
        double value = 0.0;
        try {
            value = std::stod(item, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != item.size() || item.empty() || !std::isfinite(value)) throw refuse();
        values.push_back(value);
    }
    if (values.size() != count) throw refuse();
    return values;
}

abcd::Pose turn_then_move(const std::vector<double>& translate, const std::vector<double>& rotate)
{
    abcd::Pose pose(1.0);
    if (!translate.empty())
        pose = glm::translate(glm::dmat4(1.0), glm::dvec3(translate[0], translate[1], translate[2]));
    if (!rotate.empty()) {
        glm::dvec3 around(rotate[1], rotate[2], rotate[3]);
        // Scaled first, so that an axis of huge components has a finite length.
        const double largest = std::max({std::abs(around.x), std::abs(around.y), std::abs(around.z)});
        if (largest == 0.0) throw abcd::InputError("the axis is zero");
        around /= largest;
        pose = pose * glm::rotate(glm::dmat4(1.0), glm::radians(rotate[0]), glm::normalize(around));
    }
    return pose;
}

namespace {
// Levenshtein distance, for option names (a few dozen characters).
std::size_t edit_distance(const std::string& x, const std::string& y)
{
    std::vector<std::size_t> row(y.size() + 1);
    for (std::size_t j = 0; j <= y.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= x.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= y.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (x[i - 1] == y[j - 1] ? 0 : 1)});
            diagonal = up;
        }
    }
    return row[y.size()];
}
}  // namespace

std::string unexpected(const CLI::App& app, const std::vector<std::string>& extras)
{
    for (const std::string& extra : extras) {
        if (extra.size() < 2 || extra[0] != '-') continue;
        const std::string given = extra.substr(0, extra.find('='));
        std::string best;
        std::size_t best_distance = std::string::npos;
        for (const CLI::Option* option : app.get_options()) {
            for (const std::string& name : option->get_lnames()) {
                const std::size_t d = edit_distance(given, "--" + name);
                if (d < best_distance) best_distance = d, best = "--" + name;
            }
        }
        // Close enough to be a typo: a third of the name at most.
        if (!best.empty() && best_distance * 3 <= best.size())
            return "unknown option '" + given + "' (did you mean " + best + "?)";
        return "unknown option '" + given + "'";
    }
    std::string words;
    for (const std::string& extra : extras) words += (words.empty() ? "'" : " '") + extra + "'";
    return "unexpected argument" + std::string(extras.size() == 1 ? " " : "s ") + words +
           " (A and B are the only positional arguments)";
}

}  // namespace collide
