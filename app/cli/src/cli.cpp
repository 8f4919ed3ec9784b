#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "output_checks.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/app/version.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/renderer.hpp"

namespace sensei::app::cli {

int run_cli(int argc, char** argv) {
  CLI::App app{
      "Sensei: learn object sensitivities from expert probe insertions, then plan like the "
      "expert."};
  app.name("sensei");
  app.set_version_flag("--version", std::string("sensei ") + kVersion);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 ok, 1 unexpected failure, 2 bad command line, 3 bad input file, "
      "4 the checked thing is invalid, 5 the person quit an interactive run.");

  int exit_code = kExitOk;
  add_scene_command(app, exit_code);
  add_simulate_command(app, exit_code);
  add_record_command(app, exit_code);
  add_replay_command(app, exit_code);
  add_demos_command(app, exit_code);
  add_tasks_command(app, exit_code);
  add_learn_command(app, exit_code);
  add_plan_command(app, exit_code);
  add_benchmark_command(app, exit_code);
  add_active_command(app, exit_code);
  add_compare_command(app, exit_code);
  add_experiment_command(app, exit_code);
  add_demo_command(app, exit_code);
  // Before any command's callback: no output may replace one of the command's inputs.
  app.parse_complete_callback([&app] { refuse_outputs_over_inputs(app); });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "sensei: error: " << e.what() << " (see 'sensei --help')\n";
    return kExitUsage;
  } catch (const engine::RenderError& e) {
    std::cerr << "sensei: error: rendering: " << e.what() << "\n";
    return kExitFailure;
  } catch (const OptionError& e) {
    // Reported under the flag of the command that ran, as an InputError naming it.
    const CLI::App* command = nullptr;
    for (const CLI::App* sub : app.get_subcommands()) command = sub;
    std::cerr << "sensei: error: "
              << engine::InputError(flag_for_option(command, e.option()), "", e.problem()).what()
              << "\n";
    return kExitBadInput;
  } catch (const engine::InputError& e) {
    std::cerr << "sensei: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const StoppedByPerson& e) {
    std::cerr << "sensei: " << e.what() << "\n";
    return kExitStopped;
  } catch (const std::bad_alloc&) {
    std::cerr << "sensei: error: out of memory\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "sensei: error: " << e.what() << "\n";
    return kExitFailure;
  }
  // What the command printed must have reached standard output (a full disk, a closed pipe).
  const std::string problem = standard_output_problem();
  if (!problem.empty()) {
    std::cerr << "sensei: error: standard output: " << problem << " (the output is incomplete)\n";
    return exit_code == kExitOk ? kExitFailure : exit_code;
  }
  return exit_code;
}

}  // namespace sensei::app::cli
