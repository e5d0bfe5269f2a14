#include "sim/runner/robustness_report.hpp"

#include <algorithm>
#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/numeric.hpp"

namespace fs = std::filesystem;

namespace stiction::runner {

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + path.string());
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

// A CSV cell: quoted if it holds a comma, a quote or a line break.
std::string cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '\n' || c == '\r') c = ' ';
    q += c;
    if (c == '"') q += '"';
  }
  return q + "\"";
}

std::string axis_header(const config::Experiment& study) {
  std::string h;
  for (const config::GridAxis& a : study.grid) {
    h += ',';  // appended, not "," + std::string (a false GCC 12 -Wrestrict at -O3)
    h += cell(a.name);
  }
  return h;
}

std::string axis_cells(const config::Experiment& study, std::size_t point) {
  std::string s;
  for (const std::string& l :
       config::grid_labels(study.grid, config::grid_point(study.grid, point))) {
    s += ',';
    s += cell(l);
  }
  return s;
}

std::string shard_text(Shard s) {
  return std::to_string(s.index) + "/" + std::to_string(s.count);
}

nlohmann::json read_json(const fs::path& path) {
  try {
    return nlohmann::json::parse(read_text(path));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": not JSON (" + e.what() + ")");
  }
}

// The rows of a table (header apart), each with the point it starts with.
struct Table {
  std::string header;
  std::vector<std::pair<std::size_t, std::string>> rows;
};

Table read_table(const fs::path& path) {
  std::istringstream in(read_text(path));
  Table t;
  if (!std::getline(in, t.header)) throw std::runtime_error(path.string() + ": empty");
  int line = 1;
  for (std::string row; std::getline(in, row);) {
    ++line;
    // from_chars into size_t itself: on a 32-bit target a wider parse would
    // have to be narrowed, and a point past SIZE_MAX is out of range, not wrapped.
    std::size_t point = 0;
    const std::size_t comma = row.find(',');
    const char* end = row.data() + (comma == std::string::npos ? row.size() : comma);
    const auto [ptr, ec] = std::from_chars(row.data(), end, point);
    if (ec != std::errc() || ptr != end || comma == std::string::npos)
      throw std::runtime_error(path.string() + ":" + std::to_string(line) +
                               ": a row starting with its grid point");
    t.rows.emplace_back(point, row);
  }
  return t;
}

}  // namespace

std::string study_fingerprint(const config::Experiment& study) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64
  const auto mix = [&h](const std::string& s) {
    for (const char ch : s) {
      h ^= static_cast<unsigned char>(ch);
      h *= 1099511628211ull;
    }
    h ^= 0xff;  // a separator no text contains
    h *= 1099511628211ull;
  };
  mix(read_text(study.path));
  for (const config::Experiment& b : study.bases) mix(read_text(b.path));
  for (const config::Override& o : study.overrides) mix(o.section + "." + o.key + "=" + o.value);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return buf;
}

void write_robustness(const std::string& dir, const config::Experiment& study,
                      const RobustnessResult& r) {
  const fs::path d(dir);
  std::ostringstream t, runs, skipped;
  for (auto* s : {&t, &runs, &skipped}) s->precision(10);
  t << "point" << axis_header(study)
    << ",scheme,n,iae_mean,iae_std,vr_mean,vr_std,travel_mean,hold_mean,iae_rel,vr_rel\n";
  for (const RobustnessRow& w : r.rows)
    t << w.point << axis_cells(study, w.point) << ',' << cell(w.scheme) << ',' << w.n << ','
      << w.iae_mean << ',' << w.iae_std << ',' << w.vr_mean << ',' << w.vr_std << ','
      << w.travel_mean << ',' << w.hold_mean << ',' << w.iae_rel << ',' << w.vr_rel << '\n';
  runs << "point" << axis_header(study) << ",realization,scheme,iae,vr,travel,hold_time\n";
  for (const RobustnessRun& x : r.runs)
    runs << x.point << axis_cells(study, x.point) << ',' << x.realization << ',' << cell(x.scheme)
         << ',' << x.indexes.iae << ',' << x.indexes.vr << ',' << x.indexes.stem_travel << ','
         << x.indexes.hold_time << '\n';
  skipped << "point" << axis_header(study) << ",reason\n";
  for (const SkippedPoint& s : r.skipped)
    skipped << s.point << axis_cells(study, s.point) << ',' << cell(s.reason) << '\n';
  write_text(d / kRobustnessTables[0], t.str());
  write_text(d / kRobustnessTables[1], runs.str());
  write_text(d / kRobustnessTables[2], skipped.str());

  const nlohmann::json shard{{"experiment", study.spec.name},
                             {"fingerprint", study_fingerprint(study)},
                             {"shard", r.shard.index},
                             {"shards", r.shard.count},
                             {"points", r.points},
                             {"computed", r.computed.size()},
                             {"skipped", r.skipped.size()},
                             {"runs", r.scenarios},
                             {"wall_time_s", r.wall_s},
                             {"cpu_time_s", r.cpu_s}};
  write_text(d / "shard.json", shard.dump(2) + "\n");
}

