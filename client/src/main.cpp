// fourpop: the command-line client (DESIGN.md §3). Commands arrive with issues 4 and 5.
#include <CLI/CLI.hpp>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"fourpop: run porous-aggregate collisions and query their catalogue"};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::cerr << "fourpop: no commands are implemented in this build\n";
  return 1;
}
