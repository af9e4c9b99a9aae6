// Typed-test parameters shared by the test suites that run in 2D and in 3D.
#pragma once

#include <string>
#include <type_traits>

#include <gtest/gtest.h>

namespace granjam::testing_support {

using Dimensions = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;

/// Names the typed tests "2D" and "3D".
struct DimensionName {
  template <typename T>
  static std::string GetName(int) {
    return std::to_string(T::value) + "D";
  }
};

}  // namespace granjam::testing_support
