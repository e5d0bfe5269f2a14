#include "ctl/protocol.hpp"
#include "common/numeric.hpp"

#include <gtest/gtest.h>
#include <limits>

namespace stiction::ctl {
namespace {

using nlohmann::json;

std::string error_of(const json& j) {
  const auto e = validate_request(j);
  return e ? *e : "";
}

TEST(Protocol, CommandNamesRoundTrip) {
  for (Command c : kAllCommands) EXPECT_EQ(parse_command(to_string(c)), c);
  EXPECT_FALSE(parse_command("Status"));
  EXPECT_EQ(command_list(), "status, sp, mode, manual_op, reset_indexes, reload, commission");
}

TEST(Protocol, WellFormedRequestsGiveTypedFields) {
  const RequestCheck sp = check_request({{"cmd", "sp"}, {"loop", "fv101"}, {"value", 55}});
  ASSERT_TRUE(sp) << sp.error;
  EXPECT_EQ(sp.request->cmd, Command::kSp);
  EXPECT_EQ(sp.request->loop, "fv101");
  EXPECT_EQ(sp.request->value, 55.0);
  EXPECT_TRUE(sp.request->id.is_null());

  const RequestCheck mode =
      check_request({{"cmd", "mode"}, {"loop", "fv101"}, {"mode", "pi+cr"}, {"id", "x"}});
  ASSERT_TRUE(mode) << mode.error;
  EXPECT_EQ(mode.request->mode, control::Mode::kPiCr);
  EXPECT_EQ(mode.request->id, "x");

  EXPECT_TRUE(check_request({{"cmd", "status"}}));
  EXPECT_TRUE(check_request({{"cmd", "manual_op"}, {"loop", "a"}, {"value", -0.5}}));
  EXPECT_TRUE(check_request({{"cmd", "reset_indexes"}, {"loop", "a"}}));
  const RequestCheck reload = check_request({{"cmd", "reload"}});
  ASSERT_TRUE(reload) << reload.error;
  EXPECT_EQ(reload.request->cmd, Command::kReload);
  EXPECT_EQ(error_of({{"cmd", "reload"}, {"loop", "a"}}),
            "\"loop\": unknown field for cmd \"reload\"; expected only \"cmd\", \"id\"");
  EXPECT_TRUE(check_request({{"cmd", "commission"}, {"loop", "a"}}));
  EXPECT_FALSE(check_request({{"cmd", "commission"}}));  // needs a loop
  for (control::Mode m : control::kAllModes)
    EXPECT_TRUE(check_request({{"cmd", "mode"}, {"loop", "a"}, {"mode", control::to_string(m)}}));
}

TEST(Protocol, ErrorsNameTheFieldAndWhatWasExpected) {
  EXPECT_EQ(error_of(json::array()),
            "a request must be a JSON object such as {\"cmd\":\"status\"}, found an array");
  EXPECT_EQ(error_of(json::object()),
            "\"cmd\": missing; expected one of status, sp, mode, manual_op, reset_indexes, "
            "reload, commission");
  EXPECT_EQ(error_of({{"cmd", 3}}),
            "\"cmd\": expected a string (one of status, sp, mode, manual_op, reset_indexes, "
            "reload, commission), found the number 3");
  EXPECT_EQ(error_of({{"cmd", "stop"}}),
            "\"cmd\": unknown command \"stop\"; expected one of status, sp, mode, manual_op, "
            "reset_indexes, reload, commission");
  EXPECT_EQ(error_of({{"cmd", "sp"}, {"value", 1}}),
            "\"loop\": missing; cmd \"sp\" needs a loop name");
  EXPECT_EQ(error_of({{"cmd", "sp"}, {"loop", 101}, {"value", 1}}),
            "\"loop\": expected a loop name (a string), found the number 101");
  EXPECT_EQ(error_of({{"cmd", "sp"}, {"loop", ""}, {"value", 1}}),
            "\"loop\": expected a loop name, found \"\"");
  // One limit for loop names: the configuration's (common/limits.hpp).
  EXPECT_EQ(
      error_of({{"cmd", "sp"}, {"loop", std::string(kMaxLoopNameLength + 1, 'a')}, {"value", 1}}),
      "\"loop\": expected a loop name of at most 32 bytes, found 33 bytes");
  EXPECT_TRUE(
      check_request({{"cmd", "sp"}, {"loop", std::string(kMaxLoopNameLength, 'a')}, {"value", 1}}));
  EXPECT_EQ(error_of({{"cmd", "sp"}, {"loop", "a"}}),
            "\"value\": missing; cmd \"sp\" needs a finite number (the set point, %)");
  EXPECT_EQ(error_of({{"cmd", "manual_op"}, {"loop", "a"}, {"value", "high"}}),
            "\"value\": expected a finite number (the controller output, %), found the string "
            "\"high\"");
  EXPECT_EQ(error_of({{"cmd", "sp"}, {"loop", "a"}, {"value", true}}),
            "\"value\": expected a finite number (the set point, %), found true");
  EXPECT_EQ(error_of({{"cmd", "mode"}, {"loop", "a"}}),
            "\"mode\": missing; cmd \"mode\" needs one of manual, pi, pi+knocker, pi+cr, "
            "proposed+knocker, proposed+cr, banded+knocker, banded+cr, auto");
  EXPECT_EQ(error_of({{"cmd", "mode"}, {"loop", "a"}, {"mode", "Manual"}}),
            "\"mode\": unknown mode \"Manual\"; expected one of manual, pi, pi+knocker, pi+cr, "
            "proposed+knocker, proposed+cr, banded+knocker, banded+cr, auto");
  EXPECT_EQ(error_of({{"cmd", "mode"}, {"loop", "a"}, {"mode", json::array()}}),
            "\"mode\": expected one of manual, pi, pi+knocker, pi+cr, proposed+knocker, "
            "proposed+cr, banded+knocker, banded+cr, auto, found an array");
  EXPECT_EQ(error_of({{"cmd", "status"}, {"loop", "a"}}),
            "\"loop\": unknown field for cmd \"status\"; expected only \"cmd\", \"id\"");
  EXPECT_EQ(error_of({{"cmd", "sp"}, {"loop", "a"}, {"value", 1}, {"mode", "pi"}}),
            "\"mode\": unknown field for cmd \"sp\"; expected only \"cmd\", \"loop\", "
            "\"value\", \"id\"");
}

TEST(Protocol, NonFiniteValuesAreRefused) {
  // JSON itself has no NaN or infinity; a json value built in C++ can.
  EXPECT_EQ(error_of({{"cmd", "sp"}, {"loop", "a"}, {"value", kNaN}}),
            "\"value\": expected a finite number (the set point, %), found null");
  EXPECT_TRUE(validate_request(
      {{"cmd", "sp"}, {"loop", "a"}, {"value", std::numeric_limits<double>::infinity()}}));
  EXPECT_FALSE(validate_request({{"cmd", "sp"}, {"loop", "a"}, {"value", 1e300}}));
}

TEST(Protocol, LongTextsAreShortenedInErrors) {
  const std::string e = error_of({{"cmd", std::string(500, 'z')}});
  EXPECT_LT(e.size(), 200u);
  EXPECT_NE(e.find("zzz...\""), std::string::npos);
}

TEST(Protocol, ToJsonIsTheInverseOfCheck) {
  for (const json& j :
       {json{{"cmd", "status"}}, json{{"cmd", "sp"}, {"loop", "fv101"}, {"value", 55.5}},
        json{{"cmd", "mode"}, {"loop", "fv101"}, {"mode", "proposed+cr"}},
        json{{"cmd", "manual_op"}, {"loop", "b"}, {"value", 3}, {"id", 9}},
        json{{"cmd", "reset_indexes"}, {"loop", "b"}}, json{{"cmd", "reload"}, {"id", "r"}}}) {
    const RequestCheck c = check_request(j);
    ASSERT_TRUE(c) << c.error;
    EXPECT_EQ(to_json(*c.request), j);
  }
}

TEST(Protocol, Responses) {
  EXPECT_EQ(error_response("no"), json({{"ok", false}, {"error", "no"}}));
  EXPECT_EQ(ok_response(), json({{"ok", true}}));
  EXPECT_EQ(ok_response({{"sp", 5}}), json({{"ok", true}, {"sp", 5}}));
  EXPECT_EQ(to_line({{"ok", true}}), "{\"ok\":true}\n");
  // Invalid UTF-8 from a handler is replaced, not thrown.
  EXPECT_NO_THROW((void)to_line({{"error", std::string("\xff\xfe")}}));
  EXPECT_EQ(to_line({{"x", kNaN}}), "{\"x\":null}\n");
}

}  // namespace
}  // namespace stiction::ctl
