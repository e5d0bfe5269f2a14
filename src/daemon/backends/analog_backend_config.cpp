#include "daemon/backends/analog_backend_config.hpp"

#include "control/mode.hpp"
#include "hal/analog/analog_backend.hpp"

namespace stiction::daemon {
namespace {

using config::Block;
using config::Key;
using config::Reload;
using hal::analog::AnalogChannelParams;
using hal::analog::AnalogInputParams;
using hal::analog::AnalogOutputParams;
using hal::analog::ChannelKind;

/// [loop.NAME.analog]: what every channel of the loop shares.
struct AnalogCommon {
  std::string root = AnalogChannelParams{}.root;
};

/// [loop.NAME.analog_out] as configured; `failsafe_current` picks the
/// Output::state code handed to the backend.
struct OutputSpec {
  AnalogOutputParams out;
  bool failsafe_current = false;
};

/// [loop.NAME.analog_readback]
struct ReadbackSpec {
  AnalogChannelParams channel;
};

constexpr auto kR = Reload::kRestart;

/// The keys of a channel inside T (reached through `ch`); `input` adds the
/// kind and shunt keys an input has.
template <class T, class Ch>
void channel_keys(std::vector<Key<T>>& keys, Ch ch, bool input) {
  keys.push_back(config::text<T>(
      "device", kR,
      "IIO device: iio:deviceN, or the device's name (or label) attribute, e.g. ad5421",
      [ch](auto& t) -> auto& { return ch(t).device; }));
  keys.push_back(config::integer<T>(
      "channel", "", config::closed(0, 255), kR,
      input ? "channel Y of in_currentY_raw / in_voltageY_raw" : "channel Y of out_currentY_raw",
      [ch](auto& t) -> auto& { return ch(t).channel; }));
  if (input) {
    keys.push_back(config::choice<T, ChannelKind>(
        "kind", {{"current", ChannelKind::kCurrent}, {"voltage", ChannelKind::kVoltage}}, kR,
        "current: in_currentY_* in mA; voltage: in_voltageY_* in mV across shunt_ohms",
        [ch](auto& t) -> auto& { return ch(t).kind; }));
    keys.push_back(config::real<T>(
        "shunt_ohms", "ohm", config::open_closed(0, 1e6), kR,
        "shunt resistor the loop current flows through (kind = "
        "voltage); 250 ohm makes 4-20 mA 1-5 V",
        [ch](auto& t) -> auto& { return ch(t).shunt_ohms; }));
  }
  keys.push_back(config::real<T>(
      "zero_trim", "mA", config::closed(-2, 2), kR,
      input ? "the reading minus 4 mA when the loop carries 4.000 mA (calibration)"
            : "the command minus 4 mA that puts 4.000 mA on the loop (calibration)",
      [ch](auto& t) -> auto& { return ch(t).calibration.zero_trim; }));
  keys.push_back(config::real<T>(
      "span_trim", "mA", config::closed(-2, 2), kR,
      input ? "the reading minus 20 mA when the loop carries 20.000 mA (calibration)"
            : "the command minus 20 mA that puts 20.000 mA on the loop (calibration)",
      [ch](auto& t) -> auto& { return ch(t).calibration.span_trim; }));
}

Block<AnalogCommon> common_block() {
  return Block<AnalogCommon>{
      "analog",
      "The IIO sysfs tree every channel of the loop is found in.",
      {config::text<AnalogCommon>(
          "root", kR, "folder holding the iio:deviceN folders (tests: a fake tree)",
          [](auto& c) -> auto& { return c.root; })}};
}

Block<AnalogInputParams> input_block() {
  std::vector<Key<AnalogInputParams>> keys;
  channel_keys<AnalogInputParams>(
      keys, [](auto& p) -> auto& { return p.channel; }, true);
  keys.push_back(config::real<AnalogInputParams>(
      "confirm", "s", config::closed(0, 3600), kR,
      "NAMUR NE43 confirmation time: a failure current (<= 3.6 or >= 21 mA) must last this "
      "long before it is a fault (FAILSAFE); meanwhile the loop holds its OP",
      [](auto& p) -> auto& { return p.confirm_s; }));
  keys.push_back(config::choice<AnalogInputParams, AnalogInputParams::Flagged>(
      "flagged",
      {{"control", AnalogInputParams::Flagged::kControl},
       {"hold", AnalogInputParams::Flagged::kHold}},
      kR,
      "3.6-3.8 and 20.5-21 mA (saturated at 0 / 100 %, counted): control on the saturated PV, "
      "or hold the OP while the current is there",
      [](auto& p) -> auto& { return p.flagged; }));
  keys.push_back(config::integer<AnalogInputParams>(
      "bad_read_limit", "scans", config::closed(0, 100), kR,
      "consecutive unreadable or non-numeric reads that keep the last PV before they are a "
      "fault (0: a fault at once)",
      [](auto& p) -> auto& { return p.bad_read_limit; }));
  return Block<AnalogInputParams>{
      "analog_in",
      "The PV input: a 4-20 mA transmitter on an IIO current input (in_currentY_raw, "
      "_scale, _offset) or on a voltage input across a shunt (in_voltageY_*). 4 mA = 0 %, "
      "20 mA = 100 %; NAMUR NE43 bands.",
      std::move(keys)};
}

Block<OutputSpec> output_block() {
  using Readback = AnalogOutputParams::Readback;
  std::vector<Key<OutputSpec>> keys;
  channel_keys<OutputSpec>(
      keys, [](auto& s) -> auto& { return s.out.channel; }, false);
  keys.push_back(config::choice<OutputSpec, bool>(
      "failsafe", {{"op", false}, {"current", true}}, kR,
      "in FAILSAFE write the loop's fail-safe OP (op: [loop.NAME.failsafe] decides) or "
      "failsafe_current",
      [](auto& s) -> auto& { return s.failsafe_current; }));
  keys.push_back(config::real<OutputSpec>(
      "failsafe_current", "mA", config::closed(0, 24), kR,
      "loop current written in FAILSAFE with failsafe = current (NE43: <= 3.6 mA reads as "
      "a failure signal downstream)",
      [](auto& s) -> auto& { return s.out.failsafe_ma; }));
  keys.push_back(config::choice<OutputSpec, Readback>(
      "readback",
      {{"none", Readback::kNone}, {"register", Readback::kRegister}, {"input", Readback::kInput}},
      kR,
      "check the output: register re-reads out_currentY_raw after each write; input compares "
      "[loop.NAME.analog_readback] with the previous scan's command",
      [](auto& s) -> auto& { return s.out.readback; }));
  keys.push_back(config::real<OutputSpec>(
      "readback_tolerance", "mA", config::open_closed(0, 24), kR,
      "largest read-back difference accepted",
      [](auto& s) -> auto& { return s.out.readback_tolerance_ma; }));
  keys.push_back(config::boolean<OutputSpec>(
      "power_up", kR, "at start, write 0 to out_currentY_powerdown if the device has it",
      [](auto& s) -> auto& { return s.out.power_up; }));
  return Block<OutputSpec>{
      "analog_out",
      "The OP output: out_currentY_raw (with out_currentY_scale/_offset if present, mA) to the "
      "valve's I/P converter or positioner. 0 % = 4 mA, 100 % = 20 mA, clamped to 4-20 mA "
      "except for the fail-safe current.",
      std::move(keys)};
}

Block<ReadbackSpec> readback_block() {
  std::vector<Key<ReadbackSpec>> keys;
  channel_keys<ReadbackSpec>(
      keys, [](auto& s) -> auto& { return s.channel; }, true);
  return Block<ReadbackSpec>{
      "analog_readback",
      "With [loop.NAME.analog_out] readback = input: the input that measures the output "
      "loop's current (a device's own read-back channel, or a shunt in the output loop).",
      std::move(keys)};
}

const Block<AnalogCommon>& common() {
  static const Block<AnalogCommon> b = common_block();
  return b;
}
const Block<AnalogInputParams>& input() {
  static const Block<AnalogInputParams> b = input_block();
  return b;
}
const Block<OutputSpec>& output() {
  static const Block<OutputSpec> b = output_block();
  return b;
}
const Block<ReadbackSpec>& readback() {
  static const Block<ReadbackSpec> b = readback_block();
  return b;
}

/// "file:line [section]" of the section's `device` key (else its header).
std::string origin_of(const config::IniFile& file, const std::string& section) {
  const config::IniSection* s = file.find(section);
  if (s == nullptr) return file.path + " [" + section + "] (defaults)";
  const config::IniEntry* e = s->find("device");
  return file.path + ":" + std::to_string(e ? e->line : s->line) + " [" + section + "]";
}

class AnalogBackendConfig final : public BackendConfig {
 public:
  AnalogBackendConfig() {
    config::apply_defaults(common(), common_);
    config::apply_defaults(input(), in_);
    config::apply_defaults(output(), out_);
    config::apply_defaults(readback(), readback_);
  }

