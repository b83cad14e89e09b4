#pragma once
// What every subcommand gets: the global options, the output streams and Ctrl-C handling.
#include <iosfwd>
#include <optional>
#include <string>

#include "connection.hpp"
#include "interrupts.hpp"
#include "output.hpp"

namespace fourpop::client {

struct Streams {
  std::ostream& out;  // data
  std::ostream& err;  // messages and progress
  bool out_is_tty = false;
  bool err_is_tty = false;
};

struct Context {
  ConnectionOptions connection;
  std::string format_name;  // --format as given; empty = the command's default
  Streams streams;
  Interrupts* interrupts = nullptr;  // null in tests that never signal

  // --format, or `fallback` when it was not given.
  Format format(Format fallback = Format::table) const;
};

}  // namespace fourpop::client
