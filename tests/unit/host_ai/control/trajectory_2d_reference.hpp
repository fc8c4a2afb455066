// Test-only reference: Trajectory_2D before the split search was made cheaper (see
// trajectory_2d_reference.cpp), for comparing the library's results against.
#pragma once

#include "host_ai/control/trajectory_2d.hpp"

namespace skuba::ai::reference {

Trajectory2D trajectory_2d_reference(const State2D &start, const State2D &goal, const Limits2D &limits,
                                     const Trajectory2DOptions &options = {});

} // namespace skuba::ai::reference
