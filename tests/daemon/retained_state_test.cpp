// Retained state: the file format (header, CRC-32, JSON payload), atomic
// replacement, the start-up verdict, the writer, and a LoopRuntime restored
// from what another one published.
#include "daemon/retained_state.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>

#include "daemon/backend_factory.hpp"
#include "daemon/retain_writer.hpp"
#include "daemon/warm_start.hpp"
#include "support/subprocess.hpp"

namespace stiction::daemon {
namespace {

using config::DaemonConfig;

DaemonConfig config(const std::string& text) {
  const std::string dir = test::temp_dir("ret");
  test::write_file(dir + "/d.ini", text);
  return config::load_daemon_config(dir + "/d.ini");
}

const char* kPi = "[daemon]\nperiod = 0.1\n[loop.a]\nmode = pi\nsp = 50\n";

std::unique_ptr<LoopRuntime> runtime(const DaemonConfig& c, std::size_t i = 0) {
  auto r =
      std::make_unique<LoopRuntime>(c.loops[i], make_backend(c.loops[i].backend, c.daemon.period));
  std::string error;
  EXPECT_TRUE(r->open(error)) << error;
  return r;
}

LoopStatus status(const LoopRuntime& r) {
  LoopStatus s;
  EXPECT_TRUE(r.status().read_into(s));
  return s;
}

RetainedLoopState sample() {
  RetainedLoopState s;
  s.loop = "fv101";
  s.saved_unix_ns = 1'700'000'000'123'456'789;
  s.scan = 4321;
  s.fingerprint = {"socketcan", "vcan0 0x201", 0.1, 0, 100};
  s.sp = 52.25;
  s.state = control::LoopState::kHold;
  s.core.mode = control::Mode::kProposedKnocker;
  s.core.op = 43.217654321;
  s.core.integrator = 43.1;
  s.core.e = -0.0625;
  s.core.manual_op = 12.5;
  s.core.f_measured = 0.3125;
  s.core.total = {432.1, 1.25, 2.5, 17, 123.4, 456.7, 89, 100.5, 2.5};
  return s;
}

TEST(RetainedFile, RoundTripsEveryFieldExactly) {
  const RetainedLoopState s = sample();
  const std::string file = encode(s);
  EXPECT_EQ(file.rfind("stictiond-retained 1 ", 0), 0u) << file;
  std::string why;
  const auto d = decode(file, why);
  ASSERT_TRUE(d) << why;
  EXPECT_EQ(d->loop, s.loop);
  EXPECT_EQ(d->saved_unix_ns, s.saved_unix_ns);
  EXPECT_EQ(d->scan, s.scan);
  EXPECT_EQ(d->fingerprint, s.fingerprint);
  EXPECT_EQ(d->sp, s.sp);
  EXPECT_EQ(d->state, s.state);
  EXPECT_EQ(d->core.mode, s.core.mode);
  EXPECT_EQ(d->core.op, s.core.op);
  EXPECT_EQ(d->core.integrator, s.core.integrator);
  EXPECT_EQ(d->core.e, s.core.e);
  EXPECT_EQ(d->core.manual_op, s.core.manual_op);
  EXPECT_EQ(d->core.f_measured, s.core.f_measured);
  EXPECT_EQ(d->core.total.duration, s.core.total.duration);
  EXPECT_EQ(d->core.total.vr, 17);
  EXPECT_EQ(d->core.total.pulses, 89);
  EXPECT_EQ(d->core.total.hold_time, 100.5);
  EXPECT_EQ(d->core.total.op_travel, 456.7);
}

TEST(RetainedFile, EveryTruncationAndEveryFlippedByteIsRefused) {
  const std::string file = encode(sample());
  const std::size_t header = file.find('\n') + 1;
  for (std::size_t n = 0; n < file.size(); ++n) {
    std::string why;
    ASSERT_FALSE(decode(file.substr(0, n), why)) << "cut at " << n;
    if (n == 0) {
      EXPECT_EQ(why, "empty file");
    } else if (n > header) {
      EXPECT_EQ(why, "truncated: " + std::to_string(n - header) + " of " +
                         std::to_string(file.size() - header) + " payload bytes");
    } else {
      EXPECT_FALSE(why.empty()) << "cut at " << n;
    }
  }
  int crc_refusals = 0;
  for (std::size_t i = 0; i < file.size(); ++i) {
    std::string bad = file;
    bad[i] = static_cast<char>(bad[i] ^ 0x20);
    std::string why;
    EXPECT_FALSE(decode(bad, why)) << "byte " << i << " flipped";
    EXPECT_FALSE(why.empty());
    crc_refusals += why.find("CRC-32 mismatch") != std::string::npos;
  }
  // Every byte of the payload is covered by the CRC.
  EXPECT_GE(crc_refusals, static_cast<int>(file.size() - header));
  std::string why;
  EXPECT_FALSE(decode(file + "x", why));
  EXPECT_EQ(why, "1 bytes after the " + std::to_string(file.size() - header) + "-byte payload");
}

TEST(RetainedFile, HeaderProblemsSayWhat) {
  std::string why;
  EXPECT_FALSE(decode("[daemon]\nperiod = 0.1\n", why));
  EXPECT_EQ(why, "not a stictiond retained-state file");
  std::string v2 = encode(sample());
  v2[19] = '2';
  EXPECT_FALSE(decode(v2, why));
  EXPECT_EQ(why, "format version 2; this stictiond reads version 1");
  EXPECT_FALSE(decode("stictiond-retained 1 12\n{}", why));
  EXPECT_EQ(why, "damaged header");
  // A valid CRC over a payload missing a field: named.
  const std::string body = "{\"loop\": \"a\"}\n";
  char header[80];
  std::snprintf(header, sizeof header, "stictiond-retained 1 %zu ", body.size());
  // Find the CRC by letting decode report it.
  (void)decode(std::string(header) + "00000000\n" + body, why);
  const std::string crc = why.substr(why.find("payload ") + 8, 8);
  EXPECT_FALSE(decode(std::string(header) + crc + "\n" + body, why));
  EXPECT_EQ(why, "field \"saved_unix_ns\" missing");
}

TEST(RetainedFile, AtomicWriteReplacesAndLeavesNoTemporary) {
  const std::string dir = test::temp_dir("atomic");
  const std::string path = dir + "/a.state";
  ASSERT_EQ(write_atomically(path, "one"), "");
  ASSERT_EQ(write_atomically(path, "two, longer"), "");
  EXPECT_EQ(test::read_file(path), "two, longer");
  EXPECT_FALSE(std::filesystem::exists(dir + "/.a.state.tmp"));
  EXPECT_EQ((std::filesystem::status(path).permissions() & std::filesystem::perms::all),
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  EXPECT_EQ(write_atomically(dir + "/missing/a.state", "x"),
            "open " + dir + "/missing/.a.state.tmp: No such file or directory");
}

TEST(WarmStartVerdict, WarmOnlyForAFreshFileOfTheSameConfiguration) {
  const std::string dir = test::temp_dir("judge");
  RetainedLoopState s = sample();
  const std::string path = retained_path(dir, "fv101");
  const std::int64_t t = s.saved_unix_ns;
  WarmStart w = judge_retained(dir, "fv101", s.fingerprint, 600, t);
  EXPECT_FALSE(w.state);
  EXPECT_FALSE(w.problem);
  EXPECT_EQ(w.message, "cold: no retained state (open " + path + ": No such file or directory)");

  ASSERT_EQ(write_atomically(path, encode(s)), "");
  w = judge_retained(dir, "fv101", s.fingerprint, 600, t + 3'250'000'000);
  ASSERT_TRUE(w.state) << w.message;
  EXPECT_EQ(w.message, "warm from " + path + " age 3.2 s");
  EXPECT_EQ(w.state->core.op, s.core.op);

  w = judge_retained(dir, "fv101", s.fingerprint, 600, t + 601'000'000'000);
  EXPECT_FALSE(w.state);
  EXPECT_EQ(w.message,
            "cold: " + path + " is 601.0 s old, more than [daemon] retain_max_age = 600 s");
  w = judge_retained(dir, "fv101", s.fingerprint, 600, t - 60'000'000'000);
  EXPECT_EQ(w.message, "cold: " + path + " was saved 60.0 s in the future (the clock went back?)");

  LoopFingerprint other = s.fingerprint;
  other.out_max = 90;
  w = judge_retained(dir, "fv101", other, 600, t);
  EXPECT_FALSE(w.state);
  EXPECT_EQ(w.message,
            "cold: " + path + " is of another configuration: [loop.fv101.pi] out_max 100 -> 90");
  other = s.fingerprint;
  other.period = 0.05;
  EXPECT_EQ(judge_retained(dir, "fv101", other, 600, t).message,
            "cold: " + path + " is of another configuration: [daemon] period 0.1 -> 0.05");
  other = s.fingerprint;
  other.output = "vcan0 0x205";
  EXPECT_EQ(judge_retained(dir, "fv101", other, 600, t).message,
            "cold: " + path +
                " is of another configuration: [loop.fv101] backend's OP output \"vcan0 0x201\" "
                "-> \"vcan0 0x205\"");

  // Another loop's file under this name; a damaged file.
  std::filesystem::copy_file(path, retained_path(dir, "fv102"));
  w = judge_retained(dir, "fv102", s.fingerprint, 600, t);
  EXPECT_TRUE(w.problem);
  EXPECT_EQ(w.message, "cold: " + retained_path(dir, "fv102") + " refused: it holds loop fv101");
  std::string text = test::read_file(path);
  text.resize(text.size() - 10);
  test::write_file(path, text);
  w = judge_retained(dir, "fv101", s.fingerprint, 600, t);
  EXPECT_FALSE(w.state);
  EXPECT_TRUE(w.problem);
  EXPECT_NE(w.message.find("cold: " + path + " refused: truncated: "), std::string::npos)
      << w.message;
}

TEST(WarmStartVerdict, FingerprintHoldsBackendOutputPeriodAndLimits) {
  const DaemonConfig c = config(
      "[daemon]\nperiod = 0.05\n[loop.a]\n[loop.a.pi]\nout_min = 5\nout_max = 95\n"
      "[loop.a.failsafe]\nop = 50\n"
      "[loop.b]\nbackend = socketcan\n[loop.b.can]\ninterface = vcan3\n"
      "[loop.b.can_pv]\nid = 0x181\ndlc = 2\n[loop.b.can_op]\nid = 0x201\ndlc = 2\n");
  const LoopFingerprint a = fingerprint_of(c.loops[0], c.daemon.period);
  EXPECT_EQ(a, (LoopFingerprint{"sim", "", 0.05, 5, 95}));
  const LoopFingerprint b = fingerprint_of(c.loops[1], c.daemon.period);
  EXPECT_EQ(b, (LoopFingerprint{"socketcan", "vcan3 0x201", 0.05, 0, 100}));
}

// Scans a LoopRuntime on the sim backend; a second one restored from the first
// one's published status continues from its OP with one PI step.
TEST(RetainedLoopRuntime, RestoredRuntimeContinuesFromThePublishedOp) {
  const DaemonConfig c = config(kPi);
  auto before = runtime(c);
  rt::LogQueue log;
  std::int64_t t = 1;
  for (int k = 0; k < 300; ++k) before->scan(t += 100'000'000, log);
  const LoopStatus s = status(*before);
  const LoopFingerprint fp = fingerprint_of(c.loops[0], c.daemon.period);
  std::string why;
  const auto file = decode(encode(retained_from("a", fp, s, unix_now_ns())), why);
  ASSERT_TRUE(file) << why;
  EXPECT_EQ(file->core.op, s.op);
  EXPECT_EQ(file->core.integrator, before->loop().retained().integrator);

  auto after = runtime(c);  // a new plant: its PV starts where the config puts it
  ASSERT_TRUE(after->restore(file->core, file->sp));
  EXPECT_EQ(status(*after).op, s.op);  // published before the first scan
  after->scan(t += 100'000'000, log);
  const LoopStatus first = status(*after);
  const control::PiParams& pi = c.loops[0].params.pi;
  const double step = pi.kc * (first.e - s.e_pi) + pi.kc * 0.1 / pi.ti * first.e;
  EXPECT_NEAR(first.op, clamp(s.op + step, pi.out_min, pi.out_max), 1e-9);
  // Refused: a set point out of range, a non-finite OP.
  auto third = runtime(c);
  EXPECT_FALSE(third->restore(file->core, 1e9));
  control::RetainedLoop bad = file->core;
  bad.op = kNaN;
  EXPECT_FALSE(third->restore(bad, 50));
}

TEST(RetainWriter, SavesEveryLoopAndReportsAFailureOnce) {
  const DaemonConfig c = config(std::string(kPi) + "[loop.b]\nmode = manual\nmanual_op = 33\n");
  std::vector<std::unique_ptr<LoopRuntime>> loops;
  loops.push_back(runtime(c, 0));
  loops.push_back(runtime(c, 1));
  rt::LogQueue q;
  std::int64_t t = 1;
  for (int k = 0; k < 20; ++k)
    for (auto& l : loops) l->scan(t += 100'000'000, q);
  const std::string dir = test::temp_dir("writer");
  const std::string log_path = dir + "/log.txt";
  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  ASSERT_GE(fd, 0);
  rt::LogWriter log({.fd = fd, .style = rt::LogStyle::kPlain});
  const std::string state = dir + "/state";
  std::filesystem::create_directory(state);
  {
    RetainWriter w(state, 10, loops,
                   {fingerprint_of(c.loops[0], 0.1), fingerprint_of(c.loops[1], 0.1)}, log);
    w.save_all();
    EXPECT_EQ(w.stats().writes, 2);
    std::string why;
    const auto b = decode(test::read_file(state + "/b.state"), why);
    ASSERT_TRUE(b) << why;
    EXPECT_EQ(b->core.mode, control::Mode::kManual);
    EXPECT_EQ(b->core.op, 33.0);
    EXPECT_EQ(b->scan, 20);
    // The directory goes away: one error line for three failing passes.
    std::filesystem::remove_all(state);
    w.save_all();
    w.save_all();
    w.save_all();
    EXPECT_EQ(w.stats().failures, 6);
    std::filesystem::create_directory(state);
    w.save_all();
    EXPECT_EQ(w.stats().writes, 4);
  }
  ::close(fd);
  const std::string text = test::read_file(log_path);
  EXPECT_EQ(text, "ERROR: retained state: cannot save 2 of 2 loop(s) in " + state +
                      " (loop a: open " + state +
                      "/.a.state.tmp: No such file or directory); the loops run on, a restart "
                      "will be cold (reported once)\n"
                      "INFO: retained state: saving to " +
                      state + " works again\n");
}

TEST(RetainWriter, TheThreadSavesAtItsInterval) {
  const DaemonConfig c = config(kPi);
  std::vector<std::unique_ptr<LoopRuntime>> loops;
  loops.push_back(runtime(c));
  const std::string dir = test::temp_dir("thread");
  rt::LogWriter log({.fd = 2, .style = rt::LogStyle::kPlain});
  RetainWriter w(dir, 0.05, loops, {fingerprint_of(c.loops[0], 0.1)}, log);
  w.start();
  for (int i = 0; i < 400 && w.stats().writes < 3; ++i) ::usleep(10'000);
  w.stop();
  EXPECT_GE(w.stats().writes, 3);
  const std::int64_t n = w.stats().writes;
  ::usleep(200'000);
  EXPECT_EQ(w.stats().writes, n) << "writes after stop()";
  EXPECT_TRUE(std::filesystem::exists(dir + "/a.state"));
}

TEST(WarmStartLog, OneLinePerLoopSaysWarmOrColdAndWhy) {
  const DaemonConfig c = config(std::string(kPi) + "[loop.b]\n[loop.c]\n");
  const std::string dir = test::temp_dir("warm");
  config::DaemonSettings settings = c.daemon;
  settings.state_dir = dir;
  std::vector<std::unique_ptr<LoopRuntime>> loops;
  for (std::size_t i = 0; i < 3; ++i) loops.push_back(runtime(c, i));
  // a: a good file; b: a corrupt one; c: none.
  RetainedLoopState s = sample();
  s.loop = "a";
  s.fingerprint = fingerprint_of(c.loops[0], 0.1);
  s.saved_unix_ns = unix_now_ns() - 2'000'000'000;
  s.core.mode = control::Mode::kPi;
  s.core.op = 41.5;
  s.sp = 48;
  ASSERT_EQ(write_atomically(retained_path(dir, "a"), encode(s)), "");
  std::string corrupt = encode(s);
  corrupt[corrupt.size() / 2] ^= 1;
  test::write_file(retained_path(dir, "b"), corrupt);
  const std::string log_path = dir + "/log.txt";
  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  rt::LogWriter log({.fd = fd, .style = rt::LogStyle::kPlain});
  const auto fps = warm_start(loops, c.loops, settings, log);
  ::close(fd);
  EXPECT_EQ(fps.size(), 3u);
  EXPECT_EQ(status(*loops[0]).op, 41.5);
  EXPECT_EQ(status(*loops[0]).sp, 48.0);
  EXPECT_EQ(status(*loops[1]).op, 0.0);  // cold: out_min
  const std::string text = test::read_file(log_path);
  // Saved 2 s before warm_start() ran; the age is wall time, so a loaded
  // machine adds what the test took meanwhile (2.1 s was seen under ASan).
  const std::string warm = "INFO: loop a: warm from " + retained_path(dir, "a") + " age 2.";
  const std::size_t at = text.find(warm);
  ASSERT_NE(at, std::string::npos) << text;
  const std::string tail = " s (mode pi, OP 41.50 %, SP 48.00 %)\n";
  EXPECT_EQ(text.substr(at + warm.size() + 1, tail.size()), tail) << text;
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(text[at + warm.size()]))) << text;
  EXPECT_NE(
      text.find("WARNING: loop b: cold: " + retained_path(dir, "b") + " refused: CRC-32 mismatch"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("INFO: loop c: cold: no retained state (open " + retained_path(dir, "c") +
                      ": No such file or directory)\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
}

}  // namespace
}  // namespace stiction::daemon
