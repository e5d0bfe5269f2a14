// Configuration of the `sim` backend: the plant blocks [loop.NAME.valve],
// .process, .noise, .plant (the same tables as the experiment files) and
// [loop.NAME.sim] for fault injection.
#pragma once

#include "daemon/backend_config.hpp"

namespace stiction::daemon {

[[nodiscard]] BackendKind sim_backend_kind();

}  // namespace stiction::daemon
