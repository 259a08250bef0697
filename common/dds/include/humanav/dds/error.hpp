#pragma once
// Errors of the Cyclone DDS C API as C++ exceptions carrying the return code.

#include <dds/dds.h>

#include <stdexcept>
#include <string>

namespace humanav::dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(dds_return_t code, const std::string& what);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

/// Throws DdsError when rc is negative; returns it otherwise (entities, counts).
inline dds_return_t check(dds_return_t rc, const char* what) {
  if (rc < 0) throw DdsError(rc, what);
  return rc;
}

/// RAII owner of one DDS entity handle (deleted with its children).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { reset(); }
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = other.handle_;
      other.handle_ = 0;
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t handle() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  void reset();

 private:
  dds_entity_t handle_ = 0;
};

}  // namespace humanav::dds
