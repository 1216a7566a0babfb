// How a vertex may move while remeshing: one notion for RAR (phase 1) and the local editing of
// phase 2.
#pragma once

#include <cstdint>

namespace lwr {

//! How a vertex may move: freely on the surface, sliding along its constraint line (a vertex with
//! two constrained edges), or not at all (locked, a corner, an end of a line).
enum class Freedom : uint8_t { Free, Slide, Fixed };

}  // namespace lwr
