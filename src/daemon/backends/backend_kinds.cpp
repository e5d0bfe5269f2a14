#include "daemon/backend_config.hpp"
#include "daemon/backends/analog_backend_config.hpp"
#include "daemon/backends/sim_backend_config.hpp"
#include "daemon/backends/socketcan_backend_config.hpp"

namespace stiction::daemon {

const std::vector<BackendKind>& backend_kinds() {
  static const std::vector<BackendKind> kinds{sim_backend_kind(), socketcan_backend_kind(),
                                              analog_backend_kind()};
  return kinds;
}

}  // namespace stiction::daemon