nlohmann::json robustness_json(const config::Experiment& study, const RobustnessResult& r) {
  nlohmann::json axes = nlohmann::json::array();
  for (const config::GridAxis& a : study.grid) {
    nlohmann::json values = nlohmann::json::array();
    for (const config::GridValue& v : a.values) values.push_back(v.label);
    axes.push_back({{"name", a.name}, {"values", values}});
  }
  return {{"axes", axes},
          {"points", r.points},
          {"computed", r.computed.size()},
          {"skipped", r.skipped.size()},
          {"runs", r.scenarios},
          {"realizations", study.robustness.realizations},
          {"reference", study.robustness.reference},
          {"shard", shard_text(r.shard)},
          {"fingerprint", study_fingerprint(study)},
          {"wall_time_s", r.wall_s},
          {"cpu_time_s", r.cpu_s},
          {"runs_per_s", r.wall_s > 0 ? static_cast<double>(r.scenarios) / r.wall_s : 0.0}};
}

MergeResult merge_shards(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) throw std::runtime_error("--merge: no shard folders given");
  std::vector<nlohmann::json> manifests;
  for (const std::string& d : dirs) {
    const fs::path p = fs::path(d) / "shard.json";
    if (!fs::exists(p))
      throw std::runtime_error(d + ": not the output of a robustness study (no shard.json)");
    manifests.push_back(read_json(p));
  }
  const nlohmann::json& first = manifests.front();
  MergeResult m;
  std::map<std::size_t, std::size_t> by_index;  // shard index -> position in dirs
  double wall = 0, cpu = 0;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const nlohmann::json& j = manifests[i];
    try {
      if (j.at("fingerprint") != first.at("fingerprint") ||
          j.at("experiment") != first.at("experiment"))
        throw std::runtime_error(dirs[i] + " is a shard of another study or configuration than " +
                                 dirs.front() + " (" + j.at("experiment").get<std::string>() +
                                 ", fingerprint " + j.at("fingerprint").get<std::string>() +
                                 " against " + first.at("fingerprint").get<std::string>() + ")");
      if (j.at("shards") != first.at("shards"))
        throw std::runtime_error(dirs[i] + " is one of " + j.at("shards").dump() + " shards, " +
                                 dirs.front() + " one of " + first.at("shards").dump());
      const auto index = j.at("shard").get<std::size_t>();
      if (const auto [it, fresh] = by_index.emplace(index, i); !fresh)
        throw std::runtime_error("shard " + std::to_string(index) +
                                 " is given twice: " + dirs[it->second] + " and " + dirs[i]);
      m.computed += j.at("computed").get<std::size_t>();
      m.skipped += j.at("skipped").get<std::size_t>();
      m.runs += j.at("runs").get<std::size_t>();
      wall += j.at("wall_time_s").get<double>();
      cpu += j.at("cpu_time_s").get<double>();
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(dirs[i] + "/shard.json: " + e.what());
    }
  }
  m.shards = first.at("shards").get<std::size_t>();
  m.points = first.at("points").get<std::size_t>();
  std::string missing;
  for (std::size_t k = 1; k <= m.shards; ++k)
    if (!by_index.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  if (!missing.empty())
    throw std::runtime_error("shards missing: " + missing + " of " + std::to_string(m.shards));

  fs::create_directories(out);
  for (const char* name : kRobustnessTables) {
    std::string header;
    std::vector<std::pair<std::size_t, std::string>> rows;
    for (const auto& [index, i] : by_index) {  // in shard order
      const fs::path p = fs::path(dirs[i]) / name;
      Table t = read_table(p);
      if (header.empty()) header = t.header;
      if (t.header != header)
        throw std::runtime_error(p.string() + ": columns differ from the other shards'");
      for (const auto& row : t.rows)
        if (!Shard{index, m.shards}.owns(row.first))
          throw std::runtime_error(p.string() + ": point " + std::to_string(row.first) +
                                   " is not shard " + std::to_string(index) + "'s");
      rows.insert(rows.end(), t.rows.begin(), t.rows.end());
    }
    std::stable_sort(rows.begin(), rows.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string text = header + "\n";
    for (const auto& row : rows) text += row.second + "\n";
    write_text(fs::path(out) / name, text);
  }

  nlohmann::json shard = first;
  shard["shard"] = 1;
  shard["shards"] = 1;
  shard["computed"] = m.computed;
  shard["skipped"] = m.skipped;
  shard["runs"] = m.runs;
  shard["wall_time_s"] = wall;
  shard["cpu_time_s"] = cpu;
  shard["merged_from"] = m.shards;
  write_text(fs::path(out) / "shard.json", shard.dump(2) + "\n");
  const fs::path summary_in = fs::path(dirs[by_index.begin()->second]) / "summary.json";
  if (fs::exists(summary_in)) {
    nlohmann::json s = read_json(summary_in);
    nlohmann::json& r = s["robustness"];
    r["shard"] = "1/1";
    r["merged_from"] = m.shards;
    r["computed"] = m.computed;
    r["skipped"] = m.skipped;
    r["runs"] = m.runs;
    r["wall_time_s"] = wall;  // the shards' sum: what one machine would have taken
    r["cpu_time_s"] = cpu;
    r["runs_per_s"] = wall > 0 ? static_cast<double>(m.runs) / wall : 0.0;
    write_text(fs::path(out) / "summary.json", s.dump(2) + "\n");
  }
  return m;
}

void print_robustness(std::ostream& out, const config::Experiment& study,
                      const RobustnessResult& r) {
  std::vector<std::string> schemes;
  for (const RobustnessRow& w : r.rows)
    if (std::find(schemes.begin(), schemes.end(), w.scheme) == schemes.end())
      schemes.push_back(w.scheme);
  char buf[200];
  std::snprintf(buf, sizeof buf, "%-18s %8s %17s %8s %17s %10s\n", "scheme", "IAE/ref",
                "(min..max)", "VR/ref", "(min..max)", "IAE < ref");
  out << "relative to " << study.robustness.reference << ", medians over the points:\n" << buf;
  for (const std::string& s : schemes) {
    std::vector<double> iae, vr;
    for (const RobustnessRow& w : r.rows) {
      if (w.scheme != s) continue;
      if (std::isfinite(w.iae_rel)) iae.push_back(w.iae_rel);
      if (std::isfinite(w.vr_rel)) vr.push_back(w.vr_rel);
    }
    const auto median = [](std::vector<double> v) {
      if (v.empty()) return kNaN;
      std::sort(v.begin(), v.end());
      const std::size_t n = v.size();
      return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    };
    const auto lo = [](const std::vector<double>& v) {
      return v.empty() ? kNaN : *std::min_element(v.begin(), v.end());
    };
    const auto hi = [](const std::vector<double>& v) {
      return v.empty() ? kNaN : *std::max_element(v.begin(), v.end());
    };
    const auto better = std::count_if(iae.begin(), iae.end(), [](double x) { return x < 1.0; });
    std::snprintf(buf, sizeof buf, "%-18s %8.2f  (%6.2f..%6.2f) %8.2f  (%6.2f..%6.2f) %5ld/%zu\n",
                  s.c_str(), median(iae), lo(iae), hi(iae), median(vr), lo(vr), hi(vr),
                  static_cast<long>(better), iae.size());
    out << buf;
  }
  std::snprintf(buf, sizeof buf,
                "%zu of %zu points (shard %s), %zu skipped; %zu runs in %.2f s wall, %.2f s CPU "
                "(%.0f runs/s)\n",
                r.computed.size(), r.points, shard_text(r.shard).c_str(), r.skipped.size(),
                r.scenarios, r.wall_s, r.cpu_s,
                r.wall_s > 0 ? static_cast<double>(r.scenarios) / r.wall_s : 0.0);
  out << buf;
}

}  // namespace stiction::runner
