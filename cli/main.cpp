// granwave: record and analyse how a point force travels through a dense 2D granular packing.
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "cli/commands.h"
#include "cli/common.h"
#include "granwave_version.h"
#include "sim/errors.h"
#include "sim/interrupt.h"

int main(int argc, char** argv) {
  CLI::App app{"granwave " GRANWAVE_VERSION " (" GRANWAVE_GIT_HASH "): stress response of 2D granular packings"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "granwave " GRANWAVE_VERSION " (" GRANWAVE_GIT_HASH ")");
  granwave::cli::register_prepare(app);
  granwave::cli::register_run(app);
  granwave::cli::register_analyze(app);
  granwave::cli::register_render(app);
  granwave::cli::register_figures(app);
  granwave::cli::register_elastic(app);
  granwave::cli::register_green(app);
  granwave::cli::register_info(app);
  granwave::cli::remember_command_line(argc, argv);
  granwave::install_interrupt_handler();
  try {
    // CLI11 would say only "A subcommand is required": name the word and the commands.
    if (argc > 1 && argv[1][0] != '-') {
      std::string names;
      bool known = false;
      for (const auto* c : app.get_subcommands([](const CLI::App*) { return true; })) {
        known |= c->get_name() == argv[1];
        names += (names.empty() ? "" : ", ") + c->get_name();
      }
      if (!known) throw granwave::InputError("unknown command '" + std::string(argv[1]) + "'; the commands are " + names);
    }
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : granwave::exit_code::bad_input;
  } catch (const granwave::InputError& e) {
    std::fprintf(stderr, "granwave: error: %s\n", e.what());
    return granwave::exit_code::bad_input;
  } catch (const granwave::NumericalError& e) {
    std::fprintf(stderr, "granwave: numerical failure: %s\n", e.what());
    return granwave::exit_code::numerical_failure;
  } catch (const granwave::IoError& e) {
    std::fprintf(stderr, "granwave: I/O error: %s\n", e.what());
    return granwave::exit_code::io_error;
  } catch (const std::filesystem::filesystem_error& e) {  // names the path(s) and the cause
    std::fprintf(stderr, "granwave: I/O error: %s\n", e.what());
    return granwave::exit_code::io_error;
  } catch (const granwave::Interrupted&) {
    std::fprintf(stderr, "granwave: interrupted; files closed\n");
    return granwave::exit_code::interrupted;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granwave: internal error: %s\n", e.what());
    return 1;
  }
  return granwave::exit_code::ok;
}
