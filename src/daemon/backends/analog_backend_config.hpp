// Configuration of the `analog` backend (4-20 mA through the Linux IIO sysfs
// ABI, hal/analog/): [loop.NAME.analog] (the sysfs root), .analog_in (the PV
// input, NAMUR NE43), .analog_out (the OP output) and .analog_readback (an
// input measuring the output loop, with [loop.NAME.analog_out] readback = input).
#pragma once

#include "daemon/backend_config.hpp"

namespace stiction::daemon {

[[nodiscard]] BackendKind analog_backend_kind();

}  // namespace stiction::daemon
