// The declarative key table: one declaration per key drives parsing,
// validation, --print-config and the reference documentation.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/interval.hpp"
#include "config/config_error.hpp"
#include "config/ini_file.hpp"

namespace stiction::config {

enum class Type { kReal, kInteger, kBool, kText, kChoice };

/// Longest text value, in characters: with the longest key name and " = " it
/// stays within kMaxLineLength, so what --print-config writes loads again.
inline constexpr std::size_t kMaxTextLength = 160;

/// Whether SIGHUP may change a key on a running daemon.
enum class Reload { kRestart, kLive };

/// A key's numeric range: the Interval constant of the Params field it binds
/// (common/interval.hpp), so the range is written once.
using Range = Interval;
using ::stiction::at_least;
using ::stiction::closed;
using ::stiction::closed_open;
using ::stiction::format_real;
using ::stiction::open_closed;

/// A value after its type was checked.
struct Value {
  std::string text;  ///< as written (trimmed)
  double real = 0;   ///< kReal, kInteger
  long long integer = 0;
  bool boolean = false;
};

/// One key of a section. T is the struct the section fills.
template <class T>
struct Key {
  std::string_view name;
  Type type;
  std::string_view unit;  ///< "s", "%", "%/s", "Hz", "" ...
  Range range;            ///< kReal / kInteger only
  std::string fallback;   ///< default, as it would be written
  Reload reload;
  std::string_view doc;
  std::vector<std::string> choices;  ///< kChoice only
  /// Store a type-checked, in-range value; return "" or what was expected.
  std::function<std::string(T&, const Value&)> set;
  /// The current value, as config text.
  std::function<std::string(const T&)> get;
  bool required = false;  ///< must be given; `fallback` is then unused
};

/// A section's keys. Sections of one kind may repeat under different names
/// (e.g. [loop.NAME]); the application decides which block a section uses.
template <class T>
struct Block {
  std::string_view name;  ///< the section name, or the last part of it
  std::string_view doc;
  std::vector<Key<T>> keys;

