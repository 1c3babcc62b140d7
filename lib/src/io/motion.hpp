// Kinematic motion for scenes: rigid poses and vertex deformations as
// functions of time (no physics engine: a scene states where things are).
#pragma once

#include <limits>
#include <optional>
#include <span>
#include <variant>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "abcd/detector.hpp"

namespace abcd::detail {

// Every motion and deformation runs on its own clock tau = max(0, t - start):
// before `start` it holds its initial state; a negative start means it is
// already under way at t = 0.

/// Where an object is before it moves: its pose is
/// T(position) R(rotation) S(scale) T(-centre), where scale and centre fit
/// the mesh to the scene's `size` (1 and the origin without one).
struct Placement {
    glm::dvec3 position{0.0};
    std::optional<glm::dvec4> rotation;  ///< degrees, then the axis (unit)
    double scale = 1.0;
    glm::dvec3 centre{0.0};
};

struct Static {};

/// Dropped from `height` above its position, it falls with `gravity` and
/// stops there, spinning about `spin_axis` (world, through the object's
/// position) until it lands.
struct Falling {
    double height = 1.0;                  ///< metres above the rest position at tau = 0
    double gravity = 9.81;                ///< metres / second^2
    double spin = 0.0;                    ///< degrees / second while falling
    glm::dvec3 spin_axis{0.0, 1.0, 0.0};  ///< unit
};

/// Turns about the world axis through `centre` (default: its position).
struct Rotating {
    glm::dvec3 axis{0.0, 1.0, 0.0};  ///< unit
    double speed = 0.0;              ///< degrees / second
    std::optional<glm::dvec3> centre;
};

/// Moves at `velocity` for `duration` seconds, then stays.
struct Linear {
    glm::dvec3 velocity{0.0};  ///< metres / second
    double duration = std::numeric_limits<double>::infinity();
};

struct Motion {
    std::variant<Static, Falling, Rotating, Linear> kind;
    double start = 0.0;  ///< seconds
};

/// The object's pose at time t.
Pose pose_at(const Motion& motion, const Placement& placement, double t);

/// A travelling sine wave in the object's frame: every vertex p moves along
/// `along` by amplitude sin(2 pi (dot(p, direction) - speed tau) / wavelength).
struct Sine {
    double amplitude = 0.0;               ///< metres
    double wavelength = 1.0;              ///< metres
    double speed = 0.0;                   ///< metres / second along `direction`
    glm::dvec3 direction{1.0, 0.0, 0.0};  ///< unit: the wave travels along it
    glm::dvec3 along{0.0, 1.0, 0.0};      ///< unit: the vertices move along it
};

/// A sheet in the object's xz plane folded up and over about a line: the
/// part beyond the line (on the side `towards` points to) is bent around a
/// cylinder of `radius` by an angle going from `from` to `to` at `speed`
/// degrees a second; past 180 degrees it comes down through the rest. Height
/// off the plane (an earlier deformation) follows the bent surface's normal.
struct Fold {
    glm::dvec2 point{0.0};          ///< on the fold line, (x, z)
    glm::dvec2 towards{1.0, 0.0};   ///< unit (x, z), into the part that folds
    double radius = 0.05;           ///< metres (0: a sharp crease)
    double from = 0.0, to = 180.0;  ///< degrees
    double speed = 90.0;            ///< degrees / second (positive)
};

struct Deformation {
    std::variant<Sine, Fold> kind;
    double start = 0.0;  ///< seconds
};

/// Moves `positions` (object frame) as the deformation has them at time t.
void deform(const Deformation& deformation, double t, std::span<glm::vec3> positions);

/// A number that differs between two times exactly when the deformation
/// moves the vertices differently at them (the sine's phase, the fold's angle).
double deformation_state(const Deformation& deformation, double t);

}  // namespace abcd::detail
