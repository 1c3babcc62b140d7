// Must not compile (tests/CMakeLists.txt): a World would keep pointers into
// a mesh that is gone at the end of the statement. With
// -DABCD_LVALUE_CONTROL the same call on a named mesh, which must compile, so
// that the failure is the temporary's and not a missing include.
#include <abcd/shapes.hpp>
#include <abcd/world.hpp>

void add(abcd::World& world)
{
#ifdef ABCD_LVALUE_CONTROL
    static const abcd::Mesh sphere = abcd::uv_sphere();
    world.add_view(sphere);
#else
    world.add_view(abcd::uv_sphere());
#endif
}
