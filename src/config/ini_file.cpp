#include "config/ini_file.hpp"

#include <ini.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace stiction::config {

const IniEntry* IniSection::find(std::string_view key) const noexcept {
  for (const IniEntry& e : entries)
    if (e.key == key) return &e;
  return nullptr;
}

const IniSection* IniFile::find(std::string_view section) const noexcept {
  for (const IniSection& s : sections)
    if (s.name == section) return &s;
  return nullptr;
}

namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// inih pulls lines through this reader, so the reader knows the line number
// of every entry the handler receives (Debian's inih gives the handler none),
// and screens each line before inih sees it.
struct Parse {
  IniFile* file;
  const std::string* text;
  std::size_t pos = 0;
  int line = 0;
  std::string current;  // section the reader last saw

  void error(std::string section, std::string key, std::string value, std::string expected) {
    file->errors.push_back(ConfigError{file->path, line, std::move(section), std::move(key),
                                       std::move(value), std::move(expected)});
  }

  // Returns the line to hand to inih (possibly blanked).
  std::string screen(std::string_view raw) {
    if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
    for (char c : raw) {
      const auto u = static_cast<unsigned char>(c);
      if ((u < 0x20 && c != '\t') || u == 0x7f) {
        error(current, "", std::string(raw.substr(0, 40)),
              "text, found binary data (control byte " + std::to_string(u) + ")");
        return {};
      }
    }
    if (raw.size() > static_cast<std::size_t>(kMaxLineLength)) {
      error(current, "", std::string(raw.substr(0, 40)),
            "a line of at most " + std::to_string(kMaxLineLength) + " characters, found " +
                std::to_string(raw.size()));
      return {};
    }
    const std::string_view t = trim(raw);
    if (t.empty() || t.front() == ';' || t.front() == '#') return std::string(raw);
    if (t.front() == '[') {
      const auto close = t.find(']');
      if (close == std::string_view::npos) {
        error("", "", std::string(t), "a section header of the form [name]");
        return {};
      }
      const std::string name(trim(t.substr(1, close - 1)));
      const std::string_view rest = trim(t.substr(close + 1));
      if (name.empty() || (!rest.empty() && rest.front() != ';' && rest.front() != '#')) {
        error("", "", std::string(t), "a section header of the form [name]");
        return {};
      }
      if (const IniSection* s = file->find(name)) {
        error(name, "", "", "each section once (first at line " + std::to_string(s->line) + ")");
      } else {
        file->sections.push_back(IniSection{name, line, {}});
      }
      current = name;
      return std::string(raw);
    }
    if (raw.front() == ' ' || raw.front() == '\t') {
      error(current, "", std::string(t),
            "key = value at the start of the line (no continuation lines)");
      return {};
    }
    if (t.find_first_of("=:") == std::string_view::npos || t.find_first_of("=:") == 0) {
      error(current, "", std::string(t), "key = value");
      return {};
    }
    if (current.empty()) {
      error("", std::string(trim(t.substr(0, t.find_first_of("=:")))), "",
            "a [section] header before the first key");
      return {};
    }
    return std::string(raw);
  }
};

char* reader(char* str, int num, void* stream) {
  auto& p = *static_cast<Parse*>(stream);
  if (p.pos >= p.text->size()) return nullptr;
  const std::size_t nl = p.text->find('\n', p.pos);
  const std::size_t end = nl == std::string::npos ? p.text->size() : nl;
  const std::string_view raw(p.text->data() + p.pos, end - p.pos);
  p.pos = end + 1;
  ++p.line;
  std::string line = p.screen(raw);
  // screen() already refused anything longer than kMaxLineLength < num - 2.
  line.resize(std::min(line.size(), static_cast<std::size_t>(num - 2)));
  std::memcpy(str, line.data(), line.size());
  str[line.size()] = '\n';
  str[line.size() + 1] = '\0';
  return str;
}

int handler(void* user, const char* section, const char* name, const char* value) {
  auto& p = *static_cast<Parse*>(user);
  IniSection* s = nullptr;
  for (IniSection& candidate : p.file->sections)
    if (candidate.name == section) s = &candidate;
  if (s == nullptr) return 1;  // reported by screen()
  if (const IniEntry* prior = s->find(name)) {
    p.error(section, name, value ? value : "",
            "each key once per section (first at line " + std::to_string(prior->line) + ")");
    return 1;
  }
  s->entries.push_back(IniEntry{name, value ? value : "", p.line, {}});
  return 1;
}

}  // namespace

IniFile parse_ini(std::string path, const std::string& text) {
  IniFile file;
  file.path = std::move(path);
  Parse p{&file, &text, 0, 0, {}};
  // Debian's inih exposes its options at run time; pin the ones we rely on.
  ini_allow_multiline = false;
  ini_allow_inline_comments = true;
  ini_stop_on_first_error = false;
  const int rc = ini_parse_stream(reader, &p, handler, &p);
  if (rc > 0 && file.errors.empty())  // inih saw something screen() let through
    file.errors.push_back(ConfigError{file.path, rc, "", "", "", "a valid INI line"});
  return file;
}

IniFile read_ini(const std::string& path) {
  std::error_code ec;
  std::ifstream in(path, std::ios::binary);
  if (std::filesystem::is_directory(path, ec)) errno = EISDIR;
  if (!in || std::filesystem::is_directory(path, ec)) {
    IniFile f;
    f.path = path;
    f.errors.push_back(ConfigError{path, 0, "", "", "",
                                   std::string("a readable file (") + std::strerror(errno) + ")"});
    return f;
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  if (text.size() > kMaxFileSize) {
    IniFile f;
    f.path = path;
    f.errors.push_back(ConfigError{path, 0, "", "", "",
                                   "a file of at most " + std::to_string(kMaxFileSize) + " bytes"});
    return f;
  }
  return parse_ini(path, text);
}

ConfigError error_at(const IniFile& file, const std::string& section, std::string_view key,
                     std::string expected) {
  const IniSection* s = file.find(section);
  const IniEntry* e = s ? s->find(key) : nullptr;
  return ConfigError{source_of(file, e), e ? e->line : (s ? s->line : 0), section,
                     std::string(key),   e ? e->value : "(default)",      std::move(expected)};
}

IniFile merge_overlay(const IniFile& file, const IniFile& overlay) {
  IniFile merged = file;
  for (const IniSection& o : overlay.sections) {
    IniSection* s = nullptr;
    for (IniSection& c : merged.sections)
      if (c.name == o.name) s = &c;
    if (!s) {
      merged.sections.push_back(IniSection{o.name, 0, {}});
      s = &merged.sections.back();
    }
    for (const IniEntry& e : o.entries) {
      IniEntry entry = e;
      entry.source = overlay.path;
      auto it = std::find_if(s->entries.begin(), s->entries.end(),
                             [&](const IniEntry& x) { return x.key == e.key; });
      if (it == s->entries.end()) {
        s->entries.push_back(entry);
      } else {
        *it = entry;
      }
    }
  }
  return merged;
}

}  // namespace stiction::config
