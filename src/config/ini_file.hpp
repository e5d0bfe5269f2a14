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
  std::string source;  ///< where it came from, if not the IniFile's path (e.g. "--set")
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

/// `file` with the entries of `overlay` (e.g. --set overrides) taking the place
/// of the file's: what a key's effective value is, and where it came from, for
/// errors found after both were applied.
[[nodiscard]] IniFile merge_overlay(const IniFile& file, const IniFile& overlay);

/// An error about `key` in `section`: at the line (and in the file, or --set)
/// that set it, or at the section's header with the value "(default)".
[[nodiscard]] ConfigError error_at(const IniFile& file, const std::string& section,
                                   std::string_view key, std::string expected);

/// The file an entry of `file` came from.
[[nodiscard]] inline const std::string& source_of(const IniFile& file, const IniEntry* e) {
  return e && !e->source.empty() ? e->source : file.path;
}

}  // namespace stiction::config
