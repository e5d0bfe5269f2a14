// A loop's backend, as the configuration describes it: which sections it reads
// ([loop.NAME.<block>]) and how to build the hal::Backend.
#pragma once

#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "config/ini_file.hpp"
#include "config/schema.hpp"
#include "hal/backend.hpp"

namespace stiction::daemon {

/// Per-loop backend configuration, type-erased so the daemon config need not
/// know every backend. Implementations live beside the key tables of their
/// backend (src/daemon/backends/).
class BackendConfig {
 public:
  virtual ~BackendConfig() = default;

  /// The block names this backend accepts under [loop.NAME.<block>].
  [[nodiscard]] virtual std::vector<std::string_view> blocks() const = 0;
  /// Apply one of those sections.
  virtual void apply(std::string_view block, const config::IniFile& file,
                     const config::IniSection& section, config::ConfigErrors& errors) = 0;
  /// Cross-checks once every section is in (e.g. the plant step against the
  /// scan period); problems at the offending key's line of `prefix`.<block>.
  virtual void check(double period, const config::IniFile& file, const std::string& prefix,
                     config::ConfigErrors& errors) = 0;
  /// Each block as an INI section with effective values (--print-config).
  virtual void print(const std::string& prefix, std::ostream& out) const = 0;
  /// Build the backend (after check() passed). May throw at start-up.
  [[nodiscard]] virtual std::unique_ptr<hal::Backend> create(double period) const = 0;
  /// Copy (SIGHUP compares a reloaded file with the running one).
  [[nodiscard]] virtual std::unique_ptr<BackendConfig> clone() const = 0;
};

/// A backend kind, as `[loop.NAME] backend = <name>` selects it.
struct BackendKind {
  std::string_view name;
  std::string_view doc;
  std::function<std::unique_ptr<BackendConfig>()> make;
  std::function<void(std::ostream&, const std::string& prefix)> document;
};

/// Every backend this build knows: sim first (the default), then the others.
[[nodiscard]] const std::vector<BackendKind>& backend_kinds();

}  // namespace stiction::daemon
