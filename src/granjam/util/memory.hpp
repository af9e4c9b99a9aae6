// Memory accounting of the engine's arrays.
#pragma once

#include <cstddef>
#include <vector>

namespace granjam {

/// Bytes held by a vector (its capacity).
template <typename T>
std::size_t capacity_bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace granjam
