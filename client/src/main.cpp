// fourpop: the command-line client (docs/design.md §6). Everything lives in the client library.
#include <unistd.h>

#include <iostream>

#include "cli.hpp"

int main(int argc, char** argv) {
  // Before any other thread exists, so every later thread inherits the blocked Ctrl-C.
  fourpop::client::Interrupts interrupts;
  return fourpop::client::run_cli(argc, argv, std::cout, std::cerr, isatty(STDOUT_FILENO) == 1,
                                  isatty(STDERR_FILENO) == 1, &interrupts);
}
