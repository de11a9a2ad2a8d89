#pragma once

namespace cropline::engine::priority {

// Event priorities: at equal times lower values run first, then first scheduled first.
inline constexpr int urgent = -64;  // interrupts and process starts, as in SimPy
inline constexpr int normal = 0;
inline constexpr int late = 64;  // statistics resets, end-of-window bookkeeping

}  // namespace cropline::engine::priority
