#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "config/commissioning_keys.hpp"
#include "config/control_keys.hpp"
#include "config/experiment.hpp"
#include "config/ini_file.hpp"
#include "config/schema.hpp"
#include "config/text.hpp"

namespace stiction::config {

namespace {

constexpr Reload kRestart = Reload::kRestart;

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(trim(item));
  if (!text.empty() && text.back() == sep) out.emplace_back();
  return out;
}

bool to_real(const std::string& s, double& v) {
  Value val;
  if (!parse_value(Type::kReal, {}, {}, "", s, val).empty()) return false;
  v = val.real;
  return true;
}

// "t:value, t:value": increasing times from 0.
std::string parse_timed_values(const std::string& text, std::vector<TimedValue>& out) {
  std::vector<TimedValue> v;
  for (const std::string& item : split(text, ',')) {
    const auto parts = split(item, ':');
    TimedValue tv{};
    if (parts.size() != 2 || !to_real(parts[0], tv.t) || !to_real(parts[1], tv.value))
      return "time:value pairs separated by commas, e.g. \"0:50, 130:55\"";
    if (!v.empty() && tv.t <= v.back().t) return "times in increasing order";
    v.push_back(tv);
  }
  if (v.empty() || v.front().t != 0.0) return "a schedule starting at time 0";
  out = std::move(v);
  return {};
}

std::string mode_names() {
  return scheme_names();
}

// "t:mode, t:mode"; "*" stands for each of [experiment] variants.
std::string parse_timed_modes(const std::string& text, std::vector<TimedMode>& out) {
  std::vector<TimedMode> v;
  for (const std::string& item : split(text, ',')) {
    const auto parts = split(item, ':');
    TimedMode tm{0.0, control::Mode::kPi, false};
    if (parts.size() != 2 || !to_real(parts[0], tm.t))
      return "time:mode pairs separated by commas, e.g. \"0:pi, 150:pi+knocker\"";
    if (parts[1] == "*") {
      tm.variant = true;
    } else if (const auto m = parse_scheme(parts[1])) {
      tm.mode = m->mode;
      tm.baseline = m->baseline;
    } else {
      return "modes among " + mode_names() + " (or * for each variant)";
    }
    if (!v.empty() && tm.t <= v.back().t) return "times in increasing order";
    v.push_back(tm);
  }
  if (v.empty() || v.front().t != 0.0) return "a schedule starting at time 0";
  out = std::move(v);
  return {};
}

std::string parse_windows(const std::string& text, std::vector<Window>& out) {
  std::vector<Window> v;
  if (trim(text).empty()) {
    out.clear();
    return {};
  }
  for (const std::string& item : split(text, ',')) {
    const auto parts = split(item, ':');
    Window w{};
    if (parts.size() != 3 || parts[0].empty() || !to_real(parts[1], w.start) ||
        !to_real(parts[2], w.end) || !(w.start >= 0 && w.end > w.start))
      return "name:start:end windows (0 <= start < end, s), e.g. \"pi:50:150\"";
    w.name = parts[0];
    for (const Window& other : v)
      if (other.name == w.name) return "distinct window names";
    v.push_back(w);
  }
  out = std::move(v);
  return {};
}

std::string parse_modes_list(const std::string& text, std::vector<Scheme>& out) {
  std::vector<Scheme> v;
  if (trim(text).empty()) {
    out.clear();
    return {};
  }
  for (const std::string& item : split(text, ',')) {
    const auto m = parse_scheme(item);
    if (!m) return "modes among " + mode_names() + ", separated by commas";
    v.push_back(*m);
  }
  out = std::move(v);
  return {};
}

std::string join_values(const std::vector<TimedValue>& v) {
  std::string s;
  for (const auto& tv : v)
    s += (s.empty() ? "" : ", ") + format_real(tv.t) + ":" + format_real(tv.value);
  return s;
}

std::string join_modes(const std::vector<TimedMode>& v) {
  std::string s;
  for (const auto& tm : v)
    s += (s.empty() ? "" : ", ") + format_real(tm.t) + ":" +
         (tm.variant ? std::string("*") : std::string(to_string(tm.scheme())));
  return s;
}

template <class T, class Get, class Set>
Key<T> custom(std::string_view name, std::string_view unit, std::string_view doc, Get get,
              Set set) {
  return Key<T>{name,
                Type::kText,
                unit,
                {},
                get(defaults_of<T>()),
                kRestart,
                doc,
                {},
                [set](T& t, const Value& v) { return set(t, v.text); },
                [get](const T& t) { return get(t); }};
}

using E = Experiment;

Block<E> experiment_block() {
  return Block<E>{
      "experiment",
      "What to run: one scenario (`timeseries`, optionally once per variant), the valve "
      "signature, the table3 Monte Carlo sweep, or a robustness study over a grid.",
      {
          text<E>(
              "name", kRestart, "names the output files (DIR/<name>.csv)",
              [](auto& e) -> auto& { return e.spec.name; }, Presence::kRequired),
          choice<E, Kind>(
              "kind",
              {{"timeseries", Kind::kTimeseries},
               {"signature", Kind::kSignature},
               {"table3", Kind::kTable3},
               {"robustness", Kind::kRobustness}},
              kRestart, "what the experiment is", [](auto& e) -> auto& { return e.spec.kind; }),
          real<E>(
              "ts", "s", control::LoopParams::kScanPeriodRange, kRestart,
              "scan period (paper: 0.05)", [](auto& e) -> auto& { return e.spec.ts; }),
          real<E>(
              "duration", "s", open_closed(0, 1e6), kRestart, "simulated time",
              [](auto& e) -> auto& { return e.spec.duration; }),
          custom<E>(
              "modes", "s:mode", "mode schedule, e.g. `0:pi, 150:pi+knocker`",
              [](const E& e) { return join_modes(e.spec.modes); },
              [](E& e, const std::string& s) { return parse_timed_modes(s, e.spec.modes); }),
          custom<E>(
              "sp", "s:%", "set-point schedule, e.g. `0:50, 130:55`",
              [](const E& e) { return join_values(e.spec.sp); },
              [](E& e, const std::string& s) { return parse_timed_values(s, e.spec.sp); }),
          custom<E>(
              "load", "s:%", "load disturbance at the process input, e.g. `0:0, 250:2.5`",
              [](const E& e) { return join_values(e.spec.load); },
              [](E& e, const std::string& s) { return parse_timed_values(s, e.spec.load); }),
          custom<E>(
              "windows", "name:s:s",
              "index windows [start, end), e.g. `pi:50:150, proposed_knocker:300:400`",
              [](const E& e) {
                std::string s;
                for (const Window& w : e.spec.windows)
                  s += (s.empty() ? "" : ", ") + w.name + ":" + format_real(w.start) + ":" +
                       format_real(w.end);
                return s;
              },
              [](E& e, const std::string& s) { return parse_windows(s, e.spec.windows); }),
          custom<E>(
              "variants", "",
              "run once per mode listed, each replacing `*` in modes (and naming a window `*`)",
              [](const E& e) {
                std::string s;
                for (const Scheme& m : e.spec.variants)
                  s += (s.empty() ? "" : ", ") + std::string(to_string(m));
                return s;
              },
              [](E& e, const std::string& s) { return parse_modes_list(s, e.spec.variants); }),
      }};
}

Block<E> signature_block() {
  return Block<E>{
      "signature",
      "The valve signature (paper Fig. 1): a slow OP triangle into the valve alone; S and J "
      "measured at each reversal. The valve is the one of [valve].",
      {
          real<E>(
              "rate", "%/s", sim::SignatureParams::kRateRange, kRestart, "OP ramp rate",
              [](auto& e) -> auto& { return e.signature.rate; }),
          real<E>(
              "low", "%", sim::SignatureParams::kLevelRange, kRestart, "bottom of the triangle",
              [](auto& e) -> auto& { return e.signature.low; }),
          real<E>(
              "high", "%", sim::SignatureParams::kLevelRange, kRestart, "top of the triangle",
              [](auto& e) -> auto& { return e.signature.high; }),
          integer<E>(
              "periods", "", sim::SignatureParams::kPeriodsRange, kRestart, "triangle periods",
              [](auto& e) -> auto& { return e.signature.periods; }),
          real<E>(
              "motion_threshold", "%", sim::SignatureParams::kThresholdRange, kRestart,
              "stem change per sample that counts as motion",
              [](auto& e) -> auto& { return e.signature.motion_threshold; }),
          real<E>(
              "stop_margin", "%", sim::SignatureParams::kStopMarginRange, kRestart,
              "ignore reversals whose last slide ended this close to a stop",
              [](auto& e) -> auto& { return e.signature.stop_margin; }),
      }};
}

std::string join_list(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& b : v) s += (s.empty() ? "" : ", ") + b;
  return s;
}