  [[nodiscard]] const Key<T>* find(std::string_view key) const noexcept {
    for (const Key<T>& k : keys)
      if (k.name == key) return &k;
    return nullptr;
  }
};

// -- Parsing -----------------------------------------------------------------

/// Type- and range-check `text` for key k; "" or what was expected.
std::string parse_value(Type type, const Range& range, const std::vector<std::string>& choices,
                        std::string_view unit, const std::string& text, Value& out);

/// Set every key of the block to its default (required keys are left alone).
template <class T>
void apply_defaults(const Block<T>& block, T& target) {
  for (const Key<T>& k : block.keys) {
    if (k.required) continue;
    Value v;
    if (parse_value(k.type, k.range, k.choices, k.unit, k.fallback, v).empty()) k.set(target, v);
  }
}

/// How apply_section() treats a section.
enum class Apply {
  kAll,       ///< a section of a file: every key applies, required keys must be there
  kOverlay,   ///< an override on top of a file (--set): required keys are not needed
  kLiveOnly,  ///< SIGHUP: only Reload::kLive keys apply; the others are checked only
};

/// Apply one section to `target`: unknown keys, bad values and (for kAll)
/// missing required keys are appended to `errors` with file:line. Keys not in
/// the section keep whatever `target` had (normally the defaults).
template <class T>
void apply_section(const Block<T>& block, const std::string& path, const IniSection& section,
                   T& target, ConfigErrors& errors, Apply how = Apply::kAll) {
  for (const IniEntry& e : section.entries) {
    const Key<T>* k = block.find(e.key);
    if (k == nullptr) {
      std::string known;
      for (const Key<T>& c : block.keys) known += (known.empty() ? "" : ", ") + std::string(c.name);
      errors.push_back({path, e.line, section.name, e.key, e.value,
                        "a key of [" + section.name + "]: " + known});
      continue;
    }
    Value v;
    std::string why = parse_value(k->type, k->range, k->choices, k->unit, e.value, v);
    if (why.empty() && (how != Apply::kLiveOnly || k->reload == Reload::kLive))
      why = k->set(target, v);
    if (!why.empty()) errors.push_back({path, e.line, section.name, e.key, e.value, why});
  }
  for (const Key<T>& k : block.keys)
    if (how == Apply::kAll && k.required && section.find(k.name) == nullptr)
      errors.push_back({path, section.line, section.name, std::string(k.name), "",
                        "this required key (" + std::string(k.doc) + ")"});
}

// -- Presentation ----------------------------------------------------------------

/// What a key of this type accepts, without an article: "number in [0, 100]",
/// "one of: pi, pi+knocker", "text of at most 160 characters". The one wording
/// of the docs, the --print-config comments and parse_value's errors.
std::string accepted_values(Type type, const Range& range, const std::vector<std::string>& choices);

/// accepted_values() of a key.
template <class T>
std::string describe(const Key<T>& k);

/// Write the section with its effective values and, as comments, unit, range,
/// default and whether SIGHUP applies it. Keys for which `skip` is true (keys
/// that do not apply, which a file may not give) are left out.
template <class T>
void print_section(const Block<T>& block, const std::string& section, const T& current,
                   std::ostream& out, const std::function<bool(std::string_view)>& skip = {}) {
  out << "[" << section << "]\n";
  for (const Key<T>& k : block.keys) {
    if (skip && skip(k.name)) continue;
    std::string line = std::string(k.name) + " = " + k.get(current);
    if (line.size() < 32) line.resize(32, ' ');
    // Appended piece by piece: GCC 12 at -O3 reports "literal" + std::string as
    // a 2^63-byte overlapping memcpy (-Wrestrict, GCC bug 105329).
    std::string comment = "; ";
    comment += describe(k);
    if (!k.unit.empty()) {
      comment += ' ';
      comment += k.unit;
    }
    if (k.required) {
      comment += ", required";
    } else {
      comment += ", default ";
      comment += k.fallback.empty() ? std::string_view("empty") : std::string_view(k.fallback);
    }
    if (k.reload == Reload::kLive) comment += ", SIGHUP";
    // What is printed must load again: a long text value takes its comment to
    // the line above rather than past kMaxLineLength.
    if (line.size() + 1 + comment.size() > static_cast<std::size_t>(kMaxLineLength))
      out << comment << "\n" << k.name << " = " << k.get(current) << "\n";
    else
      out << line << " " << comment << "\n";
  }
  out << "\n";
}

/// Markdown table: key | type and range | unit | default | SIGHUP | meaning.
template <class T>
void document_block(const Block<T>& block, std::string_view section_title, std::ostream& out);

// -- Key builders (the common cases) ------------------------------------------

template <class T>
const T& defaults_of() {
  // T() rather than T{}: GCC 12 at -O3 reports the unwinding of T{}'s
  // member-wise initialisation as a use of an uninitialised string
  // (-Wmaybe-uninitialized, a false positive); the value is the same.
  static const T d = T();
  return d;
}
// `field` is a generic lambda returning a reference to the bound member, for
// both const and non-const T: [](auto& p) -> auto& { return p.pi.kc; }.
// Defaults are read from a value-initialised T, so the documented member
// initialisers of the Params structs stay the one place a default is written.

/// A real-valued key bound to a double field through `field`.
template <class T, class F>
Key<T> real(std::string_view name, std::string_view unit, Range range, Reload reload,
            std::string_view doc, F field) {
  return Key<T>{name,
                Type::kReal,
                unit,
                range,
                format_real(field(defaults_of<T>())),
                reload,
                doc,
                {},
                [field](T& t, const Value& v) {
                  field(t) = v.real;
                  return std::string();
                },
                [field](const T& t) { return format_real(field(t)); }};
}

template <class T, class F>
Key<T> integer(std::string_view name, std::string_view unit, Range range, Reload reload,
               std::string_view doc, F field) {
  return Key<T>{name,
                Type::kInteger,
                unit,
                range,
                std::to_string(field(defaults_of<T>())),
                reload,
                doc,
                {},
                [field](T& t, const Value& v) {
                  field(t) = static_cast<std::remove_reference_t<decltype(field(t))>>(v.integer);
                  return std::string();
                },
                [field](const T& t) { return std::to_string(field(t)); }};
}

template <class T, class F>
Key<T> boolean(std::string_view name, Reload reload, std::string_view doc, F field) {
  return Key<T>{name,
                Type::kBool,
                "",
                {},
                field(defaults_of<T>()) ? "true" : "false",
                reload,
                doc,
                {},
                [field](T& t, const Value& v) {
                  field(t) = v.boolean;
                  return std::string();
                },
                [field](const T& t) { return std::string(field(t) ? "true" : "false"); }};
}

enum class Presence { kOptional, kRequired };

template <class T, class F>
Key<T> text(std::string_view name, Reload reload, std::string_view doc, F field,
            Presence presence = Presence::kOptional) {
  return Key<T>{name,
                Type::kText,
                "",
                {},
                std::string(field(defaults_of<T>())),
                reload,
                doc,
                {},
                [field](T& t, const Value& v) {
                  field(t) = v.text;
                  return std::string();
                },
                [field](const T& t) { return std::string(field(t)); },
                presence == Presence::kRequired};
}

/// A key whose value is one of `names`, mapped to `values` of the field's type.
template <class T, class E, class F>
Key<T> choice(std::string_view name, std::vector<std::pair<std::string, E>> options, Reload reload,
              std::string_view doc, F field) {
  std::vector<std::string> names;
  std::string fallback_text;
  for (const auto& [n, v] : options) {
    names.push_back(n);
    if (v == field(defaults_of<T>())) fallback_text = n;
  }
  return Key<T>{name,
                Type::kChoice,
                "",
                {},
                fallback_text,
                reload,
                doc,
                names,
                [field, options](T& t, const Value& v) {
                  for (const auto& [n, e] : options)
                    if (n == v.text) field(t) = e;
                  return std::string();
                },
                [field, options](const T& t) {
                  for (const auto& [n, e] : options)
                    if (e == field(t)) return n;
                  return std::string("?");
                }};
}

// -- Templates defined here so any T works -------------------------------------

template <class T>
std::string describe(const Key<T>& k) {
  return accepted_values(k.type, k.range, k.choices);
}

template <class T>
void document_block(const Block<T>& block, std::string_view section_title, std::ostream& out) {
  out << "### `[" << section_title << "]`\n\n" << block.doc << "\n\n";
  out << "| key | accepts | unit | default | SIGHUP | meaning |\n";
  out << "|---|---|---|---|---|---|\n";
  for (const Key<T>& k : block.keys) {
    std::string accepts = describe(k);
    for (std::size_t p = 0; (p = accepts.find('|', p)) != std::string::npos; p += 2)
      accepts.replace(p, 1, "\\|");
    out << "| `" << k.name << "` | " << accepts << " | " << k.unit << " | "
        << (k.required           ? "required"
            : k.fallback.empty() ? "(empty)"
                                 : "`" + k.fallback + "`")
        << " | " << (k.reload == Reload::kLive ? "yes" : "no") << " | " << k.doc << " |\n";
  }
  out << "\n";
}

}  // namespace stiction::config
