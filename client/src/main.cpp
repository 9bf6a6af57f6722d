// seekctl: the command-line client of seekd.
#include <CLI/CLI.hpp>

#include "seekctl.hpp"

int main(int argc, char** argv) {
  CLI::App app{"seekctl: command-line client for the seekd object-search server"};
  seekd::client::Seekctl seekctl;
  seekctl.Register(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return seekctl.Run();
}
