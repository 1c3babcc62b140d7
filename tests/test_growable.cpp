// The one growth policy of the growable buffers (growable.hpp).
#include <catch2/catch.hpp>

#include "gl/growable.hpp"
#include "gl_fixture.hpp"

using namespace abcd::detail;

TEST_CASE("buffers grow at least twofold, never past their bound, and give back what a lowered bound forbids",
          "[growable]")
{
    CHECK(grown(0, 0) == 0);
    CHECK(grown(0, 100) == 100);         // the first allocation: what is needed
    CHECK(grown(100, 80) == 100);        // holds it: kept
    CHECK(grown(100, 101) == 200);       // at least twice
    CHECK(grown(100, 500) == 500);       // or what is needed
    CHECK(grown(100, 150, 120) == 120);  // never past the bound
    CHECK(grown(100, 500, 120) == 120);  // not even to what is needed
    CHECK(grown(100, 80, 90) == 80);     // past a lowered bound: given back
    CHECK(grown(100, 100, 100) == 100);

    abcd::test::context();
    GrowableBuffer buffer("abcd test buffer", 12, 8);
    CHECK(buffer.bytes() == 0);
    CHECK(buffer.reserve(0));  // never empty once reserved
    CHECK(buffer.bytes() == GrowableBuffer::kLeastBytes);
    CHECK(buffer.reserve(10));
    CHECK(buffer.bytes() == 8 + 10 * 12);
    CHECK_FALSE(buffer.reserve(10));
    CHECK(buffer.reserve(11));
    CHECK(buffer.capacity() == 20);
    GLint64 size = 0;
    glGetNamedBufferParameteri64v(buffer.id(), GL_BUFFER_SIZE, &size);
    CHECK(static_cast<std::uint64_t>(size) == buffer.bytes());
    buffer.release();
    CHECK(buffer.bytes() == 0);
    CHECK_FALSE(buffer);
}
