#include "config/schema.hpp"

#include <charconv>
#include <cstdio>
#include <cstdlib>

namespace stiction::config {

std::string parse_value(Type type, const Range& range, const std::vector<std::string>& choices,
                        std::string_view unit, const std::string& text, Value& out) {
  out.text = text;
  std::string units;  // appended, not " " + std::string: see print_section
  if (!unit.empty()) {
    units = ' ';
    units += unit;
  }
  switch (type) {
    case Type::kReal: {
      double v = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      // inf / -inf only where the range has no end at all (a limit that is "none");
      // NaN never.
      const bool unbounded = std::isinf(range.lo) && std::isinf(range.hi);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() ||
          std::isnan(v) || (!std::isfinite(v) && !unbounded))
        return "a " + accepted_values(type, range, choices) + units;
      if (!range.contains(v)) return "a " + accepted_values(type, range, choices) + units;
      out.real = v;
      return {};
    }
    case Type::kInteger: {
      long long v = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() ||
          !range.contains(static_cast<double>(v)))
        return "an " + accepted_values(type, range, choices) + units;
      out.integer = v;
      out.real = static_cast<double>(v);
      return {};
    }
    case Type::kBool:
      if (text == "true" || text == "yes" || text == "on" || text == "1") {
        out.boolean = true;
        return {};
      }
      if (text == "false" || text == "no" || text == "off" || text == "0") {
        out.boolean = false;
        return {};
      }
      return accepted_values(type, range, choices);
    case Type::kText:
      if (text.size() > kMaxTextLength)
        return accepted_values(type, range, choices) + ", found " + std::to_string(text.size());
      return {};
    case Type::kChoice: {
      for (const std::string& c : choices)
        if (c == text) return {};
      return accepted_values(type, range, choices);
    }
  }
  return "a valid value";
}

std::string accepted_values(Type type, const Range& range,
                            const std::vector<std::string>& choices) {
  switch (type) {
    case Type::kReal:
      return "number in " + to_text(range);
    case Type::kInteger:
      return "integer in " + to_text(range);
    case Type::kBool:
      return "true or false";
    case Type::kText:
      return "text of at most " + std::to_string(kMaxTextLength) + " characters";
    case Type::kChoice: {
      std::string s = "one of: ";
      for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
      return s;
    }
  }
  return "a valid value";
}

}  // namespace stiction::config
