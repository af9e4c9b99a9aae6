// Shared settings of the OpenMP loops.
#pragma once

#include <cstddef>

namespace granjam {

/// Loops shorter than this run on one thread: below it, starting a team costs more than it saves.
inline constexpr std::size_t kParallelThreshold = 256;

}  // namespace granjam
