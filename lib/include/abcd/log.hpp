// abcd: where the library's messages go (GL debug output, warnings).
#pragma once
#include "abcd/export.hpp"

#include <functional>
#include <string_view>

namespace abcd {

enum class LogLevel { Debug, Info, Warning, Error };

/// Receives every message of the library: KHR_debug output in debug builds,
/// warnings such as a pass limit reached. The default handler prints
/// warnings and errors to stderr. Not thread-safe: set it before use.
using LogHandler = std::function<void(LogLevel, std::string_view)>;

/// Replaces the handler; an empty function restores the default.
ABCD_API void set_log_handler(LogHandler handler);

/// Sends a message to the current handler.
ABCD_API void log(LogLevel level, std::string_view message);

}  // namespace abcd
