// jamscale: simulate sheared frictionless soft spheres near jamming and fit
// critical scaling to the results.
#include <CLI/CLI.hpp>
#include <glog/logging.h>

#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "mpi_farm.h"
#include "simulation.h"
#include "version.h"

int main(int argc, char** argv) {
  using namespace jamscale;
  cli::set_command_line(argc, argv);
  // Ceres logs through glog; jamscale reports what matters (rank deficiency,
  // failed fits) itself, in one line.
  FLAGS_minloglevel = 3;
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  cli::MpiFarm farm(&argc, &argv);  // MPI_Init only when started by mpirun
  cli::set_farm(&farm);
  std::signal(SIGXFSZ, SIG_IGN);    // a file-size limit makes writes fail, not the process die
  CLI::App app{
      "jamscale " JAMSCALE_VERSION
      ": sheared frictionless soft spheres near the jamming transition (Otsuki & Hayakawa, PRE 2009).\n"
      "Units: particle mass m = 1, largest diameter sigma_0 = 1, spring constant k = 1 (epsilon = 1 "
      "for the LJ law);\ntime in sqrt(m sigma_0^(1-Delta) / k) (sqrt(m sigma_0^2 / epsilon) for LJ)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("jamscale " JAMSCALE_VERSION " (" JAMSCALE_GIT_COMMIT ")"));
  cli::add_simulate(app);
  cli::add_collide(app);
  cli::add_bench(app);
  cli::add_blocking(app);
  cli::add_generate(app);
  cli::add_fit(app);
  cli::add_pipeline(app);
  cli::add_scenes(app);
  cli::add_report(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "jamscale: error: %s (see jamscale --help)\n", cli::printable(e.what()).c_str());
    return e.get_exit_code() ? e.get_exit_code() : 2;
  } catch (const cli::InvalidValue& e) {
    std::fprintf(stderr, "jamscale: error: %s\n", cli::printable(e.what()).c_str());
    return 2;
  } catch (const BlowUp& e) {
    std::fprintf(stderr, "jamscale: error: %s\n", cli::printable(e.what()).c_str());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "jamscale: error: %s\n", cli::printable(e.what()).c_str());
    return 1;
  }
  return 0;
}
