// What a Params::validate() reports: the offending field and what it must be.
#pragma once

namespace stiction::control {

/// Static strings only, so validating never allocates. Empty (what == nullptr)
/// means the parameters are usable.
struct ParamIssue {
  const char* key = nullptr;   ///< field name, as the config key spells it
  const char* what = nullptr;  ///< what was expected
  explicit operator bool() const noexcept { return what != nullptr; }
};

}  // namespace stiction::control
