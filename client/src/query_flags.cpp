#include "query_flags.hpp"

#include <algorithm>
#include <cctype>

#include "exit_codes.hpp"
#include "numbers.hpp"

namespace fourpop::client {
namespace {

// A bound is a decimal number, or an infinity that reads as an open end: "-inf" for MIN,
// "inf"/"+inf" for MAX. NaN, hexadecimal and an infinity on the wrong end are refused.
enum class Bound { value, open, bad };

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

Bound parse_bound(const std::string& text, bool is_min, double& value, std::string& why) {
  const std::string l = lower(text);
  if (l == "inf" || l == "+inf" || l == "infinity" || l == "+infinity" || l == "-inf" ||
      l == "-infinity") {
    const bool negative = l.front() == '-';
    if (negative == is_min) return Bound::open;
    why = std::string(is_min ? "+inf" : "-inf") +
          " matches nothing (an open end is -inf for MIN, inf for MAX, or empty)";
    return Bound::bad;
  }
  if (l.find("nan") != std::string::npos) {
    why = "NaN is not a bound";
    return Bound::bad;
  }
  const auto parsed = parse_decimal(text, &why);
  if (!parsed) {
    why = "'" + shorten_for_message(text) + "' " + why;
    return Bound::bad;
  }
  value = *parsed;
  return Bound::value;
}

std::string enum_key(std::string text) {
  for (char& c : text)
    c = c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

template <class Enum, class Descriptor>
Enum parse_enum(const std::string& text, const char* what, const Descriptor* descriptor) {
  const auto* value = descriptor->FindValueByName(enum_key(text));
  if (value && value->number() != 0) return static_cast<Enum>(value->number());
  std::string allowed;
  for (int i = 0; i < descriptor->value_count(); ++i) {
    if (descriptor->value(i)->number() == 0) continue;
    if (!allowed.empty()) allowed += ", ";
    allowed += descriptor->value(i)->name();
  }
  throw CommandError(ExitCode::usage, std::string("unknown ") + what + " '" +
                                          shorten_for_message(text) + "' (allowed: " + allowed +
                                          ")");
}

}  // namespace

v1::RangeFilter parse_filter(const std::string& text) {
  const std::string shown = shorten_for_message(text, 200);
  const auto usage = [&] {
    return CommandError(ExitCode::usage,
                        "--filter '" + shown +
                            "' is not FIELD=MIN:MAX, FIELD=MIN:, FIELD=:MAX, FIELD=VALUE or "
                            "FIELD=true|false (e.g. velocity_mps=1:10, settled=true)");
  };
  const auto equals = text.find('=');
  if (equals == std::string::npos || equals == 0) throw usage();
  v1::RangeFilter filter;
  filter.set_field(text.substr(0, equals));
  const std::string field = shorten_for_message(filter.field());
  const auto bad_bound = [&](const char* end, const std::string& why) {
    return CommandError(ExitCode::usage, "--filter " + field + ": " + end + " " + why +
                                             " (decimal, e.g. velocity_mps=1:10; -inf/inf "
                                             "or an empty end for an open range)");
  };
  const std::string range = text.substr(equals + 1);
  const auto colon = range.find(':');
  double value = 0;
  std::string why;
  if (colon == std::string::npos) {
    // Flags (settled) are stored as 1/0: FIELD=true|false is FIELD=1|0.
    if (range == "true" || range == "false") {
      filter.set_min(range == "true" ? 1 : 0);
      filter.set_max(range == "true" ? 1 : 0);
      return filter;
    }
    if (range.empty()) throw usage();
    const std::string l = lower(range);
    if (l.find("inf") != std::string::npos || l.find("nan") != std::string::npos)
      throw bad_bound("VALUE", "'" + shorten_for_message(range) + "' is not a finite number");
    if (parse_bound(range, true, value, why) != Bound::value) throw bad_bound("VALUE", why);
    filter.set_min(value);
    filter.set_max(value);
    return filter;
  }
  const std::string low = range.substr(0, colon), high = range.substr(colon + 1);
  if (low.empty() && high.empty()) throw usage();
  if (high.find(':') != std::string::npos) throw usage();
  if (!low.empty()) {
    switch (parse_bound(low, true, value, why)) {
      case Bound::value:
        filter.set_min(value);
        break;
      case Bound::open:
        break;
      case Bound::bad:
        throw bad_bound("MIN", why);
    }
  }
  if (!high.empty()) {
    switch (parse_bound(high, false, value, why)) {
      case Bound::value:
        filter.set_max(value);
        break;
      case Bound::open:
        break;
      case Bound::bad:
        throw bad_bound("MAX", why);
    }
  }
  if (filter.has_min() && filter.has_max() && filter.min() > filter.max())
    throw CommandError(ExitCode::usage, "--filter '" + shown + "': MIN is above MAX");
  return filter;
}

v1::JobState parse_job_state(const std::string& text) {
  return parse_enum<v1::JobState>(text, "job state", v1::JobState_descriptor());
}
v1::BroadClass parse_broad_class(const std::string& text) {
  return parse_enum<v1::BroadClass>(text, "broad class", v1::BroadClass_descriptor());
}
v1::GuttlerType parse_guttler_type(const std::string& text) {
  return parse_enum<v1::GuttlerType>(text, "Güttler type", v1::GuttlerType_descriptor());
}

void add_query_flags(CLI::App& command, QueryFlags& flags) {
  command.add_option("--filter", flags.filters,
                     "FIELD=MIN:MAX inclusive range on a catalogue column, open ends allowed "
                     "(e.g. velocity_mps=1:10, largest_mass_kg=0.5:); repeatable");
  command
      .add_option("--class", flags.broad,
                  "broad class: STICKING, BOUNCING, FRAGMENTATION, UNRESOLVED (repeatable)")
      ->delimiter(',');
  command
      .add_option("--guttler", flags.guttler,
                  "Güttler type: S1_S3, S4, B1, B2, F1, F2, F3, STICKING_FRAGMENTATION_TRANSITION, "
                  "BOUNCING_FRAGMENTATION_TRANSITION (repeatable)")
      ->delimiter(',');
  command.add_option("--state", flags.states, "job states (default SUCCEEDED; repeatable)")
      ->delimiter(',');
  command.add_option("--order-by", flags.order_by,
                     "catalogue column to sort by (default submission order)");
  command.add_flag("--desc", flags.descending, "sort descending");
}

v1::QueryCatalogueRequest build_query(const QueryFlags& flags) {
  v1::QueryCatalogueRequest request;
  for (const auto& text : flags.filters) *request.add_filters() = parse_filter(text);
  for (const auto& text : flags.broad) request.add_broad(parse_broad_class(text));
  for (const auto& text : flags.guttler) request.add_guttler(parse_guttler_type(text));
  for (const auto& text : flags.states) request.add_states(parse_job_state(text));
  request.set_order_by(flags.order_by);
  request.set_descending(flags.descending);
  return request;
}

}  // namespace fourpop::client
