#include "query_flags.hpp"

#include <algorithm>
#include <cctype>

#include "exit_codes.hpp"

namespace fourpop::client {
namespace {

bool parse_bound(const std::string& text, double& value) {
  std::size_t used = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == text.size();
}

std::string enum_key(std::string text) {
  for (char& c : text) c = c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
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
  throw CommandError(ExitCode::usage,
                     std::string("unknown ") + what + " '" + text + "' (allowed: " + allowed + ")");
}

}  // namespace

v1::RangeFilter parse_filter(const std::string& text) {
  const auto usage = [&] {
    return CommandError(ExitCode::usage,
                        "--filter '" + text +
                            "' is not FIELD=MIN:MAX, FIELD=MIN:, FIELD=:MAX, FIELD=VALUE or FIELD=true|false "
                            "(e.g. velocity_mps=1:10, settled=true)");
  };
  const auto equals = text.find('=');
  if (equals == std::string::npos || equals == 0) throw usage();
  v1::RangeFilter filter;
  filter.set_field(text.substr(0, equals));
  const std::string range = text.substr(equals + 1);
  const auto colon = range.find(':');
  double value = 0;
  if (colon == std::string::npos) {
    // Flags (settled) are stored as 1/0: FIELD=true|false is FIELD=1|0.
    if (range == "true" || range == "false") {
      filter.set_min(range == "true" ? 1 : 0);
      filter.set_max(range == "true" ? 1 : 0);
      return filter;
    }
    if (!parse_bound(range, value)) throw usage();
    filter.set_min(value);
    filter.set_max(value);
    return filter;
  }
  const std::string low = range.substr(0, colon), high = range.substr(colon + 1);
  if (low.empty() && high.empty()) throw usage();
  if (!low.empty()) {
    if (!parse_bound(low, value)) throw usage();
    filter.set_min(value);
  }
  if (!high.empty()) {
    if (!parse_bound(high, value)) throw usage();
    filter.set_max(value);
  }
  if (filter.has_min() && filter.has_max() && filter.min() > filter.max())
    throw CommandError(ExitCode::usage, "--filter '" + text + "': MIN is above MAX");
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
  command.add_option("--class", flags.broad, "broad class: STICKING, BOUNCING, FRAGMENTATION, UNRESOLVED (repeatable)")
      ->delimiter(',');
  command.add_option("--guttler", flags.guttler,
                     "Güttler type: S1_S3, S4, B1, B2, F1, F2, F3, STICKING_FRAGMENTATION_TRANSITION, "
                     "BOUNCING_FRAGMENTATION_TRANSITION (repeatable)")
      ->delimiter(',');
  command.add_option("--state", flags.states, "job states (default SUCCEEDED; repeatable)")
      ->delimiter(',');
  command.add_option("--order-by", flags.order_by, "catalogue column to sort by (default submission order)");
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
