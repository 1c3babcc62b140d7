#include "abcd/log.hpp"

#include <cstdio>
#include <string>

namespace abcd {

namespace {

void default_handler(LogLevel level, std::string_view message)
{
    if (level < LogLevel::Warning) return;
    std::fprintf(stderr, "abcd: %s: %.*s\n", level == LogLevel::Error ? "error" : "warning",
                 static_cast<int>(message.size()), message.data());
}

LogHandler& handler()
{
    static LogHandler current = default_handler;
    return current;
}

}  // namespace

void set_log_handler(LogHandler h) { handler() = h ? std::move(h) : LogHandler(default_handler); }

void log(LogLevel level, std::string_view message) { handler()(level, message); }

}  // namespace abcd