std::string parse_file_list(const std::string& s, std::vector<std::string>& out) {
  std::vector<std::string> v;
  for (const std::string& item : split(s, ','))
    if (!item.empty()) v.push_back(item);
  if (v.empty()) return "experiment files separated by commas";
  out = v;
  return {};
}

Block<E> sweep_block() {
  return Block<E>{
      "sweep",
      "The table3 Monte Carlo sweep: each base experiment run for every J and noise "
      "realization, with S = dead_band + J and the pulse amplitudes scaled with S.",
      {
          custom<E>(
              "j", "%", "slip jumps J",
              [](const E& e) {
                std::string s;
                for (double j : e.sweep.j) s += (s.empty() ? "" : ", ") + format_real(j);
                return s;
              },
              [](E& e, const std::string& s) -> std::string {
                std::vector<double> v;
                for (const std::string& item : split(s, ',')) {
                  double j = 0;
                  if (!to_real(item, j) || j < 0 || j >= 100)
                    return "numbers in [0, 100) separated by commas";
                  v.push_back(j);
                }
                if (v.empty()) return "at least one J";
                e.sweep.j = v;
                return {};
              }),
          real<E>(
              "dead_band", "%", closed(0, 100), kRestart, "S - J (paper: 12)",
              [](auto& e) -> auto& { return e.sweep.dead_band; }),
          integer<E>(
              "realizations", "", closed(1, 10000), kRestart,
              "noise realizations per J (paper: 10); seeds [noise] seed + 0, 1, ...",
              [](auto& e) -> auto& { return e.sweep.realizations; }),
          custom<E>(
              "bases", "", "experiment files run for each J, relative to this file",
              [](const E& e) { return join_list(e.sweep.bases); },
              [](E& e, const std::string& s) { return parse_file_list(s, e.sweep.bases); }),
          real<E>(
              "a_per_s", "", closed(0, 10), kRestart, "Knocker a = a_per_s * S (paper 0.45)",
              [](auto& e) -> auto& { return e.sweep.a_per_s; }),
          real<E>(
              "gamma_per_s", "", closed(0, 10), kRestart, "CR gamma = gamma_per_s * S (paper 0.5)",
              [](auto& e) -> auto& { return e.sweep.gamma_per_s; }),
          text<E>(
              "reference", kRestart,
              "the paper's Table 3 as CSV, relative to this file, for comparison (optional)",
              [](auto& e) -> auto& { return e.sweep.reference; }),
      }};
}