  std::vector<std::string_view> blocks() const override {
    return {common().name, input().name, output().name, readback().name};
  }

  void apply(std::string_view block, const config::IniFile& file, const config::IniSection& section,
             config::ConfigErrors& errors) override {
    if (block == common().name)
      config::apply_section(common(), file.path, section, common_, errors);
    else if (block == input().name)
      config::apply_section(input(), file.path, section, in_, errors);
    else if (block == output().name)
      config::apply_section(output(), file.path, section, out_, errors);
    else if (block == readback().name)
      config::apply_section(readback(), file.path, section, readback_, errors);
  }

  void check(double, const config::IniFile& file, const std::string& prefix,
             config::ConfigErrors& errors) override {
    const std::string in_s = prefix + ".analog_in", out_s = prefix + ".analog_out",
                      rb_s = prefix + ".analog_readback";
    const bool uses_readback = out_.out.readback == AnalogOutputParams::Readback::kInput;
    const config::IniSection* rb = file.find(rb_s);
    if (uses_readback && rb == nullptr) {
      const config::IniSection* o = file.find(out_s);
      const config::IniEntry* e = o ? o->find("readback") : nullptr;
      errors.push_back({file.path, e ? e->line : (o ? o->line : 0), out_s, "readback", "input",
                        "a [" + rb_s + "] section naming the read-back input"});
    }
    if (!uses_readback && rb != nullptr)
      errors.push_back({file.path, rb->line, rb_s, "", "",
                        "[" + out_s + "] readback = input for this block to be used"});
    for (const auto& [name, channel] :
         {std::pair{in_s, &in_.channel}, std::pair{rb_s, &readback_.channel}}) {
      const config::IniSection* s = file.find(name);
      const config::IniEntry* shunt = s ? s->find("shunt_ohms") : nullptr;
      if (shunt && channel->kind != ChannelKind::kVoltage)
        errors.push_back({file.path, shunt->line, name, "shunt_ohms", shunt->value,
                          "kind = voltage in this section (a current input has no shunt)"});
    }
    in_.channel.origin = origin_of(file, in_s);
    out_.out.channel.origin = origin_of(file, out_s);
    readback_.channel.origin = origin_of(file, rb_s);
  }

