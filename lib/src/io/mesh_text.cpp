#include "io/mesh_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "message.hpp"

namespace abcd::detail {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }
bool is_line_end(char c) { return c == '\n' || c == '\r'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

std::size_t line_of(std::string_view text, std::size_t pos)
{
    return 1 +
           static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

std::string at_line(std::string_view text, std::size_t pos, const std::string& what)
{
    return "line " + std::to_string(line_of(text, pos)) + ": " + what;
}

std::string shown(std::string_view token)
{
    // A token of thousands of digits would make the message unreadable.
    std::string out = "'";
    out.append(token.substr(0, 40));
    out.append(token.size() > 40 ? "...'" : "'");
    return out;
}

// The whitespace-separated tokens of one line, up to a '#' comment.
std::vector<std::string_view> tokens(std::string_view line)
{
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (is_blank(line[i]) || line[i] == '\r')) ++i;
        if (i >= line.size() || line[i] == '#') break;
        const std::size_t start = i;
        while (i < line.size() && !is_blank(line[i]) && line[i] != '\r' && line[i] != '#') ++i;
        out.push_back(line.substr(start, i - start));
    }
    return out;
}

// strtod over the whole token; nullopt if it is not one number.
std::optional<double> full_number(std::string_view token)
{
    const std::string copy(token);
    char* end = nullptr;
    const double v = std::strtod(copy.c_str(), &end);
    if (end == copy.c_str() || *end != '\0') return std::nullopt;
    return v;
}

std::optional<std::uint64_t> full_count(std::string_view token)
{
    if (token.empty()) return std::nullopt;
    std::uint64_t v = 0;
    for (const char c : token) {
        if (!is_digit(c)) return std::nullopt;
        v = std::min<std::uint64_t>(v * 10 + std::uint64_t(c - '0'), std::uint64_t(1) << 62);
    }
    return v;
}

// Calls `line(start, text)` for each line of `text`, start being its offset.
template <class F>
void for_each_line(std::string_view text, F&& line)
{
    std::size_t pos = 0;
    while (pos < text.size()) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        if (!line(pos, text.substr(pos, end - pos))) return;
        pos = end + 1;
    }
}

// What assimp 5.2's fast_atof (ObjFileParser's number reader) makes of a
// token, to double precision; its header cannot be used from outside assimp
// (it throws a type the shared library does not export). An integer part
// that overflows 64 bits gives 0 for the whole number, a fraction keeps 15
// digits, digits stop at anything else (so "0x10" is 0), the exponent is
// decimal.
double fast_atof_reading(std::string_view t)
{
    std::size_t i = 0;
    const bool negative = i < t.size() && t[i] == '-';
    if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
    const auto digits = [&](std::size_t most, std::size_t& read) -> std::optional<std::uint64_t> {
        std::uint64_t v = 0;
        read = 0;
        for (; i < t.size() && is_digit(t[i]); ++i) {
            if (read == most) continue;  // digits past `most` are skipped
            const auto d = std::uint64_t(t[i] - '0');
            if (v > (std::numeric_limits<std::uint64_t>::max() - d) / 10) return std::nullopt;
            v = v * 10 + d;
            ++read;
        }
        return v;
    };
    std::size_t read = 0;
    const auto whole = digits(std::numeric_limits<std::size_t>::max(), read);
    if (!whole) return negative ? -0.0 : 0.0;
    double value = double(*whole);
    if (i + 1 < t.size() && (t[i] == '.' || t[i] == ',') && is_digit(t[i + 1])) {
        ++i;
        const auto fraction = digits(15, read);
        value += double(fraction.value_or(0)) * std::pow(10.0, -double(read));
    } else if (i < t.size() && t[i] == '.') {
        ++i;
    }
    if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
        ++i;
        const bool down = i < t.size() && t[i] == '-';
        if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
        const auto exponent = digits(std::numeric_limits<std::size_t>::max(), read).value_or(0);
        value *= std::pow(10.0, down ? -double(exponent) : double(exponent));
    }
    return negative ? -value : value;
}

struct PlyProperty {
    bool list = false;
    std::string name;
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

// Where ply_problem is in the file: the header's elements, then which
// element's lines come next.
struct PlyLayout {
    std::vector<PlyElement> elements;
    bool ascii = false, header = true;
    std::size_t e = 0;       // element whose lines come next
    std::uint64_t seen = 0;  // lines of it so far

