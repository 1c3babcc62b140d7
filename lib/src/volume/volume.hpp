// The intersection-volume query behind Detector::intersection_volume.
#pragma once

#include <chrono>
#include <cstdint>
#include <string_view>
#include <vector>

#include "abcd/pose.hpp"
#include "abcd/volume.hpp"
#include "pipeline/posed_mesh.hpp"
#include "volume/volume_pass.hpp"

namespace abcd::detail {

/// The index arrays a Detector found closed, by fingerprint, so that a mesh
/// that only moves or deforms is checked once (the latest kMost).
struct ClosedMeshes {
    static constexpr std::size_t kMost = 64;
    std::vector<std::uint64_t> checked;
};

/// One mesh of a volume query: posed, its pose, and what errors call it.
struct VolumeMesh {
    const PosedMesh& posed;
    const Pose& pose;
    std::string_view name;
};

/// Checks that both posed meshes are closed and outward, then measures
/// their intersection (volume.hpp). `start`: when the call began, for
/// VolumeStats::total_ms.
VolumeResult intersection_volume(VolumePass& pass, const VolumeMesh& a, const VolumeMesh& b,
                                 const VolumeOptions& options, ClosedMeshes& closed,
                                 std::chrono::steady_clock::time_point start);

}  // namespace abcd::detail
