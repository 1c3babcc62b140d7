// JSON as abcd reads it (scene files, collide's --batch lines): nlohmann's
// parser behind a first pass that refuses what it would take silently or
// cannot take safely: nesting deeper than kMaxJsonDepth (the parsed value's
// recursive copies, dumps and reads would overflow the stack), duplicate
// keys (the last would win unseen), NUL characters in strings (a path would
// be cut short) and numbers out of a double's range. Header-only, so that
// collide, which links only the public library, shares it.
#pragma once

#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "abcd/error.hpp"

namespace abcd::detail {

/// How deeply arrays and objects may nest; abcd's own formats need 4.
constexpr std::size_t kMaxJsonDepth = 64;

namespace json_check {

using Json = nlohmann::json;

// The first pass: a SAX handler that keeps nothing but the keys of the
// objects open around the current value.
class Checker : public nlohmann::json_sax<Json> {
public:
    bool null() override { return true; }
    bool boolean(bool) override { return true; }
    bool number_integer(number_integer_t) override { return true; }
    bool number_unsigned(number_unsigned_t) override { return true; }
    bool number_float(number_float_t, const string_t&) override { return true; }
    bool binary(binary_t&) override { return true; }
    bool string(string_t& value) override { return no_nul(value, "a string"); }
    bool start_object(std::size_t) override
    {
        keys_.emplace_back();
        return deeper();
    }
    bool key(string_t& value) override
    {
        if (!no_nul(value, "a key")) return false;
        if (keys_.back().insert(value).second) return true;
        error = "duplicate key \"" + value + "\"" + where();
        return false;
    }
    bool end_object() override
    {
        keys_.pop_back();
        --depth_;
        return true;
    }
    bool start_array(std::size_t) override { return deeper(); }
    bool end_array() override
    {
        --depth_;
        return true;
    }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override
    {
        // nlohmann's message starts with its own exception id: the reason is after it.
        error = e.what();
        if (const auto at = error.find("] "); at != std::string::npos) error = error.substr(at + 2);
        return false;
    }

    std::string error;

private:
    bool deeper()
    {
        if (++depth_ <= kMaxJsonDepth) return true;
        error = "nested deeper than " + std::to_string(kMaxJsonDepth) + " arrays and objects";
        return false;
    }
    bool no_nul(const string_t& value, const char* what)
    {
        if (value.find('\0') == string_t::npos) return true;
        error = std::string(what) + " holds a NUL character" + where();
        return false;
    }
    std::string where() const { return depth_ > 0 ? " (at depth " + std::to_string(depth_) + ")" : ""; }

    std::size_t depth_ = 0;
    std::vector<std::set<std::string>> keys_;
};

}  // namespace json_check

/// `text` parsed, or abcd::InputError saying what is wrong with it.
inline nlohmann::json parse_strict_json(const std::string& text)
{
    json_check::Checker checker;
    if (!nlohmann::json::sax_parse(text, &checker)) throw InputError(checker.error);
    return nlohmann::json::parse(text);
}

}  // namespace abcd::detail
