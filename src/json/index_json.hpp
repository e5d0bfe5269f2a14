// JSON view of the control core's performance indexes, for stiction-sim's
// summary.json and the daemon's status (the core itself knows nothing of JSON).
#pragma once

#include <nlohmann/json.hpp>

#include "control/performance_indexes.hpp"

namespace stiction::control {

/// nlohmann::json's to_json hook (found by argument-dependent lookup):
/// nlohmann::json j = snapshot;
inline void to_json(nlohmann::json& j, const IndexSnapshot& ix) {
  j = {{"duration_s", ix.duration},
       {"iae", ix.iae},
       {"ise", ix.ise},
       {"vr", ix.vr},
       {"stem_travel", ix.stem_travel},
       {"op_travel", ix.op_travel},
       {"pulses", ix.pulses},
       {"hold_time_s", ix.hold_time},
       {"failsafe_time_s", ix.failsafe_time}};
}

}  // namespace stiction::control
