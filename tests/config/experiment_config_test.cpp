#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "config/experiment.hpp"

namespace stiction::runner {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::vector<std::string> errors_of(const std::string& path, std::vector<config::Override> o = {}) {
  try {
    (void)config::load_experiment(path, o);
  } catch (const config::ConfigException& e) {
    std::vector<std::string> out;
    for (const auto& err : e.errors()) out.push_back(err.message());
    return out;
  }
  return {};
}

TEST(ExperimentLoader, ShippedExperimentsLoad) {
  for (const char* name : {"signature", "knocker", "cr", "schedule-knocker", "schedule-cr",
                           "table3", "setpoint", "pilot"}) {
    const std::string path =
        std::string(STICTION_SOURCE_DIR) + "/config/experiments/" + name + ".ini";
    EXPECT_EQ(errors_of(path), std::vector<std::string>{}) << name;
  }
}

TEST(ExperimentLoader, SchedulesAndWindowsParse) {
  const config::Experiment e = config::load_experiment(std::string(STICTION_SOURCE_DIR) +
                                                       "/config/experiments/schedule-knocker.ini");
  ASSERT_EQ(e.spec.modes.size(), 4u);
  EXPECT_EQ(e.spec.modes[1].t, 150.0);
  EXPECT_EQ(e.spec.modes[3].mode, control::Mode::kProposedKnocker);
  ASSERT_EQ(e.spec.windows.size(), 3u);
  EXPECT_EQ(e.spec.windows[2].name, "proposed_knocker");
  EXPECT_EQ(e.spec.windows[2].start, 300.0);
  EXPECT_EQ(e.loop.ts, 0.05);
  EXPECT_EQ(e.loop.knocker.a, 7.2);
  EXPECT_NEAR(e.plant.valve.fs(), 533.8, 0.1);
}

TEST(ExperimentLoader, EveryErrorNamesFileLineKeyValueAndExpectation) {
  const std::string p = write("bad.ini",
                              "[experiment]\n"
                              "name = x\n"
                              "modes = 0:pi, 100:turbo\n"
                              "windows = a:10:5\n"
                              "[pid]\n"
                              "kc = 1\n"
                              "[pi]\n"
                              "kc = fast\n"
                              "speed = 3\n");
  const auto errs = errors_of(p);
  ASSERT_EQ(errs.size(), 5u);
  EXPECT_NE(errs[0].find("bad.ini:3: [experiment] modes = \"0:pi, 100:turbo\": modes among manual"),
            std::string::npos)
      << errs[0];
  EXPECT_NE(errs[1].find("bad.ini:4: [experiment] windows = \"a:10:5\": name:start:end"),
            std::string::npos)
      << errs[1];
  EXPECT_NE(errs[2].find("bad.ini:5: [pid]: a section among [experiment]"), std::string::npos)
      << errs[2];
  EXPECT_EQ(errs[3], p + ":8: [pi] kc = \"fast\": a number in (0, 1000] %/%");
  EXPECT_NE(errs[4].find("bad.ini:9: [pi] speed = \"3\": a key of [pi]: kc, ti"),
            std::string::npos);
}

TEST(ExperimentLoader, CrossChecksPointAtTheKey) {
  const std::string p = write("cross.ini",
                              "[experiment]\nname = x\nts = 0.1\nduration = 100\n"
                              "windows = w:0:200\n"
                              "[knocker]\nhk = 0.55\n");
  const auto errs = errors_of(p);
  ASSERT_EQ(errs.size(), 2u);
  EXPECT_EQ(errs[0],
            p + ":7: [knocker] hk = \"0.55\": hk must be a whole multiple of the scan period");
  EXPECT_NE(errs[1].find("cross.ini:5: [experiment] windows"), std::string::npos);
}

TEST(ExperimentLoader, MissingEmptyAndRequired) {
  EXPECT_EQ(errors_of("/nonexistent.ini").at(0),
            "/nonexistent.ini: a readable file (No such file or directory)");
  EXPECT_EQ(errors_of(write("empty.ini", "")).at(0),
            write("empty.ini", "") + ":1: an [experiment] section (the file is empty)");
  const auto errs = errors_of(write("noname.ini", "[experiment]\nts = 0.05\n"));
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_NE(errs[0].find(":1: [experiment] name = \"\": this required key"), std::string::npos);
}

TEST(ExperimentLoader, ANameMustNameAFileInTheOutputFolder) {
  // Found by fuzzing: `name = ; comment` left an empty name.
  for (const char* name : {"", "../up", "a/b"}) {
    const std::string p =
        write("badname.ini", std::string("[experiment]\nname = ") + name +
                                 " ; comment\nts = 0.1\nduration = 10\nwindows = w:0:10\n");
    const auto errs = errors_of(p);
    ASSERT_EQ(errs.size(), 1u) << name;
    EXPECT_EQ(errs[0], p + ":2: [experiment] name = \"" + name +
                           "\": a name of at least one character and no '/' (it names the "
                           "output files, DIR/<name>.csv)");
  }
}

TEST(ExperimentLoader, OverridesApplyAndAreChecked) {
  const std::string path =
      std::string(STICTION_SOURCE_DIR) + "/config/experiments/schedule-knocker.ini";
  const config::Experiment e = config::load_experiment(
      path, {config::parse_override("valve.j=5"), config::parse_override("noise.seed = 7")});
  EXPECT_EQ(e.plant.valve.j, 5.0);
  EXPECT_EQ(e.plant.noise.seed, 7u);
  const auto errs = errors_of(path, {config::parse_override("valve.j=-1")});
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0], "--set:1: [valve] j = \"-1\": a number in [0, 100] %");
  EXPECT_THROW((void)config::parse_override("valve=3"), std::invalid_argument);
}

TEST(ExperimentLoader, VariantsNeedAStarAndViceVersa) {
  const auto errs = errors_of(write("var.ini", "[experiment]\nname = v\nmodes = 0:pi, 50:*\n"));
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_NE(errs[0].find("variants exactly when modes uses *"), std::string::npos);
}

}  // namespace
}  // namespace stiction::runner