    // One header line; false once the header of a file that is not ASCII
    // ends (nothing to check).
    bool header_line(const std::vector<std::string_view>& words)
    {
        if (words.empty()) return true;
        if (words[0] == "format") ascii = words.size() > 1 && words[1] == "ascii";
        if (words[0] == "element" && words.size() >= 3)
            elements.push_back({std::string(words[1]), full_count(words[2]).value_or(0), {}});
        if (words[0] == "property" && !elements.empty())
            elements.back().properties.push_back({words.size() > 1 && words[1] == "list", std::string(words.back())});
        if (words[0] == "end_header") header = false;
        return ascii || header;
    }

    // Past the elements whose lines are all there (and those of none).
    void skip_complete()
    {
        while (e < elements.size() && seen == elements[e].count) {
            ++e;
            seen = 0;
        }
    }
};

// Line `seen` of `element`, without the "line N: " of the message: each
// property takes a number, a list its length and as many entries.
std::optional<std::string> element_line_problem(const PlyElement& element, std::uint64_t seen,
                                                const std::vector<std::string_view>& words)
{
    const std::string entry = element.name + " " + std::to_string(seen);
    std::size_t w = 0;
    for (const PlyProperty& property : element.properties) {
        if (w >= words.size())
            return entry + " gives " + std::to_string(words.size()) + " numbers, fewer than its properties";
        if (!property.list) {
            ++w;
            continue;
        }
        const auto n = full_count(words[w]);
        if (!n) return entry + " has list length " + shown(words[w]);
        if (words.size() - w - 1 < *n)
            return entry + " declares " + std::to_string(*n) + " " + property.name + " but gives " +
                   std::to_string(words.size() - w - 1);
        w += 1 + static_cast<std::size_t>(*n);
    }
    return std::nullopt;
}

// assimp's OFF reader's view of the text: its tokens between header fields
// and its lines, which off_problem must find as it does.
struct OffText {
    std::string_view text;
    std::size_t pos = 0;

    // Skips blanks, line ends and '#' lines.
    void next_token()
    {
        for (;;) {
            while (pos < text.size() && (is_blank(text[pos]) || is_line_end(text[pos]))) ++pos;
            if (pos < text.size() && text[pos] == '#') {
                while (pos < text.size() && !is_line_end(text[pos])) ++pos;
                continue;
            }
            return;
        }
    }

    // A header count, saturated rather than wrapping: a huge count stays huge.
    std::uint64_t count()
    {
        std::uint64_t v = 0;
        while (pos < text.size() && is_digit(text[pos]))
            v = std::min<std::uint64_t>(v * 10 + std::uint64_t(text[pos++] - '0'), std::uint64_t(1) << 62);
        return v;
    }

    // The rest of the line, then every line end after it (so empty lines are
    // skipped, comment lines are not).
    std::optional<std::string_view> next_line(std::size_t& start)
    {
        if (pos >= text.size()) return std::nullopt;
        start = pos;
        while (pos < text.size() && !is_line_end(text[pos])) ++pos;
        const std::string_view line = text.substr(start, pos - start);
        while (pos < text.size() && is_line_end(text[pos])) ++pos;
        return line;
    }
};

struct OffCounts {
    std::uint64_t vertices = 0;
    std::uint64_t faces = 0;
};

// The header as assimp reads it, leaving `off` on the first vertex line.
OffCounts skip_off_header(OffText& off)
{
    const std::string_view text = off.text;
    std::size_t& pos = off.pos;
    off.next_token();
    bool dimension = false;
    if (text.substr(pos, 2) == "ST") pos += 2;
    for (const char c : {'C', 'N', '4'})
        if (pos < text.size() && text[pos] == c) ++pos;
    if (pos < text.size() && text[pos] == 'n') {
        dimension = true;
        ++pos;
    }
    if (text.substr(pos, 3) == "OFF") pos += 3;
    off.next_token();
    if (dimension) {
        off.count();
        off.next_token();
    }
    OffCounts counts;
    counts.vertices = off.count();
    off.next_token();
    counts.faces = off.count();
    off.next_token();
    off.count();  // edges
    off.next_token();
    return counts;
}

// One face line, without the "line N: " of the message: a face assimp keeps
// (1..9 corners) must give that many vertex numbers below `vertices`.
std::optional<std::string> face_line_problem(std::string_view line, std::uint64_t vertices)
{
    std::size_t i = 0;
    const auto skip_blanks = [&] {
        while (i < line.size() && is_blank(line[i])) ++i;
    };
    skip_blanks();
    std::uint64_t corners = 0;
    while (i < line.size() && is_digit(line[i])) corners = corners * 10 + std::uint64_t(line[i++] - '0');
    if (corners == 0 || corners > 9) return std::nullopt;
    for (std::uint64_t k = 0; k < corners; ++k) {
        skip_blanks();
        const std::size_t token = i;
        while (i < line.size() && !is_blank(line[i])) ++i;
        const std::string_view index = line.substr(token, i - token);
        const auto value = full_count(index);
        if (!value) {
            return index.empty() || index[0] == '#'
                       ? "a face declares " + std::to_string(corners) + " corners but gives " + std::to_string(k)
                       : "face index " + shown(index) + " is not a vertex number (assimp reads " +
                             (index[0] == '-' ? "a negative index as vertex 0)" : "its leading digits)");
        }
        if (*value >= vertices)
            return "face index " + std::to_string(*value) + " is past the " + std::to_string(vertices) +
                   " vertices of the header (assimp would use the last vertex)";
    }
    return std::nullopt;
}

}  // namespace

