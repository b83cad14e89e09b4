// fourpopd: the collision job daemon (DESIGN.md §3). The service itself arrives with issue 5.
#include <CLI/CLI.hpp>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"fourpopd: the fourpop collision job daemon (gRPC service; not yet implemented)"};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::cerr << "fourpopd: the job service is not implemented in this build\n";
  return 1;
}
