#include <humanav/dds/error.hpp>

namespace humanav::dds {

DdsError::DdsError(dds_return_t code, const std::string& what)
    : std::runtime_error(what + " failed: " + dds_strretcode(code) + " (" + std::to_string(code) + ")"), code_(code) {}

void Entity::reset() {
  // Deleting a parent already deleted this entity; the resulting error is expected.
  if (handle_ > 0) dds_delete(handle_);
  handle_ = 0;
}

}  // namespace humanav::dds
