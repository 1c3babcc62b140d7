#include "batch.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <unistd.h>

#include "abcd/context.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/mesh.hpp"
#include "abcd/mesh_file.hpp"
#include "cli.hpp"
#include "io/strict_json.hpp"
#include "picture.hpp"
#include "report.hpp"

namespace collide {

namespace {

using nlohmann::json;

// One line of the file, parsed and checked.
struct Query {
    std::string a, b;  // paths as opened: relative ones resolved against the file's folder
    bool self = false;
    abcd::Pose pose_a{1.0}, pose_b{1.0};
    abcd::Options options;
    std::optional<abcd::VolumeOptions> volume;  // set: the intersection volume too
};

std::string joined(const std::vector<std::string>& names)
{
    std::string out;
    for (const std::string& name : names) out += (out.empty() ? "" : ", ") + name;
    return out;
}

// Keys outside `known` are refused rather than ignored: a mistyped
// "resolutoin" would otherwise run at the default without a word.
void only_known(const json& object, const std::vector<std::string>& known, const std::string& where)
{
    for (const auto& item : object.items())
        if (std::find(known.begin(), known.end(), item.key()) == known.end())
            throw abcd::InputError("unknown key '" + item.key() + "'" + where + " (known: " + joined(known) + ")");
}

bool boolean(const json& value, const std::string& key)
{
    if (!value.is_boolean()) throw abcd::InputError(key + " must be true or false, not " + value.dump());
    return value.get<bool>();
}

double finite(const json& value, const std::string& key)
{
    if (!value.is_number() || !std::isfinite(value.get<double>()))
        throw abcd::InputError(key + " must be a finite number, not " + value.dump());
    return value.get<double>();
}

int whole(const json& value, const std::string& key)
{
    const double x = value.is_number() ? value.get<double>() : NAN;
    if (!(x == std::floor(x) && x >= INT_MIN && x <= INT_MAX))
        throw abcd::InputError(key + " must be a whole number, not " + value.dump());
    return static_cast<int>(x);
}

std::vector<double> numbers_of(const json& value, std::size_t count, const std::string& key)
{
    if (!value.is_array() || value.size() != count)
        throw abcd::InputError(key + " must be an array of " + std::to_string(count) + " numbers, not " + value.dump());
    std::vector<double> out;
    for (const json& x : value) out.push_back(finite(x, key));
    return out;
}

// The index of the word `value` among `words` (an enum's, in enum order).
std::size_t named(const json& value, const std::string& key, std::span<const char* const> words)
{
    std::vector<std::string> names;
    for (std::size_t i = 0; i < words.size(); ++i) {
        if (value.is_string() && value.get<std::string>() == words[i]) return i;
        names.push_back(std::string("\"") + words[i] + "\"");
    }
    throw abcd::InputError(key + " must be one of " + joined(names) + ", not " + value.dump());
}

// 16 numbers row-major, as collide --json writes a pose, or a turn and a
// move as --rotate-b and --translate-b give them.
abcd::Pose pose_of(const json& value, const std::string& key)
{
    if (value.is_array()) {
        const std::vector<double> m = numbers_of(value, 16, key);
        abcd::Pose pose;
        for (int row = 0; row < 4; ++row)
            for (int col = 0; col < 4; ++col) pose[col][row] = m[row * 4 + col];
        return pose;
    }
    if (!value.is_object())
        throw abcd::InputError(key +
                               " must be 16 numbers (row-major) or {\"rotate\": [deg, x, y, z], "
                               "\"translate\": [x, y, z]}, not " +
                               value.dump());
    only_known(value, {"rotate", "translate"}, " in " + key);
    const std::vector<double> t =
        value.contains("translate") ? numbers_of(value["translate"], 3, key + ".translate") : std::vector<double>();
    const std::vector<double> r =
        value.contains("rotate") ? numbers_of(value["rotate"], 4, key + ".rotate") : std::vector<double>();
    try {
        return turn_then_move(t, r);
    } catch (const abcd::InputError& e) {
        throw abcd::InputError(key + ".rotate: " + e.what());
    }
}

// `value`'s keys over `o`, field by field: the names and values that
// table_json writes, so that a record's "options" (or "volume"."options")
// can be fed back as they are. `where` names the object in errors
// ("options"), `prefix` each key ("volume.").
template <class S>
S table_of(const json& value, S o, const std::string& where, const std::string& prefix)
{
    std::vector<std::string> known;
    S::for_each_option([&](const auto& row) { known.push_back(row.name); });
    std::sort(known.begin(), known.end());
    only_known(value, known, " in " + where);
    for (const auto& item : value.items()) {
        S::for_each_option([&](const auto& row) {
            if (item.key() != row.name) return;
            using Row = std::remove_cvref_t<decltype(row)>;
            const std::string key = prefix + row.name;
            const json& v = item.value();
            auto& field = o.*row.member;
            using T = std::remove_cvref_t<decltype(field)>;
            if constexpr (Row::kind == abcd::OptionKind::Whole)
                field = whole(v, key);
            else if constexpr (Row::kind == abcd::OptionKind::Number)
                field = finite(v, key);
            else if constexpr (Row::kind == abcd::OptionKind::MaybeNumber)
                field = v.is_null() ? std::optional<double>() : std::optional<double>(finite(v, key));
            else if constexpr (Row::kind == abcd::OptionKind::Flag)
                field = boolean(v, key);
            else if constexpr (Row::kind == abcd::OptionKind::Word)
                field = static_cast<T>(named(v, key, row.words));
            else if constexpr (Row::kind == abcd::OptionKind::MaybePoint) {
                field.reset();
                if (!v.is_null()) {
                    const std::vector<double> p = numbers_of(v, 3, key);
                    field = glm::dvec3(p[0], p[1], p[2]);
                }
            }
        });
    }
    o.validate();
    return o;
}

// A line's "options" over the command line's.
abcd::Options options_of(const json& value, const abcd::Options& defaults)
{
    if (!value.is_object()) throw abcd::InputError("options must be an object, not " + value.dump());
    return table_of(value, defaults, "options", "");
}

// A line's "volume": true (the command line's volume options), false (no
// volume), or an object of volume options over them.
std::optional<abcd::VolumeOptions> volume_of(const json& value, const abcd::VolumeOptions& defaults)
{
    if (value.is_boolean()) return value.get<bool>() ? std::optional(defaults) : std::nullopt;
    if (!value.is_object())
        throw abcd::InputError("volume must be true, false or an object of volume options, not " + value.dump());
    return table_of(value, defaults, "volume", "volume.");
}

std::string mesh_path(const json& value, const std::string& key, const std::filesystem::path& folder)
{
    if (!value.is_string() || value.get<std::string>().empty())
        throw abcd::InputError(key + " must be a mesh file's path, not " + value.dump());
    const std::filesystem::path path(value.get<std::string>());
    return (path.is_absolute() ? path : folder / path).lexically_normal().string();
}

Query query_of(const std::string& text, const std::filesystem::path& folder, const abcd::Options& defaults,
               const BatchVolume& volume)
{
    json line;
    try {
        line = abcd::detail::parse_strict_json(text);
    } catch (const abcd::InputError& e) {
        throw abcd::InputError(std::string("not JSON: ") + e.what());
    }
    if (!line.is_object()) throw abcd::InputError("a line must be a JSON object, not " + line.dump());
    only_known(line, {"a", "b", "self", "pose_a", "pose_b", "options", "volume"}, "");
    Query q;
    if (line.contains("self")) {
        if (!line["self"].is_boolean())
            throw abcd::InputError("self must be true or false, not " + line["self"].dump());
        q.self = line["self"].get<bool>();
    }
    if (!line.contains("a")) throw abcd::InputError("\"a\" (a mesh file) is required");
    q.a = mesh_path(line["a"], "a", folder);
    if (q.self && line.contains("b")) throw abcd::InputError("\"self\": true takes one mesh, \"a\", not \"b\"");
    if (q.self && line.contains("pose_b")) throw abcd::InputError("\"self\": true has no mesh b to take pose_b");
    if (!q.self) {
        if (!line.contains("b")) throw abcd::InputError("\"b\" (a mesh file) is required (or \"self\": true)");
        q.b = mesh_path(line["b"], "b", folder);
    }
    if (line.contains("pose_a")) q.pose_a = pose_of(line["pose_a"], "pose_a");
    if (line.contains("pose_b")) q.pose_b = pose_of(line["pose_b"], "pose_b");
    q.options = line.contains("options") ? options_of(line["options"], defaults) : defaults;
    if (line.contains("volume"))
        q.volume = volume_of(line["volume"], volume.defaults);
    else if (volume.every_line && !q.self)
        q.volume = volume.defaults;
    if (q.self && q.volume) throw abcd::InputError("\"self\": true has one mesh, and \"volume\" needs two");
    return q;
}

// Meshes by the path they were opened at: a file named by many lines is read once.
class Meshes {
public:
    // The mesh, and whether this call read it from its file.
    std::pair<const abcd::Mesh*, bool> get(const std::string& path)
    {
        if (auto found = meshes_.find(path); found != meshes_.end()) return {&found->second, false};
        return {&meshes_.emplace(path, load_mesh_warning(path)).first->second, true};
    }

private:
    std::map<std::string, abcd::Mesh> meshes_;
};

// The mesh at `path`, and its entry in `inputs`: only the cache knows an
// entry's "loaded" (docs/batch.md), so both meshes of a query come through here.
const abcd::Mesh& input(Meshes& meshes, const std::string& path, json& inputs)
{
    const auto [mesh, loaded] = meshes.get(path);
    inputs.push_back(input_json(path, *mesh));
    inputs.back()["loaded"] = loaded;
    return *mesh;
}

// All a query can throw comes through one call: the loop makes any abcd::Error the line's error record.
json run_query(const Query& q, Meshes& meshes, abcd::Detector& detector, const abcd::Context& context, int index,
               const std::string& picture_dir, const abcd::PictureOptions& view)
{
    json inputs = json::array();
    const abcd::Mesh& a = input(meshes, q.a, inputs);
    const abcd::Mesh* b = q.self ? &a : &input(meshes, q.b, inputs);
    const abcd::Result result =
        q.self ? detector.collide_self(a, q.pose_a, q.options) : detector.collide(a, q.pose_a, *b, q.pose_b, q.options);
    json out = result_json(context, q.options, std::move(inputs), q.self, q.pose_a, q.pose_b, result);
    if (q.volume)
        out["volume"] = volume_json(detector.intersection_volume(a, q.pose_a, *b, q.pose_b, *q.volume), *q.volume);
    if (!picture_dir.empty())
        out["picture"] =
            write_query_picture(picture_dir, index, context, view, a, q.pose_a, *b, q.pose_b, result, q.self);
    return out;
}

// A line holds two paths, two poses and some options: far below this.
constexpr std::size_t kMaxLineBytes = std::size_t(1) << 20;

// The next line of `in` without its newline; false at the end. A line past
// kMaxLineBytes is read to its end but kept only to one byte more, so that
// memory stays bounded whatever the input (/dev/zero holds no newline).
bool read_line(std::istream& in, std::string& text)
{
    text.clear();
    std::streambuf* buffer = in.rdbuf();
    bool any = false;
    for (int c = buffer->sbumpc(); c != std::char_traits<char>::eof(); c = buffer->sbumpc()) {
        any = true;
        if (c == '\n') return true;
        if (text.size() <= kMaxLineBytes) text.push_back(static_cast<char>(c));
    }
    in.setstate(std::ios::eofbit);
    return any;
}

}  // namespace

int run_batch(const std::string& path, const abcd::Options& defaults, const BatchVolume& volume,
              const std::string& picture_dir, const abcd::PictureOptions& view)
{
    std::ifstream file;
    if (path != "-") {
        file.open(path);
        if (!file) {
            std::fprintf(stderr, "collide: cannot read the batch file '%s'\n", path.c_str());
            return kUsage;
        }
    }
    std::istream& in = path == "-" ? std::cin : file;
    const std::string name = path == "-" ? "stdin" : path;
    // Standard input's relative paths are the working directory's.
    const std::filesystem::path folder =
        path == "-" ? std::filesystem::path() : std::filesystem::path(path).parent_path();

    std::optional<abcd::Context> context;
    std::optional<abcd::Detector> detector;
    try {
        if (!picture_dir.empty()) make_picture_dir(picture_dir);
        context = abcd::Context::create();
        detector.emplace(*context);
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "collide: %s\n", e.what());
        return error_status(e);  // a bad ABCD_PLATFORM is the caller's (2), no EGL the machine's (1)
    }
    // A terminal watching a redirected output sees which line runs.
    const bool progress = isatty(STDERR_FILENO) != 0 && isatty(STDOUT_FILENO) == 0;
    Meshes meshes;
    bool bad_input = false, cannot_run = false;
    std::string text;
    int query = 0;
    for (int line = 1; read_line(in, text); ++line) {
        const auto first = text.find_first_not_of(" \t\r");
        if (first == std::string::npos || text[first] == '#') continue;
        json out = {{"query", query}, {"line", line}};
        if (progress) std::fprintf(stderr, "\rline %d (query %d) ", line, query);
        const auto fail = [&](const std::string& message) {
            if (progress) std::fprintf(stderr, "\r\033[K");
            std::fprintf(stderr, "collide: %s:%d: %s\n", name.c_str(), line, message.c_str());
            out["error"] = message;
        };
        try {
            if (text.size() > kMaxLineBytes)
                throw abcd::InputError("longer than " + std::to_string(kMaxLineBytes) + " bytes");
            out.update(run_query(query_of(text, folder, defaults, volume), meshes, *detector, *context, query,
                                 picture_dir, view));
        } catch (const abcd::Error& e) {
            fail(e.what());
            (error_status(e) == kUsage ? bad_input : cannot_run) = true;
        } catch (const std::bad_alloc&) {
            fail("out of memory");
            cannot_run = true;
        }
        std::cout << out.dump() << std::endl;  // flushed: a reader sees each query as it ends
        if (!std::cout) return check_stdout();
        ++query;
    }
    if (progress) std::fprintf(stderr, "\r\033[K");
    if (in.bad()) {
        std::fprintf(stderr, "collide: reading the batch file '%s' failed\n", name.c_str());
        bad_input = true;
    }
    return cannot_run ? kCannotRun : bad_input ? kUsage : 0;
}

}  // namespace collide
