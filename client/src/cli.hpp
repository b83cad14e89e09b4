#pragma once
// The whole `fourpop` command line as a function, so tests can run it in-process.
#include <iosfwd>

#include "interrupts.hpp"

namespace fourpop::client {

// Parses argv, runs the chosen command and returns the process exit code (exit_codes.hpp).
// Data goes to `out`, messages and progress to `err`; the tty flags choose live progress bars.
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
            bool out_is_tty = false, bool err_is_tty = false, Interrupts* interrupts = nullptr);

}  // namespace fourpop::client
