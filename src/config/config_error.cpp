#include "config/config_error.hpp"

namespace stiction::config {

namespace {
// Values are echoed back quoted and cut short, so binary junk or a 10 kB line
// cannot flood the log.
std::string printable(const std::string& s) {
  std::string out;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (out.size() >= 60) {
      out += "...";
      break;
    }
    if (u < 0x20 || u >= 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out;
}
}  // namespace

std::string ConfigError::message() const {
  // Appends only: GCC 12 warns (-Wrestrict, a false positive) on
  // "literal" + std::string&& at -O3.
  std::string m = file;
  if (line > 0) m.append(":").append(std::to_string(line));
  m.append(":");
  if (!section.empty()) m.append(" [").append(printable(section)).append("]");
  if (!key.empty()) m.append(" ").append(printable(key));
  if (!key.empty() || !value.empty()) m.append(" = \"").append(printable(value)).append("\"");
  if (!expected.empty()) m.append(m.back() == ':' ? " " : ": ").append(expected);
  return m;
}

ConfigException::ConfigException(ConfigErrors errors) : errors_(std::move(errors)) {
  for (const ConfigError& e : errors_) text_ += e.message() + "\n";
  if (!text_.empty()) text_.pop_back();
}

}  // namespace stiction::config
