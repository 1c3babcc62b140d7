// The one growth policy of every GPU buffer that grows on demand: the
// A-buffers' storage, the prepared triangles, the PCS output, the volume
// pass's buffers. A stage that finds its buffer too small after a pass (the
// fragment lists' records, the PCS output, the volume samples, stencil
// routing's layers) grows it and runs that pass again; the others grow
// before they write. Either way a miss costs a pass or an allocation, so
// growth at least doubles: a run of growing requests reallocates a
// logarithmic number of times, and a retry rarely misses twice.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "gl/gl.hpp"

namespace abcd::detail {

/// What a capacity of `capacity` items becomes for a request of `need`
/// items under a bound of `most` (a memory share): unchanged while it holds
/// `need` and is within `most`; else at least `need` and at least twice
/// `capacity`, never past `most`. A capacity past `most` (the bound was
/// lowered since) is given back: the new one is `need` (at most `most`).
std::size_t grown(std::size_t capacity, std::size_t need, std::size_t most = std::numeric_limits<std::size_t>::max());

/// A GL buffer of `item_bytes`-byte items after `header_bytes`, grown by
/// grown(). Never empty once reserved: GL refuses zero-sized storage, so
/// at least 16 bytes.
class GrowableBuffer {
public:
    static constexpr std::uint64_t kLeastBytes = 16;

    GrowableBuffer(std::string label, std::size_t item_bytes, std::size_t header_bytes = 0,
                   GLbitfield flags = GL_DYNAMIC_STORAGE_BIT);

    /// Room for `need` items, within `most`, by grown(); true when the
    /// storage was made anew (its contents are then undefined).
    bool reserve(std::size_t need, std::size_t most = std::numeric_limits<std::size_t>::max());
    /// Gives the storage back.
    void release();

    GLuint id() const { return buffer_.id(); }
    explicit operator bool() const { return static_cast<bool>(buffer_); }
    /// Items the storage holds.
    std::size_t capacity() const { return capacity_; }
    /// Bytes of the storage; 0 before the first reserve().
    std::uint64_t bytes() const { return buffer_ ? bytes_for(capacity_) : 0; }
    /// Bytes a buffer of `items` items takes.
    std::uint64_t bytes_for(std::size_t items) const;

private:
    std::string label_;
    std::size_t item_bytes_, header_bytes_;
    GLbitfield flags_;
    Buffer buffer_;
    std::size_t capacity_ = 0;
};

}  // namespace abcd::detail