Block<E> robustness_block() {
  using R = RobustnessSpec;
  return Block<E>{
      "robustness",
      "A robustness study (kind = robustness): every base experiment run at every point of "
      "[grid] and for every noise realization; each index window of a base is a scheme, "
      "compared with `reference`. At each point the pulse amplitudes follow the estimate of S, "
      "S (1 + s_error/100), and the PI gain is scaled by kc_factor; the grid may set these keys "
      "like any other.",
      {
          custom<E>(
              "bases", "", "timeseries experiments run at each point, relative to this file",
              [](const E& e) { return join_list(e.robustness.bases); },
              [](E& e, const std::string& s) { return parse_file_list(s, e.robustness.bases); }),
          integer<E>(
              "realizations", "", R::kRealizationsRange, kRestart,
              "noise realizations per point; seeds [noise] seed + 0, 1, ...",
              [](auto& e) -> auto& { return e.robustness.realizations; }),
          real<E>(
              "a_per_s", "", R::kPerSRange, kRestart,
              "Knocker a = a_per_s * S estimate (paper 0.45); 0 keeps the bases' a",
              [](auto& e) -> auto& { return e.robustness.a_per_s; }),
          real<E>(
              "gamma_per_s", "", R::kPerSRange, kRestart,
              "CR gamma = gamma_per_s * S estimate (paper 0.5); 0 keeps the bases' gamma",
              [](auto& e) -> auto& { return e.robustness.gamma_per_s; }),
          real<E>(
              "s_error", "%", R::kSErrorRange, kRestart,
              "error of the S estimate the amplitudes are computed from: S (1 + s_error/100)",
              [](auto& e) -> auto& { return e.robustness.s_error; }),
          real<E>(
              "kc_factor", "", R::kKcFactorRange, kRestart,
              "PI gain used: the bases' [pi] kc times this",
              [](auto& e) -> auto& { return e.robustness.kc_factor; }),
          custom<E>(
              "variants", "",
              "the bases' variants to run, e.g. to leave a costly one out (empty: all)",
              [](const E& e) {
                std::string s;
                for (const Scheme& m : e.robustness.variants)
                  s += (s.empty() ? "" : ", ") + std::string(to_string(m));
                return s;
              },
              [](E& e, const std::string& s) {
                return parse_modes_list(s, e.robustness.variants);
              }),
          text<E>(
              "reference", kRestart, "the scheme (index window) every other is compared with",
              [](auto& e) -> auto& { return e.robustness.reference; }),
          boolean<E>(
              "skip_invalid", kRestart,
              "skip (and list) the points whose values do not fit together, e.g. J > S, "
              "instead of refusing the study",
              [](auto& e) -> auto& { return e.robustness.skip_invalid; }),
      }};
}

