// flip_world's log helpers: one printf-style line on stdout (prefixed "flip_world: ", flushed)
// and the process's CPU time.
#pragma once

namespace flip::sim_world {

inline constexpr double kStatusPeriodS = 10.0;  // wall s between status lines

void line(const char* format, ...) __attribute__((format(printf, 1, 2)));

double processCpuSeconds();  // user + system CPU of this process so far, s

}  // namespace flip::sim_world
