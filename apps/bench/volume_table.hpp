// abcd-bench's volume table: Detector::intersection_volume at several
// resolutions against CGAL's exact corefinement (exact_volume.hpp) and
// against the conservative pair query on the same pairs, then against CGAL
// as the triangle count grows (docs/bench.md, "The intersection volume").
#pragma once

#include <filesystem>
#include <string>

#include "abcd/context.hpp"

namespace bench {

/// Runs the table's pairs and the size sweep on `context` (current on this
/// thread), each method in turn and in a changing order, after a warm-up
/// round; writes volume.csv, volume-sizes.csv and volume.gnuplot under
/// `dir` and prints the table. `quick`: two rows and one size, for CI.
/// Throws what the queries throw (abcd::Error, CGAL's std::runtime_error).
void run_volume_table(const abcd::Context& context, bool quick, const std::filesystem::path& dir,
                      const std::string& machine);

/// Runs gnuplot on the volume.gnuplot that run_volume_table wrote in `dir`;
/// false (with a message) where gnuplot failed.
bool draw_volume_chart(const std::filesystem::path& dir);

}  // namespace bench