Block<E> two_move_block() {
  return Block<E>{
      "two_move",
      "The two-move baseline (scheme `two-move`, simulation only): move 1 sets OP to "
      "u_ss -/+ first_move S, away from the target; after `settle` s, move 2 sets the OP that "
      "the plant's own valve model, from its present state, says lands the stem where PV = SP "
      "(the process model and the load give that position). Then OP is held.",
      {
          real<E>(
              "first_move", "S", closed(0.5, 5), kRestart,
              "move 1's distance from the target, in units of the valve's S",
              [](auto& e) -> auto& { return e.two_move.first_move; }),
          real<E>(
              "settle", "s", closed(0, 100), kRestart, "time from move 1 to move 2",
              [](auto& e) -> auto& { return e.two_move.settle; }),
          real<E>(
              "horizon", "s", open_closed(0, 100), kRestart,
              "how long each trial landing of the oracle's search runs",
              [](auto& e) -> auto& { return e.two_move.horizon; }),
          real<E>(
              "tolerance", "%", open_closed(0, 1), kRestart, "landing search tolerance",
              [](auto& e) -> auto& { return e.two_move.tolerance; }),
      }};
}

Block<E> iol_block() {
  return Block<E>{
      "iol",
      "The input-output linearising positioner baseline (scheme `iol`, simulation only): the "
      "PI output is the stem reference; every plant step the actuator force is computed from "
      "the valve's true states and friction model so the stem follows x' = (r - x)/time_constant.",
      {
          real<E>(
              "time_constant", "s", closed(0.005, 10), kRestart,
              "time constant of the stem's reference model",
              [](auto& e) -> auto& { return e.iol.time_constant; }),
          real<E>(
              "deadband", "%", closed(0, 10), kRestart,
              "distance of the stem from its reference within which a stuck stem is left stuck",
              [](auto& e) -> auto& { return e.iol.deadband; }),
      }};
}

