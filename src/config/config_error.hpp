// A configuration error that names where it is and what was expected.
#pragma once

#include <string>
#include <vector>

namespace stiction::config {

struct ConfigError {
  std::string file;      ///< path as given
  int line = 0;          ///< 1-based; 0 when the problem has no line (missing file)
  std::string section;   ///< without brackets; empty if none
  std::string key;       ///< empty for section- or file-level problems
  std::string value;     ///< the offending text, if any
  std::string expected;  ///< what would have been accepted

  /// "file:line: [section] key = "value": expected", parts omitted when empty.
  [[nodiscard]] std::string message() const;
};

using ConfigErrors = std::vector<ConfigError>;

/// Thrown at start-up by loaders that cannot continue; carries every error found.
class ConfigException : public std::exception {
 public:
  explicit ConfigException(ConfigErrors errors);
  [[nodiscard]] const char* what() const noexcept override { return text_.c_str(); }
  [[nodiscard]] const ConfigErrors& errors() const noexcept { return errors_; }

 private:
  ConfigErrors errors_;
  std::string text_;
};

}  // namespace stiction::config
