#include "config/schema.hpp"

#include <charconv>
#include <cstdio>
#include <cstdlib>

namespace stiction::config {

std::string format_real(double v) {
  char buf[32];
  // Whole numbers as such ("100000", not the shortest "1e+05"): people read these.
  const bool whole = std::isfinite(v) && v == std::trunc(v) && std::fabs(v) < 1e15;
  const auto r = whole ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 0)
                       : std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string Range::text() const {
  const bool lo_inf = std::isinf(lo);
  const bool hi_inf = std::isinf(hi);
  if (lo_inf && hi_inf) return "any";
  if (hi_inf) return std::string(lo_open ? "> " : ">= ") + format_real(lo);
  if (lo_inf) return std::string(hi_open ? "< " : "<= ") + format_real(hi);
  return std::string(lo_open ? "(" : "[") + format_real(lo) + ", " + format_real(hi) +
         (hi_open ? ")" : "]");
}

std::string parse_value(Type type, const Range& range, const std::vector<std::string>& choices,
                        std::string_view unit, const std::string& text, Value& out) {
  out.text = text;
  const std::string units = unit.empty() ? "" : " " + std::string(unit);
  switch (type) {
    case Type::kReal: {
      double v = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() ||
          !std::isfinite(v))
        return "a number in " + range.text() + units;
      if (!range.contains(v)) return "a number in " + range.text() + units;
      out.real = v;
      return {};
    }
    case Type::kInteger: {
      long long v = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() ||
          !range.contains(static_cast<double>(v)))
        return "an integer in " + range.text() + units;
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
      return "true or false";
    case Type::kText:
      return {};
    case Type::kChoice: {
      for (const std::string& c : choices)
        if (c == text) return {};
      std::string s = "one of: ";
      for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
      return s;
    }
  }
  return "a valid value";
}

}  // namespace stiction::config
