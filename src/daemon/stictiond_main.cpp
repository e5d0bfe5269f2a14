// stictiond: the stiction-compensating controller daemon.
#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "daemon/daemon.hpp"
#include "daemon/daemon_config.hpp"

using namespace stiction;

int main(int argc, char** argv) {
  CLI::App app{
      "stictiond: runs PI control loops with stiction compensation (Knocker or constant "
      "reinforcement under the Cuadros-Munaro-Munareto supervisor) at a fixed scan rate, "
      "through the I/O backend each loop's configuration names."};
  std::string config_path = "/etc/stictiond/stictiond.ini";
  std::string check_path;
  bool print_config = false, reference = false;
  daemon::RunOptions run;
  app.add_option("-c,--config", config_path, "configuration file")->capture_default_str();
  app.add_option("--check-config", check_path,
                 "validate FILE, print every problem with file:line, and exit (0: valid)");
  app.add_flag("--print-config", print_config,
               "print the effective configuration (every key, with range and default) and exit");
  app.add_flag("--keys-markdown", reference, "print the configuration key reference and exit");
  app.add_option("--duration", run.duration,
                 "stop after this many seconds (whole scans) as if SIGTERM came");
  app.add_option("--status-json", run.status_json, "write the final status to this file at exit");
  app.add_option("--sim-speed", run.sim_speed,
                 "simulated plants only (sim, or socketcan against stiction-plant): scan N times "
                 "faster than the configured period")
      ->check(CLI::Range(0.01, 1000.0));
  app.add_option("--socket", run.socket, "control socket path (overrides [daemon] socket)");
  std::vector<std::string> sets;
  app.add_option("--set", sets,
                 "override a key, section.key=value (repeatable), e.g. loop.fv101.mode=pi or "
                 "loop.fv101.pi.kc=2");
  CLI11_PARSE(app, argc, argv);

  if (reference) {
    daemon::document_daemon_keys(std::cout);
    return 0;
  }
  const std::string path = check_path.empty() ? config_path : check_path;
  daemon::DaemonConfig config;
  try {
    std::vector<config::Override> overrides;
    for (const std::string& s : sets) overrides.push_back(config::parse_override(s));
    config = daemon::load_daemon_config(path, overrides);
  } catch (const config::ConfigException& e) {
    std::cerr << e.what() << "\n";
    std::cerr << "stictiond: " << e.errors().size() << " problem(s) in " << path
              << "; not starting\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "stictiond: " << e.what() << "\n";
    return 2;
  }
  if (!check_path.empty()) {
    std::cout << path << ": valid (" << config.loops.size() << " loop(s))\n";
    return 0;
  }
  if (print_config) {
    daemon::print_daemon_config(config, std::cout);
    return 0;
  }
  // Log lines go to stderr with write(2): a closed pipe must be an error
  // return, not a SIGPIPE that kills the controller.
  std::signal(SIGPIPE, SIG_IGN);
  daemon::Daemon d(std::move(config), run);
  return d.run();
}