const std::vector<Block<E>>& experiment_blocks() {
  static const std::vector<Block<E>> blocks{experiment_block(), signature_block(), sweep_block(),
                                            robustness_block(), two_move_block(),  iol_block()};
  return blocks;
}

// Apply one section of `file` (or of the overrides) to the experiment.
void apply(const IniFile& file, const IniSection& s, Experiment& e, ConfigErrors& errors,
           Apply how = Apply::kAll) {
  if (is_grid_section(s.name)) {
    if (how == Apply::kOverlay)  // read by read_grid from the file only
      errors.push_back(ConfigError{file.path, s.line, s.name, "", "",
                                   "a section other than the grid (its axes are written in the "
                                   "experiment file, not overridden)"});
    return;
  }
  for (const auto& b : experiment_blocks())
    if (b.name == s.name) return apply_section(b, file.path, s, e, errors, how);
  if (const auto* b = control_block(s.name))
    return apply_section(*b, file.path, s, e.loop, errors, how);
  if (s.name == commissioner_keys().name)
    return apply_section(commissioner_keys(), file.path, s, e.commissioner, errors, how);
  if (const auto* b = plant_block(s.name))
    return apply_section(*b, file.path, s, e.plant_spec, errors, how);
  std::string known;
  for (const auto& b : experiment_blocks())
    known += std::string(known.empty() ? "" : ", ") + "[" + std::string(b.name) + "]";
  for (const auto& b : control_blocks()) known += ", [" + std::string(b.name) + "]";
  known += ", [" + std::string(commissioner_keys().name) + "]";
  for (const auto& b : plant_blocks()) known += ", [" + std::string(b.name) + "]";
  known += ", [grid], [grid.NAME]";
  errors.push_back(ConfigError{file.path, s.line, s.name, "", "", "a section among " + known});
}

void check_schedules(const Experiment& e, const IniFile& file, ConfigErrors& errors) {
  // The name becomes DIR/<name>.csv: empty (`name = ; comment`) or with a
  // slash it would name no file or one outside DIR. (A missing name is the
  // required-key error already.)
  const IniSection* ex = file.find("experiment");
  if (ex != nullptr && ex->find("name") != nullptr &&
      (e.spec.name.empty() || e.spec.name.find('/') != std::string::npos))
    errors.push_back(error_at(file, "experiment", "name",
                              "a name of at least one character and no '/' (it names the "
                              "output files, DIR/<name>.csv)"));
  const double end = e.spec.duration;
  if (std::any_of(e.spec.windows.begin(), e.spec.windows.end(),
                  [&](const Window& w) { return w.end > end + 1e-9; }))
    errors.push_back(error_at(file, "experiment", "windows",
                              "windows that end by the duration (" + format_real(end) + " s)"));
  const bool has_star = std::any_of(e.spec.modes.begin(), e.spec.modes.end(),
                                    [](const TimedMode& m) { return m.variant; });
  const bool star_window = std::any_of(e.spec.windows.begin(), e.spec.windows.end(),
                                       [](const Window& w) { return w.name == "*"; });
  if (star_window && e.spec.variants.empty())
    errors.push_back(error_at(file, "experiment", "windows",
                              "a window named * only with variants (it takes each one's name)"));
  if (has_star != !e.spec.variants.empty())
    errors.push_back(error_at(file, "experiment", "variants",
                              "variants exactly when modes uses * (and * only with variants)"));
}

// depth 0: the file named on the command line; 1: a base. A grid point's load
// (point = true) does not check the grid's values again.
Experiment load_one(const std::string& path, const IniFile& overrides, ConfigErrors& errors,
                    int depth, bool point = false);

