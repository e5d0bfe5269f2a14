#include "sim/iio_plant/iio_plant.hpp"
#include "common/numeric.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stiction::sim {

namespace analog = hal::analog;

IioPlant::IioPlant(const IioPlantParams& params)
    : p_(params), plant_(params.plant), tree_(fake_iio_tree_paths(params.tree)) {}

void IioPlant::open() {
  std::string error;
  if (!in_.open(tree_.input_raw, analog::SysfsAttribute::Access::kWrite, error) ||
      !out_.open(tree_.output_raw, analog::SysfsAttribute::Access::kRead, error))
    throw std::runtime_error("stiction-iio-plant: " + error);
  plant_.reset();
  op_ma_ = 4.0;
}

double IioPlant::fault_current(double t) const noexcept {
  if (std::isfinite(forced_ma_)) return forced_ma_;
  const auto active = [t](const CurrentFault& f) {
    return t >= f.start - 1e-9 && t < f.start + f.duration - 1e-9;
  };
  if (added_fault_ && active(*added_fault_)) return added_fault_->ma;
  for (const CurrentFault& f : p_.faults)
    if (active(f)) return f.ma;
  return kNaN;
}

IioPlantSample IioPlant::step(double duration) noexcept {
  IioPlantSample s;
  double raw = 0;
  s.op_read_ok = out_.read_value(raw) == analog::AttrResult::kOk;
  if (s.op_read_ok)
    op_ma_ = output_ma_for(p_.tree, raw);
  else
    ++op_read_errors_;
  s.op_ma = op_ma_;
  // An I/P converter or positioner: 4-20 mA = 0-100 %, saturating.
  s.op = std::clamp(analog::ma_to_percent(op_ma_), 0.0, 100.0);
  plant_.advance(s.op, duration);
  s.t = plant_.time();
  s.stem = plant_.stem();
  s.pv = plant_.measure();
  const double fault = fault_current(s.t);
  s.fault = std::isfinite(fault);
  s.pv_ma = s.fault ? fault
                    : std::clamp(analog::percent_to_ma(s.pv), p_.transmitter_low_ma,
                                 p_.transmitter_high_ma);
  (void)in_.write_integer(input_raw_for(p_.tree, s.pv_ma), kFakeRecordWidth);
  return s;
}

}  // namespace stiction::sim
