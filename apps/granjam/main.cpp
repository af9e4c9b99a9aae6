// granjam: jammed packings of frictional grains. One executable, one subcommand per job.
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "openmp_spin.hpp"
#include "stop_signals.hpp"
#include "granjam/util/errors.hpp"

namespace {

/// CLI11 answers a mistyped subcommand ("granjam pakc") with "A subcommand is required"; name it
/// and the subcommands there are instead.
void require_known_subcommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return;
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->get_name() == argv[1]) return;
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  throw CLI::ParseError(std::string("unknown subcommand '") + argv[1] + "' (" + names + ")", CLI::ExitCodes::ExtrasError);
}

}  // namespace

int main(int argc, char** argv) {
  granjam::cli::adopt_shared_machine_openmp_spin(argv);
  CLI::App app{"granjam " GRANJAM_VERSION ": jammed packings of frictional grains (DEM, Hertz-Mindlin-Coulomb)"};
  app.set_version_flag("--version", GRANJAM_VERSION);
  app.require_subcommand(1);
  granjam::cli::register_simulate(app);
  granjam::cli::register_impact(app);
  granjam::cli::register_bench(app);
  granjam::cli::register_export(app);
  granjam::cli::register_pack(app);
  granjam::cli::register_info(app);
  granjam::cli::register_analyze(app);
  granjam::cli::register_reproduce(app);
  granjam::cli::register_sweep(app);
  granjam::cli::register_theory(app);
  granjam::cli::register_import(app);
  try {
    require_known_subcommand(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "granjam: error: " << e.what() << '\n';
    return 2;
  } catch (const granjam::InputError& e) {
    // An input path that is empty is the parameter of its own error: show it as ''.
    std::cerr << "granjam: error: " << (e.parameter().empty() ? "''" : e.parameter()) << ": " << e.what() << '\n';
    return 2;
  } catch (const granjam::BlowUpError& e) {
    std::cerr << "granjam: " << e.what() << '\n';
    return 3;
  } catch (const granjam::NotConvergedError& e) {
    std::cerr << "granjam: " << e.what() << '\n';
    return 4;
  } catch (const granjam::cli::StoppedBySignal& e) {
    std::cerr << "granjam: " << e.what() << '\n';
    return 128 + e.signal();  // the shell's code of a process ended by that signal
  } catch (const granjam::IntegrityError& e) {
    std::cerr << "granjam: " << e.what() << '\n';
    return 5;
  } catch (const std::exception& e) {
    std::cerr << "granjam: internal error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
