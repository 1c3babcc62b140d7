// What collide prints: the summary, the option line, and the JSON records
// that say what produced a result (version, mode, options, inputs).
#pragma once
#include <nlohmann/json.hpp>

#include <cstddef>
#include <iosfwd>
#include <string>
#include <type_traits>

#include "abcd/context.hpp"
#include "abcd/detector.hpp"
#include "abcd/mesh.hpp"
#include "abcd/mesh_file.hpp"
#include "abcd/options.hpp"
#include "abcd/result.hpp"
#include "abcd/volume.hpp"

namespace collide {

/// Stats as JSON, with the A-buffer and reduction that produced them.
nlohmann::json stats_json(const abcd::Stats& s, const abcd::Options& o);

/// Every field of an options struct by its table (S::for_each_option), by
/// the row's name: numbers and bools as they are, an enum as its word, an
/// unset optional as null, a point as [x, y, z].
template <class S>
nlohmann::json table_json(const S& options)
{
    nlohmann::json out = nlohmann::json::object();
    S::for_each_option([&](const auto& row) {
        using Row = std::remove_cvref_t<decltype(row)>;
        const auto& value = options.*row.member;
        if constexpr (Row::kind == abcd::OptionKind::Word)
            out[row.name] = row.words[static_cast<std::size_t>(value)];
        else if constexpr (Row::kind == abcd::OptionKind::MaybeNumber)
            out[row.name] = value ? nlohmann::json(*value) : nlohmann::json();
        else if constexpr (Row::kind == abcd::OptionKind::MaybePoint)
            out[row.name] = value ? nlohmann::json{value->x, value->y, value->z} : nlohmann::json();
        else
            out[row.name] = value;
    });
    return out;
}

/// Every field of Options as it was used (an unset eps or pixel size is null:
/// the library chose it, and stats says what it chose).
nlohmann::json options_json(const abcd::Options& o);

/// The version of collide and of the library it runs, and the renderer.
nlohmann::json provenance_json(const abcd::Context& context);

/// An input mesh: its path and size.
nlohmann::json input_json(const std::string& path, const abcd::Mesh& mesh);

/// A pose as 16 numbers, row-major (row 0 ends with the x translation).
nlohmann::json pose_json(const abcd::Pose& pose);

/// One query as collide --json prints it: provenance, mode, options,
/// `inputs` (from input_json), self, pose_a and pose_b, pairs, segments
/// (world coordinates) and stats. collide A B and each line of --batch.
nlohmann::json result_json(const abcd::Context& context, const abcd::Options& options, nlohmann::json inputs, bool self,
                           const abcd::Pose& pose_a, const abcd::Pose& pose_b, const abcd::Result& result);

/// Every field of VolumeOptions as it was used (an unset about_a or about_b
/// is null: each mesh's pose translation).
nlohmann::json volume_options_json(const abcd::VolumeOptions& o);

/// An intersection-volume query as collide --volume --json prints it under
/// "volume": volume, lower, upper, options, stats, roi, wrench_a, wrench_b,
/// gradient_a and gradient_b (a [x, y, z] a vertex, in the meshes' order).
nlohmann::json volume_json(const abcd::VolumeResult& v, const abcd::VolumeOptions& o);

/// result_json written to `out` as one line, the per-pair arrays streamed
/// (collide --json: a query's JSON costs its arrays, not a tree of them);
/// a `volume` that is not null (volume_json) goes under "volume".
void write_result_json(std::ostream& out, const abcd::Context& context, const abcd::Options& options,
                       nlohmann::json inputs, bool self, const abcd::Pose& pose_a, const abcd::Pose& pose_b,
                       const abcd::Result& result, const nlohmann::json& volume = nullptr);

/// load_mesh, with a warning on stderr when the mesh has degenerate
/// triangles. Throws abcd::Error as load_mesh does.
abcd::Mesh load_mesh_warning(const std::string& path);

/// The options on one line, for a terminal.
std::string describe(const abcd::Options& o);
std::string describe(const abcd::VolumeOptions& o);

/// The volume, its bracket and its time on a few lines, for a terminal.
void print_volume(const abcd::VolumeResult& v, const abcd::VolumeOptions& o);

void print_summary(const std::string& name_a, const abcd::Mesh& a, const std::string& name_b, const abcd::Mesh& b,
                   const abcd::Result& result, const abcd::Context& context, const abcd::Options& options);

}  // namespace collide
