// Kinematic motion (see motion.hpp).
#include "io/motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace abcd::detail {
namespace {

double clock(double start, double t) { return std::max(0.0, t - start); }

template <class... F>
struct Overloaded : F... {
    using F::operator()...;
};
// C++20 deduces this aggregate's arguments by itself, but clang before 17
// does not (P1816): the fuzzers are built with clang 14.
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

double fold_angle(const Fold& fold, double tau)
{
    const double travel = std::min(std::abs(fold.to - fold.from), fold.speed * tau);
    return fold.from + (fold.to >= fold.from ? travel : -travel);
}

}  // namespace

Pose pose_at(const Motion& motion, const Placement& placement, double t)
{
    const double tau = clock(motion.start, t);
    glm::dvec3 position = placement.position;
    double spin_degrees = 0.0;
    glm::dvec3 spin_axis{0.0, 1.0, 0.0};
    Pose outer(1.0);
    bool moved = false;
    std::visit(Overloaded{
                   [](const Static&) {},
                   [&](const Falling& f) {
                       const double landing = std::sqrt(2.0 * f.height / f.gravity);
                       const double s = std::min(tau, landing);
                       // Landed: exactly the rest position, not one rounded from the formula.
                       if (s < landing) position.y += f.height - 0.5 * f.gravity * s * s;
                       spin_degrees = f.spin * s;
                       spin_axis = f.spin_axis;
                   },
                   [&](const Rotating& r) {
                       const glm::dvec3 c = r.centre.value_or(placement.position);
                       outer = glm::translate(Pose(1.0), c);
                       outer = glm::rotate(outer, glm::radians(r.speed * tau), r.axis);
                       outer = glm::translate(outer, -c);
                       moved = true;
                   },
                   [&](const Linear& l) {
                       outer = glm::translate(Pose(1.0), l.velocity * std::min(tau, l.duration));
                       moved = true;
                   },
               },
               motion.kind);
    // One glm call per factor, in the order translate, rotate, scale,
    // translate by -centre: the same product grouped otherwise rounds
    // differently, and a scene's pose must equal bit for bit one built
    // independently by these plain calls (tests compare the two exactly).
    Pose pose = glm::translate(Pose(1.0), position);
    if (spin_degrees != 0.0) pose = glm::rotate(pose, glm::radians(spin_degrees), spin_axis);
    if (const auto& r = placement.rotation) pose = glm::rotate(pose, glm::radians(r->x), glm::dvec3(r->y, r->z, r->w));
    pose = glm::scale(pose, glm::dvec3(placement.scale));
    pose = glm::translate(pose, -placement.centre);
    return moved ? outer * pose : pose;
}

void deform(const Deformation& deformation, double t, std::span<glm::vec3> positions)
{
    const double tau = clock(deformation.start, t);
    std::visit(Overloaded{
                   [&](const Sine& s) {
                       const double k = 2.0 * std::numbers::pi / s.wavelength;
                       const double shift = s.speed * tau;
                       for (auto& p : positions) {
                           const glm::dvec3 q(p);
                           p = glm::vec3(q +
                                         s.along * (s.amplitude * std::sin(k * (glm::dot(q, s.direction) - shift))));
                       }
                   },
                   [&](const Fold& f) {
                       const double theta = glm::radians(fold_angle(f, tau));
                       const glm::dvec3 up(0.0, 1.0, 0.0);
                       const glm::dvec3 u(f.towards.x, 0.0, f.towards.y);  // across the line, into the flap
                       const glm::dvec3 w = glm::cross(u, up);             // along the line
                       const glm::dvec3 origin(f.point.x, 0.0, f.point.y);
                       const double arc = f.radius * theta;
                       for (auto& p : positions) {
                           const glm::dvec3 q = glm::dvec3(p) - origin;
                           const double d = glm::dot(q, u);
                           if (d <= 0.0) continue;
                           const double h = glm::dot(q, up);
                           // On the cylinder up to the arc's length, then straight on along its tangent.
                           const double phi = d < arc ? d / f.radius : theta;
                           glm::dvec3 at = f.radius * (std::sin(phi) * u + (1.0 - std::cos(phi)) * up);
                           if (d > arc) at += (d - arc) * (std::cos(theta) * u + std::sin(theta) * up);
                           const glm::dvec3 normal = -std::sin(phi) * u + std::cos(phi) * up;
                           p = glm::vec3(origin + glm::dot(q, w) * w + at + h * normal);
                       }
                   },
               },
               deformation.kind);
}

double deformation_state(const Deformation& deformation, double t)
{
    const double tau = clock(deformation.start, t);
    return std::visit(Overloaded{
                          [&](const Sine& s) { return s.speed * tau; },
                          [&](const Fold& f) { return fold_angle(f, tau); },
                      },
                      deformation.kind);
}

}  // namespace abcd::detail
