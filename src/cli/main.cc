// jcsweep: joint-centre estimation from IMU data (Frick & Rahmatalla 2018)
// and a harness that validates such estimators.
#include <exception>
#include <iostream>
#include <vector>

#include <glog/logging.h>
#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "cli/version.h"
#include "core/errors.h"

int main(int argc, char** argv) {
  using namespace jcsweep::cli;
  // Ceres logs through glog: keep it on stderr, and quiet unless it matters.
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_WARNING;
  google::InitGoogleLogging(argv[0]);

  CLI::App app{
      "jcsweep: joint-centre estimation from IMU data with SFO, VMM and SOM "
      "(Frick & Rahmatalla 2018), and a harness that validates estimators."};
  app.set_version_flag("--version", std::string("jcsweep ") + kVersion);
  app.require_subcommand(1);
  GlobalOptions global;

  const std::vector<Command> commands = {
      RegisterTable1(app, global), RegisterSimulate(app), RegisterEstimate(app, global),
      RegisterSweep(app, global),  RegisterMerge(app),    RegisterGate(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? jcsweep::kExitOk : jcsweep::kExitBadInput;
  }

  try {
    for (const Command& command : commands) {
      if (command.app->parsed()) return command.run();
    }
  } catch (const jcsweep::Error& e) {
    std::cerr << "jcsweep: error: " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::invalid_argument& e) {
    std::cerr << "jcsweep: error: " << e.what() << "\n";
    return jcsweep::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "jcsweep: error: " << e.what() << "\n";
    return jcsweep::kExitFailure;
  }
  return jcsweep::kExitFailure;
}
