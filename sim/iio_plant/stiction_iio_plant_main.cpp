// stiction-iio-plant: the simulated valve and process behind a fake IIO sysfs
// tree, in real time (or --speed N times faster), for closed-loop runs of
// stictiond's `analog` backend through real files.
#include <CLI/CLI.hpp>
#include <csignal>
#include <ctime>
#include <fstream>
#include <iostream>
#include <optional>

#include "config/ini_file.hpp"
#include "config/plant_keys.hpp"
#include "sim/iio_plant/iio_plant.hpp"

using namespace stiction;

namespace {

volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_fault_requested = 0;
void on_signal(int) {
  g_stop = 1;
}
void on_fault_signal(int) {
  g_fault_requested = 1;
}

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

/// "AT:FOR[:MA]" -> CurrentFault.
sim::CurrentFault parse_fault(const std::string& text) {
  sim::CurrentFault f;
  char extra = 0;
  const int n = std::sscanf(text.c_str(), "%lf:%lf:%lf%c", &f.start, &f.duration, &f.ma, &extra);
  if (n < 2 || n > 3 || !(f.start >= 0) || !(f.duration > 0) || !(f.ma >= 0 && f.ma <= 30))
    throw CLI::ValidationError("--fault", "expected AT:FOR[:MA] (plant s, s, mA), got " + text);
  return f;
}

/// "FOR[:MA]" -> CurrentFault (its start is set when SIGUSR1 comes).
sim::CurrentFault parse_signal_fault(const std::string& text) {
  sim::CurrentFault f;
  char extra = 0;
  const int n = std::sscanf(text.c_str(), "%lf:%lf%c", &f.duration, &f.ma, &extra);
  if (n < 1 || n > 2 || !(f.duration > 0) || !(f.ma >= 0 && f.ma <= 30))
    throw CLI::ValidationError("--fault-on-signal", "expected FOR[:MA] (plant s, mA), got " + text);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "stiction-iio-plant: the simulated Karnopp valve and process behind a fake Linux IIO "
      "sysfs tree. Each period it reads the OP current from out_currentY_raw, advances the "
      "plant and writes the transmitter's PV current (4-20 mA, saturating at 3.8/20.5 mA) to "
      "in_currentY_raw (or in_voltageY_raw across a shunt), so stictiond's analog backend "
      "runs closed loop through real files."};
  sim::FakeIioTreeParams tree;
  std::string plant_file, trace_path, ready_path, in_kind = "current";
  bool create = false;
  double period = 0.01, speed = 1.0, duration = -1, sigma = -1;
  long long seed = -1;
  std::vector<std::string> faults;
  std::string signal_fault_text;
  app.add_option("--root", tree.root, "folder of the fake IIO tree (holds iio:deviceN)")
      ->required();
  app.add_flag("--create", create, "create (or refresh) the device folder and its attributes");
  app.add_option("--device-index", tree.device_index, "N of iio:deviceN")
      ->capture_default_str()
      ->check(CLI::Range(0, 999));
  app.add_option("--name", tree.name, "the device's name attribute")->capture_default_str();
  app.add_option("--in-kind", in_kind, "PV input: current (in_currentY) or voltage (in_voltageY)")
      ->capture_default_str()
      ->check(CLI::IsMember({"current", "voltage"}));
  app.add_option("--in-channel", tree.input_channel, "Y of the input")->capture_default_str();
  app.add_option("--in-scale", tree.input_scaling.scale, "input scale, mA (or mV) per LSB")
      ->capture_default_str();
  app.add_option("--in-offset", tree.input_scaling.offset, "input offset, LSB")
      ->capture_default_str();
  app.add_option("--shunt-ohms", tree.shunt_ohms, "shunt of a voltage input, ohm")
      ->capture_default_str();
  app.add_option("--out-channel", tree.output_channel, "Y of out_currentY_raw")
      ->capture_default_str();
  app.add_option("--out-scale", tree.output_scaling.scale, "output scale, mA per LSB")
      ->capture_default_str();
  app.add_option("--out-offset", tree.output_scaling.offset, "output offset, LSB")
      ->capture_default_str();
  app.add_option("--plant", plant_file,
                 "INI with [valve], [process], [noise], [plant] sections (default: the paper's "
                 "Table 1 valve on e^-0.1s/(s+1), noise sigma 0.2 %)");
  app.add_option("--seed", seed, "noise seed (overrides [noise] seed)");
  app.add_option("--sigma", sigma, "noise standard deviation, % (overrides [noise] sigma)");
  app.add_option("--period", period, "plant time per exchange, s (a multiple of the plant step)")
      ->capture_default_str()
      ->check(CLI::Range(1e-4, 1.0));
  app.add_option("--speed", speed, "plant time runs N times faster than the wall clock")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 1000.0));
  app.add_option("--duration", duration, "stop after this much plant time, s (default: SIGTERM)");
  app.add_option("--fault", faults,
                 "AT:FOR[:MA]: force the PV current to MA (default 2.0, a wire break) from plant "
                 "time AT for FOR s (repeatable)");
  app.add_option("--fault-on-signal", signal_fault_text,
                 "FOR[:MA]: on each SIGUSR1, force the PV current to MA (default 2.0) for FOR s "
                 "of plant time from the next exchange (a test starts a fault when the loop is "
                 "in the state it wants, whatever the machine's speed)");
  app.add_option("--trace", trace_path,
                 "CSV of every exchange: mono_ns,t,op_ma,op,stem,pv,pv_ma,fault");
  app.add_option("--ready", ready_path,
                 "write this file (the CLOCK_MONOTONIC start, ns) once the first PV is written");
  CLI11_PARSE(app, argc, argv);

  tree.input_kind = in_kind == "voltage" ? hal::analog::ChannelKind::kVoltage
                                         : hal::analog::ChannelKind::kCurrent;
  sim::IioPlantParams params;
  params.tree = tree;
  params.period = period;
  std::vector<config::Override> overrides;
  if (seed >= 0) overrides.push_back({"noise", "seed", std::to_string(seed)});
  if (sigma >= 0) overrides.push_back({"noise", "sigma", config::format_real(sigma)});
  try {
    params.plant = config::load_plant_file(plant_file, period, overrides);
  } catch (const config::ConfigException& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  std::optional<sim::CurrentFault> signal_fault;
  try {
    for (const auto& f : faults) params.faults.push_back(parse_fault(f));
    if (!signal_fault_text.empty()) signal_fault = parse_signal_fault(signal_fault_text);
  } catch (const CLI::Error& e) {
    return app.exit(e);
  }

  std::ofstream trace;
  try {
    if (create) (void)sim::create_fake_iio_tree(tree);
    sim::IioPlant plant(params);
    plant.open();
    if (!trace_path.empty()) {
      trace.open(trace_path);
      if (!trace) throw std::runtime_error("cannot write " + trace_path);
      trace << "mono_ns,t,op_ma,op,stem,pv,pv_ma,fault\n";
      trace.precision(10);
    }
    std::signal(SIGTERM, on_signal);
    std::signal(SIGINT, on_signal);
    if (signal_fault) std::signal(SIGUSR1, on_fault_signal);

    const auto period_ns = static_cast<std::int64_t>(std::llround(period / speed * 1e9));
    const std::int64_t start = mono_ns();
    std::int64_t steps = 0;
    bool faulted = false;
    const auto exchange = [&] {
      if (signal_fault && g_fault_requested) {  // from the next exchange's plant time
        g_fault_requested = 0;
        plant.add_fault({plant.plant().time() + period, signal_fault->duration, signal_fault->ma});
      }
      const sim::IioPlantSample s = plant.step();
      const std::int64_t now = mono_ns();
      ++steps;
      if (trace.is_open())
        trace << now << ',' << s.t << ',' << s.op_ma << ',' << s.op << ',' << s.stem << ',' << s.pv
              << ',' << s.pv_ma << ',' << (s.fault ? 1 : 0) << '\n';
      if (s.fault != faulted) {
        std::cout << "event " << (s.fault ? "fault" : "restore") << " t=" << s.t
                  << " mono_ns=" << now << " pv_ma=" << s.pv_ma << std::endl;
        faulted = s.fault;
      }
    };
    exchange();  // the first PV before anyone reads
    if (!ready_path.empty()) {
      std::ofstream r(ready_path);
      r << start << "\n";
    }
    std::cout << "stiction-iio-plant: " << plant.tree().device_dir << ", period " << period
              << " s x" << speed << std::endl;
    while (!g_stop && (duration < 0 || plant.plant().time() < duration - 1e-9)) {
      const std::int64_t deadline = start + steps * period_ns;
      const timespec ts{static_cast<time_t>(deadline / 1'000'000'000),
                        static_cast<long>(deadline % 1'000'000'000)};
      if (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) continue;
      // Plant time follows the wall clock: catch up after a late wake-up
      // (at most 100 exchanges, then re-phase).
      const std::int64_t due = (mono_ns() - start) / period_ns + 1;
      for (int k = 0; k < 100 && steps < due && !g_stop; ++k) exchange();
      if (steps < due) steps = due;
    }
    std::cout << "stiction-iio-plant: stopped at t=" << plant.plant().time() << " s after " << steps
              << " exchanges, " << plant.op_read_errors() << " unreadable OP value(s)" << std::endl;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
