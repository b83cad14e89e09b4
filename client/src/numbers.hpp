#pragma once
// Numbers on the command line: decimal floating point only, i.e.
// [+-]digits[.digits][(e|E)[+-]digits] (".5" and "5." too). Hexadecimal ("0x10"), "inf", "nan",
// an empty string and trailing characters are refused naming the flag; so is a value that does
// not fit a double (1e999).
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace fourpop::client {

// True when `text` has the decimal grammar above (says nothing about range).
bool is_decimal_number(std::string_view text);

// The finite double `text` denotes, or nullopt with `why` set ("is empty", "is not a decimal
// number", "is out of the range of a double").
std::optional<double> parse_decimal(std::string_view text, std::string* why = nullptr);

// parse_decimal or CommandError(usage): "<what>: '<text>' <why> (decimal, e.g. 2.5 or 1e-3)".
// Long input is shown shortened.
double parse_decimal_or_throw(std::string_view text, const std::string& what);

// A CLI11 check for options that hold doubles (or lists of them): refuses what parse_decimal
// refuses, before CLI11's own conversion (which would read "0x10" as 16 and ignore "").
CLI::Validator decimal_number();

// The same for integer options: [+-]digits only, leading zeros dropped. CLI11 would read "0x10"
// as 16, "010" as 8 and ignore an empty value. Attach with ->transform (it rewrites "010").
CLI::Validator decimal_integer();

// The range of --timeout, s: a millisecond to a day. Beyond about 9.2e15 s the deadline
// overflows the clock and every call failed at once; a day is longer than any unary call takes.
inline constexpr double kMinTimeoutS = 0.001;
inline constexpr double kMaxTimeoutS = 86400.0;
// A CLI11 check (after decimal_number) that a timeout is in [kMinTimeoutS, kMaxTimeoutS].
CLI::Validator timeout_seconds();

// The range of `run --checkpoint-interval`, s: a second to a week.
inline constexpr double kMinCheckpointIntervalS = 1.0;
inline constexpr double kMaxCheckpointIntervalS = 604800.0;
// A CLI11 check (after decimal_number) that an interval is in [kMinCheckpointIntervalS,
// kMaxCheckpointIntervalS].
CLI::Validator checkpoint_interval_seconds();

// `text` cut to at most `limit` bytes (on a UTF-8 boundary) with "…" and the full size appended
// when cut: for echoing user input in messages without echoing megabytes.
std::string shorten_for_message(std::string_view text, std::size_t limit = 64);

}  // namespace fourpop::client
