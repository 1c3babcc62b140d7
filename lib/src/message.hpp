// How values appear in error messages.
#pragma once

#include <cstdio>
#include <string>

namespace abcd::detail {

/// `x` as printf's %g writes it: short, and the same on every platform.
inline std::string number(double x)
{
    char text[32];
    std::snprintf(text, sizeof text, "%g", x);
    return text;
}

}  // namespace abcd::detail