  void print(const std::string& prefix, std::ostream& out) const override {
    config::print_section(common(), prefix + ".analog", common_, out);
    config::print_section(input(), prefix + ".analog_in", in_, out);
    config::print_section(output(), prefix + ".analog_out", out_, out);
    config::print_section(readback(), prefix + ".analog_readback", readback_, out);
  }

  std::unique_ptr<hal::Backend> create(double period) const override {
    hal::analog::AnalogBackendParams p;
    p.input = in_;
    p.output = out_.out;
    p.output.readback_channel = readback_.channel;
    p.output.failsafe_state =
        out_.failsafe_current ? static_cast<int>(control::LoopState::kFailsafe) : -1;
    p.input.channel.root = p.output.channel.root = p.output.readback_channel.root = common_.root;
    p.ts = period;
    return std::make_unique<hal::analog::AnalogBackend>(std::move(p));
  }

  std::unique_ptr<BackendConfig> clone() const override {
    return std::make_unique<AnalogBackendConfig>(*this);
  }

 private:
  AnalogCommon common_;
  AnalogInputParams in_;
  OutputSpec out_;
  ReadbackSpec readback_;
};

}  // namespace

BackendKind analog_backend_kind() {
  return BackendKind{
      "analog",
      "A 4-20 mA loop through the Linux IIO sysfs ABI: the PV from a current input (or a "
      "voltage input across a shunt) with NAMUR NE43 fault detection, the OP to a current "
      "output, with zero/span trims and optional read-back.",
      [] { return std::make_unique<AnalogBackendConfig>(); },
      [](std::ostream& out, const std::string& prefix) {
        config::document_block(common(), prefix + ".analog", out);
        config::document_block(input(), prefix + ".analog_in", out);
        config::document_block(output(), prefix + ".analog_out", out);
        config::document_block(readback(), prefix + ".analog_readback", out);
      }};
}

}  // namespace stiction::daemon
