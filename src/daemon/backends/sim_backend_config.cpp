#include "daemon/backends/sim_backend_config.hpp"

#include <optional>

#include "config/plant_keys.hpp"
#include "hal/sim/sim_backend.hpp"

namespace stiction::daemon {
namespace {

using config::Block;
using config::Reload;
using Fault = hal::SimFault;

Block<Fault> fault_block() {
  return Block<Fault>{
      "sim",
      "Fault injection into the simulated PV, for tests and demonstrations.",
      {
          config::choice<Fault, Fault::Kind>(
              "fault",
              {{"none", Fault::Kind::kNone},
               {"nan", Fault::Kind::kNan},
               {"out_of_range", Fault::Kind::kOutOfRange},
               {"io_error", Fault::Kind::kIoError},
               {"freeze", Fault::Kind::kFreeze}},
              Reload::kRestart, "what the PV does during the fault",
              [](auto& f) -> auto& { return f.kind; }),
          config::integer<Fault>(
              "fault_start", "scans", config::closed(-1, 1e12), Reload::kRestart,
              "scan the fault begins at (-1: never)", [](auto& f) -> auto& { return f.start; }),
          config::integer<Fault>(
              "fault_scans", "scans", config::closed(0, 1e12), Reload::kRestart,
              "how many scans it lasts", [](auto& f) -> auto& { return f.scans; }),
      }};
}

const Block<Fault>& faults() {
  static const Block<Fault> b = fault_block();
  return b;
}

class SimBackendConfig final : public BackendConfig {
 public:
  SimBackendConfig() {
    for (const auto& b : config::plant_blocks()) config::apply_defaults(b, spec_);
    config::apply_defaults(faults(), fault_);
  }

  std::vector<std::string_view> blocks() const override {
    std::vector<std::string_view> v;
    for (const auto& b : config::plant_blocks()) v.push_back(b.name);
    v.push_back(faults().name);
    return v;
  }

  void apply(std::string_view block, const config::IniFile& file, const config::IniSection& section,
             config::ConfigErrors& errors) override {
    if (block == faults().name)
      return config::apply_section(faults(), file.path, section, fault_, errors);
    if (const auto* b = config::plant_block(block))
      config::apply_section(*b, file.path, section, spec_, errors);
  }

  void check(double period, const config::IniFile& file, const std::string& prefix,
             config::ConfigErrors& errors) override {
    const auto section_of = [&](std::string_view b) { return prefix + "." + std::string(b); };
    if (auto p = config::check_plant(spec_, period, file, section_of, errors)) plant_ = *p;
  }

  void print(const std::string& prefix, std::ostream& out) const override {
    for (const auto& b : config::plant_blocks())
      config::print_section(b, prefix + "." + std::string(b.name), spec_, out);
    config::print_section(faults(), prefix + ".sim", fault_, out);
  }

  std::unique_ptr<hal::Backend> create(double period) const override {
    return std::make_unique<hal::SimBackend>(hal::SimBackendParams{*plant_, period, fault_});
  }

  std::unique_ptr<BackendConfig> clone() const override {
    return std::make_unique<SimBackendConfig>(*this);
  }

  [[nodiscard]] const sim::PlantParams& plant() const { return *plant_; }

 private:
  config::PlantSpec spec_;
  Fault fault_;
  std::optional<sim::PlantParams> plant_;
};

}  // namespace

BackendKind sim_backend_kind() {
  return BackendKind{
      "sim",
      "The in-process Karnopp valve and process (hardware-in-the-loop without hardware), "
      "stepped once per scan: the same plant as stiction-sim.",
      [] { return std::make_unique<SimBackendConfig>(); },
      [](std::ostream& out, const std::string& prefix) {
        for (const auto& b : config::plant_blocks())
          config::document_block(b, prefix + "." + std::string(b.name), out);
        config::document_block(faults(), prefix + ".sim", out);
      }};
}

}  // namespace stiction::daemon
