// abcd-bench: process CPU time and medians, shared by the scene runs
// (main.cpp) and the volume table (volume_table.cpp).
#pragma once
#include <time.h>

#include <algorithm>
#include <vector>

namespace bench {

/// Process CPU time in ms: every thread's, llvmpipe's workers included.
inline double cpu_ms()
{
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

/// The median of `v`; 0 for none.
inline double median(std::vector<double> v)
{
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace bench
