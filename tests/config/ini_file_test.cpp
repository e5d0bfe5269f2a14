#include "config/ini_file.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace stiction::config {
namespace {

TEST(IniFile, KeepsSectionsEntriesAndLines) {
  const IniFile f = parse_ini("t.ini",
                              "; comment\n"
                              "[pi]\n"
                              "kc = 1.74   ; inline comment\n"
                              "\n"
                              "ti=1.14\n"
                              "[knocker]\r\n"
                              "hk = 0.5\r\n");
  ASSERT_TRUE(f.errors.empty()) << f.errors[0].message();
  ASSERT_EQ(f.sections.size(), 2u);
  EXPECT_EQ(f.sections[0].name, "pi");
  EXPECT_EQ(f.sections[0].line, 2);
  ASSERT_EQ(f.sections[0].entries.size(), 2u);
  EXPECT_EQ(f.sections[0].entries[0].value, "1.74");
  EXPECT_EQ(f.sections[0].entries[0].line, 3);
  EXPECT_EQ(f.sections[0].entries[1].key, "ti");
  EXPECT_EQ(f.sections[0].entries[1].line, 5);
  const IniSection* knocker = f.find("knocker");
  ASSERT_NE(knocker, nullptr);
  const IniEntry* hk = knocker->find("hk");
  ASSERT_NE(hk, nullptr);
  EXPECT_EQ(hk->line, 7);
}

TEST(IniFile, DuplicateKeyNamesBothLines) {
  const IniFile f = parse_ini("t.ini", "[pi]\nkc = 1\nti = 2\nkc = 3\n");
  ASSERT_EQ(f.errors.size(), 1u);
  EXPECT_EQ(f.errors[0].message(),
            "t.ini:4: [pi] kc = \"3\": each key once per section (first at line 2)");
}

TEST(IniFile, DuplicateSection) {
  const IniFile f = parse_ini("t.ini", "[pi]\nkc = 1\n[pi]\nti = 2\n");
  ASSERT_EQ(f.errors.size(), 1u);
  EXPECT_EQ(f.errors[0].line, 3);
  EXPECT_NE(f.errors[0].expected.find("first at line 1"), std::string::npos);
}

TEST(IniFile, LongLineIsOneErrorAndParsingGoesOn) {
  const std::string text = "[pi]\nkc = " + std::string(10000, '1') + "\nti = 2\nbad line\n";
  const IniFile f = parse_ini("t.ini", text);
  ASSERT_EQ(f.errors.size(), 2u);
  EXPECT_EQ(f.errors[0].line, 2);
  EXPECT_NE(f.errors[0].expected.find("at most 197 characters, found 10005"), std::string::npos);
  EXPECT_LT(f.errors[0].message().size(), 200u);  // the value is echoed cut short
  EXPECT_EQ(f.errors[1].line, 4);
  const IniSection* pi = f.find("pi");
  ASSERT_NE(pi, nullptr);
  const IniEntry* ti = pi->find("ti");
  ASSERT_NE(ti, nullptr);
  EXPECT_EQ(ti->line, 3);
}

TEST(IniFile, BinaryGarbage) {
  std::string junk = "[pi]\nkc = 1\n";
  for (int i = 0; i < 256; ++i) junk += static_cast<char>((i * 37) & 0xff);
  junk += "\n";
  const IniFile f = parse_ini("t.ini", junk);
  ASSERT_FALSE(f.errors.empty());
  EXPECT_EQ(f.errors[0].line, 3);
  EXPECT_NE(f.errors[0].expected.find("binary data"), std::string::npos);
  for (const ConfigError& e : f.errors)
    for (char c : e.message()) ASSERT_TRUE(c >= 0x20 && c < 0x7f) << e.message();
}

TEST(IniFile, SyntaxErrorsEachWithTheirLine) {
  const IniFile f = parse_ini("t.ini",
                              "kc = 1\n"  // before any section
                              "[pi\n"     // unclosed
                              "[ok]\n"
                              "just words\n"      // no '='
                              "  indented = 1\n"  // continuation
                              "= 5\n");           // no key
  ASSERT_EQ(f.errors.size(), 5u);
  EXPECT_EQ(f.errors[0].line, 1);
  EXPECT_EQ(f.errors[1].line, 2);
  EXPECT_EQ(f.errors[2].line, 4);
  EXPECT_EQ(f.errors[3].line, 5);
  EXPECT_EQ(f.errors[4].line, 6);
}

TEST(IniFile, MissingFileAndDirectory) {
  const IniFile f = read_ini("/nonexistent/x.ini");
  ASSERT_EQ(f.errors.size(), 1u);
  EXPECT_EQ(f.errors[0].message(),
            "/nonexistent/x.ini: a readable file (No such file or directory)");
  const IniFile d = read_ini("/tmp");
  ASSERT_EQ(d.errors.size(), 1u);
  EXPECT_NE(d.errors[0].message().find("Is a directory"), std::string::npos);
}

TEST(IniFile, EmptyFileHasNoSectionsAndNoErrors) {
  const std::string path = ::testing::TempDir() + "/empty.ini";
  std::ofstream(path).close();
  const IniFile f = read_ini(path);
  EXPECT_TRUE(f.errors.empty());
  EXPECT_TRUE(f.sections.empty());
  std::remove(path.c_str());
}

}  // namespace
}  // namespace stiction::config
