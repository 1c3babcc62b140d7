#include "abcd/result.hpp"

#include <algorithm>
#include <string>
#include <type_traits>
#include <vector>

namespace abcd {

namespace {

template <class M>
constexpr bool is_axis(M member)
{
    if constexpr (std::is_same_v<M, int Stats::*>)
        return member == &Stats::axis;
    else
        return false;
}

}  // namespace

Stats& Stats::add(const Stats& o)
{
    for_each_member([&](const char*, auto member, Merge merge) {
        auto& mine = this->*member;
        const auto theirs = o.*member;
        using T = std::remove_reference_t<decltype(mine)>;
        if constexpr (std::is_same_v<T, bool>) {
            mine = mine || theirs;  // Merge::Any, the one rule for a flag
        } else {
            switch (merge) {
            case Merge::Sum:
                mine += theirs;
                break;
            case Merge::Max:
                mine = std::max(mine, theirs);
                break;
            case Merge::Any:
                mine = mine != T(0) || theirs != T(0) ? T(1) : T(0);
                break;
            // A sum of cell sizes or axes would mean nothing: the first one
            // stands (axis -1, every other field 0, means "none yet").
            case Merge::First:
                if (is_axis(member) ? mine < T(0) : mine == T(0)) mine = theirs;
                break;
            }
        }
    });
    return *this;
}

std::vector<std::string> Stats::incomplete_reasons() const
{
    std::vector<std::string> reasons;
    const auto count = [&](std::uint64_t n, const char* what) {
        if (n > 0) reasons.push_back(std::to_string(n) + what);
    };
    if (point_sampled)
        reasons.emplace_back("fast mode keeps pixel centres only: a pair whose intersection none of them sees is "
                             "missed (conservative mode finds every pair)");
    count(overflowed_pixels, " pixels lost fragments at max_passes or max_memory_mib");
    count(cells_skipped, " cells were not rendered: one layer or list header alone passes max_memory_mib");
    count(pcs_dropped, " PCSs or more were dropped at the PCS buffer's share of max_memory_mib");
    count(queries_skipped, " overlapping object pairs were not queried (max_queries)");
    return reasons;
}

}  // namespace abcd