void load_bases(Experiment& e, const std::vector<std::string>& bases, const std::string& section,
                const IniFile& file, const IniFile& overrides, ConfigErrors& errors, int depth) {
  const std::filesystem::path dir = std::filesystem::path(e.path).parent_path();
  for (const std::string& b : bases) {
    const std::string p = (dir / b).string();
    if (depth > 0) break;
    Experiment base = load_one(p, overrides, errors, depth + 1);
    if (base.spec.kind != Kind::kTimeseries)
      errors.push_back(
          error_at(file, section, "bases", "timeseries experiments as bases (" + b + " is not)"));
    e.bases.push_back(std::move(base));
  }
}

// The grid of a robustness study: each value's overrides must name a real key
// and a value it accepts (checked alone, on a copy), and none may be a key the
// command line also sets. Whether a point's values fit together is for
// load_grid_point.
void check_grid(const Experiment& e, const IniFile& file, const IniFile& overrides,
                ConfigErrors& errors) {
  if (e.spec.kind != Kind::kRobustness) {
    for (const GridAxis& a : e.grid)
      errors.push_back(ConfigError{file.path, a.line, a.section, "", "",
                                   "a grid only in a robustness study (kind = robustness)"});
    return;
  }
  if (grid_size(e.grid) > 10'000'000)
    errors.push_back(ConfigError{file.path, e.grid.front().line, "grid", "", "",
                                 "a grid of at most 10,000,000 points"});
  for (const GridAxis& a : e.grid) {
    for (const GridValue& v : a.values) {
      const IniFile vf = grid_value_as_file(v, file.path);
      Experiment copy = e;
      for (const IniSection& s : vf.sections) {
        apply(vf, s, copy, errors, Apply::kOverlay);
        for (const IniEntry& entry : s.entries) {
          const IniSection* o = overrides.find(s.name);
          if (const IniEntry* set = o ? o->find(entry.key) : nullptr)
            errors.push_back(ConfigError{file.path, v.line, a.section, a.name, v.label,
                                         "keys the command line does not also set (" + s.name +
                                             "." + entry.key + " is --set " +
                                             std::to_string(set->line) + ")"});
        }
      }
    }
  }
}

void check_robustness(const Experiment& e, const IniFile& file, ConfigErrors& errors) {
  for (const Scheme& v : e.robustness.variants)
    if (std::none_of(e.bases.begin(), e.bases.end(), [&](const Experiment& b) {
          return std::find(b.spec.variants.begin(), b.spec.variants.end(), v) !=
                 b.spec.variants.end();
        }))
      errors.push_back(
          error_at(file, "robustness", "variants",
                   "variants of the bases (" + std::string(to_string(v)) + " is not one)"));
  for (const Experiment& b : e.bases)
    for (const Window& w : b.spec.windows)
      if (w.name == e.robustness.reference) return;
  errors.push_back(error_at(
      file, "robustness", "reference",
      "the name of an index window of a base (\"" + e.robustness.reference + "\" is none)"));
}

