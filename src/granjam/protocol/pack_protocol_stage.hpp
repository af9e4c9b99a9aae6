// The stages of a rung of the packing protocol (protocol/pack_protocol.hpp).
#pragma once

#include <cstdint>

namespace granjam {

enum class PackStage : std::uint8_t { compression = 0, relaxation = 1, done = 2 };

}  // namespace granjam
