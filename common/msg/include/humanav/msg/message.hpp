#pragma once
// Owning wrapper and field helpers for the C structs idlc generates.
// Memory inside a message is always allocated with dds_alloc so that
// dds_sample_free (driven by the type's descriptor) can release it.

#include <humanav/msg/type_support.hpp>

#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace humanav::msg {

/// A zero-initialised message that frees its strings and sequences when destroyed.
template <IdlType T>
class Owned {
 public:
  Owned() { std::memset(&value_, 0, sizeof value_); }
  ~Owned() { release(); }
  Owned(Owned&& other) noexcept : value_(other.value_) { std::memset(&other.value_, 0, sizeof other.value_); }
  Owned& operator=(Owned&& other) noexcept {
    if (this != &other) {
      release();
      value_ = other.value_;
      std::memset(&other.value_, 0, sizeof other.value_);
    }
    return *this;
  }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;

  T& operator*() { return value_; }
  const T& operator*() const { return value_; }
  T* operator->() { return &value_; }
  const T* operator->() const { return &value_; }
  T* get() { return &value_; }
  const T* get() const { return &value_; }

 private:
  void release() { dds_sample_free(&value_, TypeSupport<T>::descriptor(), DDS_FREE_CONTENTS); }
  T value_;
};

/// The text of a generated string field (NULL reads as empty).
inline std::string_view view(const char* s) { return s ? std::string_view(s) : std::string_view(); }

/// Replaces a string field.
inline void assign(char*& field, std::string_view text) {
  char* copy = static_cast<char*>(dds_alloc(text.size() + 1));
  std::memcpy(copy, text.data(), text.size());
  copy[text.size()] = '\0';
  dds_free(field);
  field = copy;
}

template <class Seq>
using element_t = std::remove_pointer_t<decltype(Seq::_buffer)>;

/// The elements of a generated sequence.
template <class Seq>
std::span<element_t<Seq>> view(Seq& seq) {
  return {seq._buffer, seq._length};
}
template <class Seq>
std::span<const element_t<Seq>> view(const Seq& seq) {
  return {seq._buffer, seq._length};
}

/// Makes the sequence hold n elements; new elements are zero. Existing elements are moved
/// bitwise (C structs are trivially relocatable). Shrinking keeps the buffer: elements past
/// the new length stay allocated and are released with the message, or reused when it grows.
template <class Seq>
std::span<element_t<Seq>> resize(Seq& seq, size_t n) {
  using E = element_t<Seq>;
  if (n > seq._maximum) {
    auto* buffer = static_cast<E*>(dds_alloc(n * sizeof(E)));  // dds_alloc zeroes
    if (seq._buffer) {
      std::memcpy(static_cast<void*>(buffer), seq._buffer, seq._maximum * sizeof(E));
      if (seq._release) dds_free(seq._buffer);
    }
    seq._buffer = buffer;
    seq._maximum = static_cast<uint32_t>(n);
    seq._release = true;
  }
  seq._length = static_cast<uint32_t>(n);
  return {seq._buffer, n};
}

/// Copies trivially copyable elements into a sequence.
template <class Seq, class E = element_t<Seq>>
  requires std::is_trivially_copyable_v<E>
void assign(Seq& seq, std::span<const E> values) {
  auto out = resize(seq, values.size());
  if (!values.empty()) std::memcpy(out.data(), values.data(), values.size_bytes());
}

/// Appends one element and returns it.
template <class Seq>
element_t<Seq>& push_back(Seq& seq) {
  size_t n = seq._length;
  if (n + 1 > seq._maximum) {
    size_t capacity = seq._maximum ? seq._maximum * 2 : 4;
    resize(seq, capacity);
  }
  seq._length = static_cast<uint32_t>(n + 1);
  return seq._buffer[n];
}

}  // namespace humanav::msg