Experiment load_one(const std::string& path, const IniFile& overrides, ConfigErrors& errors,
                    int depth, bool point) {
  Experiment e;
  e.path = path;
  for (const auto& b : experiment_blocks()) apply_defaults(b, e);
  for (const auto& b : control_blocks()) apply_defaults(b, e.loop);
  apply_defaults(commissioner_keys(), e.commissioner);
  for (const auto& b : plant_blocks()) apply_defaults(b, e.plant_spec);

  const IniFile file = read_ini(path);
  errors.insert(errors.end(), file.errors.begin(), file.errors.end());
  if (file.sections.empty() && file.errors.empty())
    errors.push_back(
        ConfigError{path, 1, "", "", "", "an [experiment] section (the file is empty)"});
  for (const IniSection& s : file.sections) apply(file, s, e, errors);
  e.grid = read_grid(file, errors);
  for (const IniSection& s : overrides.sections) {
    // An override of a section the experiment cannot have is an error once, at top level.
    const bool known = control_block(s.name) || plant_block(s.name) || is_grid_section(s.name) ||
                       s.name == commissioner_keys().name ||
                       std::any_of(experiment_blocks().begin(), experiment_blocks().end(),
                                   [&](const auto& b) { return b.name == s.name; });
    if (known || depth == 0) apply(overrides, s, e, errors, Apply::kOverlay);
  }
  if (depth == 0 && !point) check_grid(e, file, overrides, errors);
  if (!errors.empty()) return e;
  if (!file.find("experiment"))
    errors.push_back(ConfigError{path, 1, "experiment", "", "", "an [experiment] section"});

  // Resolved parameters, checked as a whole, errors at the offending key's line
  // (in the file, or in --set).
  const IniFile located = merge_overlay(file, overrides);
  e.loop.ts = e.spec.ts;
  const auto section_of = [](std::string_view block) { return std::string(block); };
  check_loop_params(e.loop, located, section_of, errors);
  if (auto p = check_plant(e.plant_spec, e.spec.ts, located, section_of, errors)) e.plant = *p;
  e.signature.valve = e.plant.valve;
  e.signature.ts = e.spec.ts;
  if (e.spec.kind == Kind::kSignature) {
    if (const ParamIssue issue = e.signature.validate())
      errors.push_back(error_at(located, "signature", issue.key, text(issue)));
  }
  diagnosis::CommissionerParams cp = e.commissioner;
  cp.estimator.op_min = e.loop.pi.out_min;  // as commissioning::AutoLoop runs it
  cp.estimator.op_max = e.loop.pi.out_max;
  cp.fc_ratio = e.loop.fc_ratio;
  if (const ParamIssue issue = cp.validate(e.spec.ts))
    errors.push_back(error_at(located, "commissioner", issue.key, text(issue)));
  if (const ParamIssue issue = e.two_move.validate())
    errors.push_back(error_at(located, "two_move", issue.key, issue.what));
  if (const ParamIssue issue = e.iol.validate())
    errors.push_back(error_at(located, "iol", issue.key, issue.what));
  check_schedules(e, located, errors);
  if (e.spec.kind == Kind::kTable3)
    load_bases(e, e.sweep.bases, "sweep", located, overrides, errors, depth);
  if (e.spec.kind == Kind::kRobustness) {
    load_bases(e, e.robustness.bases, "robustness", located, overrides, errors, depth);
    if (errors.empty()) check_robustness(e, located, errors);
  }
  return e;
}

}  // namespace

namespace {
Experiment load_top(const std::string& path, const std::vector<Override>& overrides, bool point) {
  ConfigErrors errors;
  const IniFile o = overrides_as_file(overrides);
  errors.insert(errors.end(), o.errors.begin(), o.errors.end());
  Experiment e = load_one(path, o, errors, 0, point);
  if (!errors.empty()) throw ConfigException(std::move(errors));
  e.overrides = overrides;
  return e;
}
}  // namespace

Experiment load_experiment(const std::string& path, const std::vector<Override>& overrides) {
  return load_top(path, overrides, false);
}

Experiment load_grid_point(const Experiment& study, const GridPoint& point) {
  std::vector<Override> all = study.overrides;
  all.insert(all.end(), point.overrides.begin(), point.overrides.end());
  Experiment e = load_top(study.path, all, true);
  e.overrides = study.overrides;
  return e;
}

void document_experiment_keys(std::ostream& out) {
  for (const auto& b : experiment_blocks()) document_block(b, b.name, out);
  for (const auto& b : plant_blocks()) document_block(b, b.name, out);
  for (const auto& b : control_blocks()) document_block(b, b.name, out);
  document_block(commissioner_keys(), commissioner_keys().name, out);
}

}  // namespace stiction::config
