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

/// `x` with every digit a float needs (%.9g): a coordinate read from a file
/// and shown in a message reads back as the same float.
inline std::string float_text(double x)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", x);
    return text;
}

}  // namespace abcd::detail
