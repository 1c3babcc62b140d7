// validate() of an options struct from its table (S::for_each_option): each
// field against its row, in table order, the first one outside named.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "abcd/error.hpp"
#include "abcd/option_table.hpp"
#include "message.hpp"

namespace abcd::detail {

/// A bound as collide --help states it: whole numbers in full (1048576),
/// 1e18 as 1e+18.
inline std::string bound(double x)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", x);
    return text;
}

/// What a value outside `range` is told, e.g. "is outside 0..4096", "must
/// be above 0 and at most 1e+18", "must be 1 or 3".
inline std::string outside(const OptionRange& range)
{
    if (!range.only.empty()) {
        std::string out = "must be ";
        for (std::size_t i = 0; i < range.only.size(); ++i)
            out += (i == 0 ? "" : i + 1 == range.only.size() ? " or " : ", ") + std::to_string(range.only[i]);
        return out;
    }
    if (range.above) return "must be above " + bound(range.lo) + " and at most " + bound(range.hi);
    return "is outside " + bound(range.lo) + ".." + bound(range.hi);
}

/// Whether `x` is in `range` (NaN never is).
inline bool within(const OptionRange& range, double x)
{
    if (!(range.above ? x > range.lo : x >= range.lo) || !(x <= range.hi)) return false;
    return range.only.empty() || std::find(range.only.begin(), range.only.end(), x) != range.only.end();
}

/// Throws InputError("<what> <name>=<value> <why>") for the first field of
/// `options` outside its row ("option", "volume option").
template <class S>
void check_options(const S& options, const char* what)
{
    S::for_each_option([&](const auto& row) {
        const auto& value = options.*row.member;
        const auto refuse = [&](const std::string& shown, const std::string& why) {
            throw InputError(std::string(what) + " " + row.name + shown + " " + why);
        };
        using Row = std::remove_cvref_t<decltype(row)>;
        if constexpr (Row::kind == OptionKind::Whole) {
            if (!within(row.range, value)) refuse("=" + std::to_string(value), outside(row.range));
        } else if constexpr (Row::kind == OptionKind::Number) {
            if (!within(row.range, value)) refuse("=" + number(value), outside(row.range));
        } else if constexpr (Row::kind == OptionKind::MaybeNumber) {
            if (value && !within(row.range, *value)) refuse("=" + number(*value), outside(row.range));
        } else if constexpr (Row::kind == OptionKind::Word) {
            const auto index = static_cast<std::size_t>(value);
            if (index >= row.words.size()) refuse("", "has an unknown value");
        } else if constexpr (Row::kind == OptionKind::MaybePoint) {
            if (value && !(std::isfinite(value->x) && std::isfinite(value->y) && std::isfinite(value->z)))
                refuse("", "must be finite");
        }
    });
}

}  // namespace abcd::detail
