#include "gl/growable.hpp"

#include <algorithm>

namespace abcd::detail {

std::size_t grown(std::size_t capacity, std::size_t need, std::size_t most)
{
    if (need <= capacity && capacity <= most) return capacity;
    const std::size_t kept = capacity <= most ? capacity : 0;
    const std::size_t doubled = kept > std::numeric_limits<std::size_t>::max() / 2 ? kept : 2 * kept;
    return std::min(most, std::max(need, doubled));
}

GrowableBuffer::GrowableBuffer(std::string label, std::size_t item_bytes, std::size_t header_bytes, GLbitfield flags)
    : label_(std::move(label)), item_bytes_(item_bytes), header_bytes_(header_bytes), flags_(flags)
{}

std::uint64_t GrowableBuffer::bytes_for(std::size_t items) const
{
    return std::max<std::uint64_t>(header_bytes_ + std::uint64_t(items) * item_bytes_, kLeastBytes);
}

bool GrowableBuffer::reserve(std::size_t need, std::size_t most)
{
    const std::size_t capacity = grown(capacity_, need, most);
    if (buffer_ && capacity == capacity_) return false;
    capacity_ = capacity;
    buffer_ = make_buffer(label_);
    glNamedBufferStorage(buffer_.id(), static_cast<GLsizeiptr>(bytes_for(capacity_)), nullptr, flags_);
    return true;
}

void GrowableBuffer::release()
{
    buffer_.reset();
    capacity_ = 0;
}

}  // namespace abcd::detail
