// The paper's simulation tuning (Ts 0.05 s, Kc 1.74, Ti 1.14 s; Knocker 0.5/0.2/7.2;
// CR 8; supervisor 0.3 %/s, TP 2 s, margin 1, N_R 4), shared by the core's tests.
#pragma once

#include "control/loop.hpp"

namespace stiction::control {

inline LoopParams paper_loop_params() {
  LoopParams p;
  p.ts = 0.05;
  p.pi = PiParams{1.74, 1.14, 0.0, 100.0};
  p.knocker = KnockerParams{0.5, 0.2, 7.2};
  p.cr = ConstantReinforcementParams{8.0};
  p.supervisor = SupervisorParams{0.3, 2.0, 1.0, 0.0, 4, 0.6};
  p.failsafe = FailsafeParams{FailsafeParams::Action::kHoldLast, 0.0, 1.0};
  return p;
}

}  // namespace stiction::control