std::optional<std::string> obj_problem(std::string_view text)
{
    std::optional<std::string> problem;
    for_each_line(text, [&](std::size_t start, std::string_view line) {
        // As assimp: a vertex line starts with "v " (an indented one is not).
        if (line.size() < 2 || line[0] != 'v' || !is_blank(line[1])) return true;
        const auto values = tokens(line.substr(1));
        // Only x y z [w] are positions; assimp reads 6 numbers as a position and a colour.
        const std::size_t count = values.size() == 4 ? 4 : std::min<std::size_t>(values.size(), 3);
        double read[4] = {0, 0, 0, 1};
        for (std::size_t k = 0; k < count; ++k) {
            const auto v = full_number(values[k]);
            if (!v) {
                problem = at_line(text, start, "coordinate " + shown(values[k]) + " is not a number");
                return false;
            }
            if (std::isnan(*v) || std::isinf(*v)) {
                problem = at_line(text, start,
                                  "coordinate " + shown(values[k]) + " is " + (std::isnan(*v) ? "a NaN" : "infinite"));
                return false;
            }
            // A difference below 1e-15 is fast_atof's (harmless) truncation
            // of a fraction; below 1e-6 relative, float rounding (assimp
            // adds in float) hides it.
            const double assimp = fast_atof_reading(values[k]);
            if (std::abs(assimp - *v) > std::max(1e-6 * std::abs(*v), 1e-15)) {
                problem = at_line(text, start,
                                  "coordinate " + shown(values[k]) + " is " + detail::float_text(*v) +
                                      " but assimp reads it as " + detail::float_text(assimp));
                return false;
            }
            read[k] = *v;
        }
        for (std::size_t k = 0; k < std::min<std::size_t>(count, 3); ++k) {
            const double position = read[k] / read[3];
            if (!(std::abs(position) <= kMaxCoordinate)) {
                problem = at_line(text, start,
                                  "coordinate " + shown(values[k]) + " is outside +-1e18, the range abcd accepts");
                return false;
            }
        }
        return true;
    });
    return problem;
}

std::optional<std::string> ply_problem(std::string_view text)
{
    PlyLayout ply;
    std::optional<std::string> problem;
    for_each_line(text, [&](std::size_t start, std::string_view line) {
        const auto words = tokens(line);
        if (ply.header) return ply.header_line(words);
        ply.skip_complete();
        if (words.empty()) return true;
        if (ply.e == ply.elements.size()) return false;  // trailing text: not an element's
        if (const auto p = element_line_problem(ply.elements[ply.e], ply.seen, words)) {
            problem = at_line(text, start, *p);
            return false;
        }
        ++ply.seen;
        return true;
    });
    if (problem || !ply.ascii || ply.header) return problem;
    ply.skip_complete();
    if (ply.e < ply.elements.size())
        return "the header declares " + std::to_string(ply.elements[ply.e].count) + " " + ply.elements[ply.e].name +
               " elements but the file ends after " + std::to_string(ply.seen);
    return std::nullopt;
}

std::optional<std::string> off_problem(std::string_view text)
{
    OffText off{text};
    const OffCounts counts = skip_off_header(off);
    std::size_t start = 0;
    for (std::uint64_t v = 0; v < counts.vertices; ++v)
        if (!off.next_line(start)) return std::nullopt;  // assimp says so itself
    for (std::uint64_t f = 0; f < counts.faces; ++f) {
        const auto line = off.next_line(start);
        if (!line) return std::nullopt;  // assimp refuses the file itself
        if (const auto problem = face_line_problem(*line, counts.vertices)) return at_line(text, start, *problem);
    }
    return std::nullopt;
}

}  // namespace abcd::detail
