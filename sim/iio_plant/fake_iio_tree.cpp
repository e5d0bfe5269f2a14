#include "sim/iio_plant/fake_iio_tree.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace stiction::sim {

namespace analog = hal::analog;

namespace {

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::trunc);
  f << text << "\n";
  f.close();
  if (!f) throw std::runtime_error("cannot write " + path);
}

std::string record(long long raw) {
  std::string digits = std::to_string(raw);
  if (digits.size() < static_cast<std::size_t>(kFakeRecordWidth))
    digits.insert(0, static_cast<std::size_t>(kFakeRecordWidth) - digits.size(), ' ');
  return digits;
}

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

FakeIioTree fake_iio_tree_paths(const FakeIioTreeParams& p) {
  FakeIioTree t;
  t.params = p;
  t.device_dir = p.root + "/iio:device" + std::to_string(p.device_index);
  t.input_raw =
      t.device_dir + "/" +
      analog::channel_attribute(analog::Direction::kIn, p.input_kind, p.input_channel, "raw");
  t.output_raw = t.device_dir + "/" +
                 analog::channel_attribute(analog::Direction::kOut, analog::ChannelKind::kCurrent,
                                           p.output_channel, "raw");
  return t;
}

long long input_raw_for(const FakeIioTreeParams& p, double ma) noexcept {
  const double value =
      p.input_kind == analog::ChannelKind::kVoltage ? analog::shunt_ma_to_mv(ma, p.shunt_ohms) : ma;
  return std::llround(analog::value_to_raw(p.input_scaling, value));
}

long long output_raw_for(const FakeIioTreeParams& p, double ma) noexcept {
  return std::llround(analog::value_to_raw(p.output_scaling, ma));
}

double output_ma_for(const FakeIioTreeParams& p, double raw) noexcept {
  return analog::raw_to_value(p.output_scaling, raw);
}

FakeIioTree create_fake_iio_tree(const FakeIioTreeParams& p, double input_ma, double output_ma) {
  const FakeIioTree t = fake_iio_tree_paths(p);
  std::error_code ec;
  std::filesystem::create_directories(t.device_dir, ec);
  if (ec) throw std::runtime_error("cannot create " + t.device_dir + ": " + ec.message());
  write_text(t.device_dir + "/name", p.name);
  const auto attr = [&](analog::Direction d, analog::ChannelKind k, int ch, const char* suffix) {
    return t.device_dir + "/" +
           (p.shared_scale ? analog::shared_attribute(d, k, suffix)
                           : analog::channel_attribute(d, k, ch, suffix));
  };
  using analog::Direction;
  write_text(attr(Direction::kIn, p.input_kind, p.input_channel, "scale"),
             number(p.input_scaling.scale));
  write_text(attr(Direction::kIn, p.input_kind, p.input_channel, "offset"),
             number(p.input_scaling.offset));
  write_text(attr(Direction::kOut, analog::ChannelKind::kCurrent, p.output_channel, "scale"),
             number(p.output_scaling.scale));
  write_text(attr(Direction::kOut, analog::ChannelKind::kCurrent, p.output_channel, "offset"),
             number(p.output_scaling.offset));
  write_text(t.input_raw, record(input_raw_for(p, input_ma)));
  write_text(t.output_raw, record(output_raw_for(p, output_ma)));
  return t;
}

}  // namespace stiction::sim
