// An INI file read with inih, keeping the line of every section and entry.
#pragma once

#include <string>
#include <vector>

#include "config/config_error.hpp"

namespace stiction::config {

struct IniEntry {
  std::string key;
  std::string value;
  int line = 0;
};

struct IniSection {
  std::string name;
  int line = 0;  ///< of the [header]
  std::vector<IniEntry> entries;

  [[nodiscard]] const IniEntry* find(std::string_view key) const noexcept;
};

/// The whole file, in order. Syntax problems are collected, not thrown: every
/// line is checked, so one run reports all of them.
struct IniFile {
  std::string path;
  std::vector<IniSection> sections;
  ConfigErrors errors;  ///< syntax, duplicates, over-long lines, binary data, I/O

  [[nodiscard]] const IniSection* find(std::string_view section) const noexcept;
};

/// Longest line accepted, in characters: Debian's inih is built with
/// INI_MAX_LINE 200, which includes the line end and the terminator.
inline constexpr int kMaxLineLength = 197;
/// Larger files are refused before parsing.
inline constexpr std::size_t kMaxFileSize = 1 << 20;

/// Parse `text` as if read from `path`. Errors: a line longer than
/// kMaxLineLength, a NUL or other control byte, a line that is neither a
/// [section], a comment nor key = value, a key outside any section, a section
/// or a key given twice, a continuation line.
[[nodiscard]] IniFile parse_ini(std::string path, const std::string& text);

/// Read and parse a file. A missing or unreadable file is an error at line 0.
[[nodiscard]] IniFile read_ini(const std::string& path);

}  // namespace stiction::config
