// Command-line overrides of configuration keys: --set section.key=value.
#pragma once

#include <string>
#include <vector>

#include "config/ini_file.hpp"

namespace stiction::config {

struct Override {
  std::string section;  ///< may contain dots ("loop.fv101.pi")
  std::string key;
  std::string value;
};

/// "section.key=value", split at the last '.' before the '='. Throws
/// std::invalid_argument saying what was expected.
[[nodiscard]] Override parse_override(const std::string& text);

/// The overrides as an INI file named "--set" whose line N is the N-th
/// override, so they go through the same tables and errors as a file.
[[nodiscard]] IniFile overrides_as_file(const std::vector<Override>& overrides);

}  // namespace stiction::config
