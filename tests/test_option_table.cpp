// The options tables (Options::for_each_option, VolumeOptions::for_each_option):
// validate() refuses every value just outside a row's range and accepts its
// bounds, names are distinct, and every default is inside its row.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <type_traits>

#include "abcd/error.hpp"
#include "abcd/options.hpp"
#include "abcd/volume.hpp"

using namespace abcd;

namespace {

// Each row of S's table: its bounds accepted, a value past each refused by
// an InputError that names the option; every other field as in `base`.
template <class S>
void check_rows(const char* what, const S& base = {})
{
    std::set<std::string> names;
    int rows = 0;
    S::for_each_option([&](const auto& row) {
        using Row = std::remove_cvref_t<decltype(row)>;
        INFO(row.name);
        ++rows;
        CHECK(names.insert(row.name).second);
        CHECK(std::string(row.help).find('\n') == std::string::npos);
        const std::string named = std::string(what) + " " + row.name;
        const auto refused = [&](auto value) {
            S o = base;
            o.*row.member = value;
            CHECK_THROWS_AS(o.validate(), InputError);
            CHECK_THROWS_WITH(o.validate(), Catch::StartsWith(named));
        };
        const auto accepted = [&](auto value) {
            S o = base;
            o.*row.member = value;
            CHECK_NOTHROW(o.validate());
        };
        const OptionRange& r = row.range;
        if constexpr (Row::kind == OptionKind::Whole) {
            CHECK(r.lo < r.hi);
            const int lo = static_cast<int>(r.lo), hi = static_cast<int>(r.hi);
            refused(lo - 1);
            refused(hi + 1);
            if (r.only.empty()) {
                accepted(lo);
                accepted(hi);
            } else {
                for (int v = lo; v <= hi; ++v) {
                    if (std::find(r.only.begin(), r.only.end(), v) != r.only.end())
                        accepted(v);
                    else
                        refused(v);
                }
            }
        } else if constexpr (Row::kind == OptionKind::Number || Row::kind == OptionKind::MaybeNumber) {
            CHECK(r.lo < r.hi);
            if (r.above)
                refused(r.lo);
            else
                accepted(r.lo);
            refused(std::nextafter(r.lo, -INFINITY));
            accepted(r.hi);
            refused(std::nextafter(r.hi, INFINITY));
            refused(NAN);
            if constexpr (Row::kind == OptionKind::MaybeNumber) accepted(std::optional<double>());
        } else if constexpr (Row::kind == OptionKind::Word) {
            CHECK(row.words.size() >= 2);
            using Enum = std::remove_cvref_t<decltype(S{}.*row.member)>;
            for (std::size_t i = 0; i < row.words.size(); ++i) accepted(static_cast<Enum>(i));
            refused(static_cast<Enum>(row.words.size()));
        } else if constexpr (Row::kind == OptionKind::MaybePoint) {
            accepted(std::optional<glm::dvec3>(glm::dvec3(1.0, -2.0, 3.0)));
            refused(std::optional<glm::dvec3>(glm::dvec3(1.0, INFINITY, 3.0)));
        }
    });
    CHECK(rows >= 7);
    CHECK_NOTHROW(S{}.validate());
}

}  // namespace

TEST_CASE("Options' table: validate() holds each row's range, names distinct", "[options]")
{
    check_rows<Options>("option");
}

TEST_CASE("VolumeOptions' table: validate() holds each row's range, names distinct", "[options]")
{
    // max_resolution at least resolution whatever either's bound.
    VolumeOptions base;
    base.resolution = 8;
    base.max_resolution = 4096;
    check_rows("volume option", base);
    // The bound a row cannot state: max_resolution is at least resolution.
    VolumeOptions o;
    o.resolution = 256;
    o.max_resolution = 128;
    CHECK_THROWS_WITH(o.validate(), "volume option max_resolution=128 is outside 256..4096 (resolution..4096)");
}

TEST_CASE("Options' messages state the range in plain numbers", "[options]")
{
    Options o;
    o.resolution = 5000;
    CHECK_THROWS_WITH(o.validate(), "option resolution=5000 is outside 0..4096");
    o = {};
    o.max_memory_mib = 0;
    CHECK_THROWS_WITH(o.validate(), "option max_memory_mib=0 is outside 1..1048576");
    o = {};
    o.pixel_size = 0.0;
    CHECK_THROWS_WITH(o.validate(), "option pixel_size=0 must be above 0 and at most 1e+18");
    o = {};
    o.views = 2;
    CHECK_THROWS_WITH(o.validate(), "option views=2 must be 1 or 3");
    o = {};
    o.axis = static_cast<Axis>(7);
    CHECK_THROWS_WITH(o.validate(), "option axis has an unknown value");
}
