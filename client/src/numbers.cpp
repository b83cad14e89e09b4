#include "numbers.hpp"

#include <charconv>
#include <cmath>

#include "exit_codes.hpp"
#include "fourpop/error.hpp"

namespace fourpop::client {
namespace {

bool digit(char c) {
  return c >= '0' && c <= '9';
}

}  // namespace

bool is_decimal_number(std::string_view text) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < n && digit(text[i])) ++i, ++digits;
  if (i < n && text[i] == '.') {
    ++i;
    while (i < n && digit(text[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while (i < n && digit(text[i])) ++i, ++exponent_digits;
    if (exponent_digits == 0) return false;
  }
  return i == n;
}

std::optional<double> parse_decimal(std::string_view text, std::string* why) {
  const auto refuse = [&](const char* reason) -> std::optional<double> {
    if (why) *why = reason;
    return std::nullopt;
  };
  if (text.empty()) return refuse("is empty");
  if (!is_decimal_number(text)) return refuse("is not a decimal number");
  // from_chars takes no leading '+'.
  std::string_view digits = text.front() == '+' ? text.substr(1) : text;
  double value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value,
                                            std::chars_format::general);
  // Overflow (1e999) and underflow (1e-999) alike: the text does not denote a usable double.
  if (error == std::errc::result_out_of_range || !std::isfinite(value))
    return refuse("is out of the range of a double");
  if (error != std::errc() || end != digits.data() + digits.size())
    return refuse("is not a decimal number");
  return value;
}

std::string shorten_for_message(std::string_view text, std::size_t limit) {
  if (text.size() <= limit) return printable(text);
  std::size_t cut = limit;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return printable(text.substr(0, cut)) + "…(" + std::to_string(text.size()) + " bytes)";
}

double parse_decimal_or_throw(std::string_view text, const std::string& what) {
  std::string why;
  const auto value = parse_decimal(text, &why);
  if (!value)
    throw CommandError(ExitCode::usage, what + ": '" + shorten_for_message(text) + "' " + why +
                                            " (decimal, e.g. 2.5 or 1e-3)");
  return *value;
}

CLI::Validator decimal_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::string why;
        if (parse_decimal(text, &why)) return {};
        return "'" + shorten_for_message(text) + "' " + why + " (decimal, e.g. 2.5 or 1e-3)";
      },
      "DECIMAL");
}

CLI::Validator timeout_seconds() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto value = parse_decimal(text);
        if (value && *value >= kMinTimeoutS && *value <= kMaxTimeoutS) return {};
        return "'" + shorten_for_message(text) +
               "' is out of range: a timeout is in [0.001, 86400] s (a millisecond to a day)";
      },
      "SECONDS");
}

CLI::Validator checkpoint_interval_seconds() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto value = parse_decimal(text);
        if (value && *value >= kMinCheckpointIntervalS && *value <= kMaxCheckpointIntervalS)
          return {};
        return "'" + shorten_for_message(text) +
               "' is out of range: a checkpoint interval is in [1, 604800] s (a second to a week)";
      },
      "SECONDS");
}

CLI::Validator decimal_integer() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::size_t i = text.empty() || (text[0] != '+' && text[0] != '-') ? 0 : 1;
        const bool digits =
            i < text.size() && text.find_first_not_of("0123456789", i) == std::string::npos;
        if (digits) {
          // CLI11 converts with base 0: "010" would be 8. Leading zeros go, so it reads as 10.
          const std::size_t first = text.find_first_not_of('0', i);
          text.erase(i, (first == std::string::npos ? text.size() - 1 : first) - i);
          return {};
        }
        return "'" + shorten_for_message(text) + "' " +
               (text.empty() ? "is empty" : "is not a decimal integer") + " (e.g. 4)";
      },
      "INTEGER");
}

}  // namespace fourpop::client
