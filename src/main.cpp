// The primgrasp program: subcommands in command_*.cpp. Every error a user can cause ends in
// one line on stderr and exit status 2; a bug (anything else thrown) in exit status 1.
#include <pcl/console/print.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <primgrasp/objects/error.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  // PCL's readers and filters print their own diagnostics; the user gets primgrasp's one line.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  CLI::App app{"primgrasp: from a tabletop point cloud to ranked grasps"};
  app.set_version_flag("--version", std::string("primgrasp ") + PRIMGRASP_VERSION);
  app.require_subcommand(1);
  primgrasp::cli::add_info_command(app);
  primgrasp::cli::add_hand_command(app);
  primgrasp::cli::add_render_command(app);
  primgrasp::cli::add_extract_command(app);
  primgrasp::cli::add_plan_commands(app);
  primgrasp::cli::add_trial_command(app);
  primgrasp::cli::add_batch_commands(app);
  primgrasp::cli::add_view_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command's chosen status (batch --strict), already reported
  } catch (const CLI::ParseError& e) {
    std::cerr << "primgrasp: " << e.what() << '\n';
    return 2;
  } catch (const primgrasp::InputError& e) {
    std::cerr << "primgrasp: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "primgrasp: internal error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
