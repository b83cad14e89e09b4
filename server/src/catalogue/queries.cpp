// Queries of the catalogue: the column whitelist (from the outcome column table,
// fourpop/api/outcome_columns.hpp, plus the job columns and the paper's names), opaque page
// tokens, and the two paginated reads, ListJobs and QueryCatalogue.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <variant>

#include "catalogue/catalogue.hpp"
#include "catalogue/jobs.hpp"
#include "fourpop/api/outcome_columns.hpp"

namespace fourpop::catalogue {
namespace {

constexpr std::uint32_t kDefaultPageSize = 50;
constexpr std::uint32_t kMaxPageSize = 1000;

// Binds are text or numbers: kept in order with their kind.
using Value = std::variant<double, std::int64_t, std::string>;

using ColumnMap = std::map<std::string, std::string, std::less<>>;

// --- the query whitelist: API field name -> SQL column. Only these strings ever reach SQL text.
// The outcome record's queryable columns come from the outcome column table: numbers, counts and
// flags filter and sort, text columns (class, stop reason) only sort.
const char* table_alias(api::ColumnHome home) {
  return home == api::ColumnHome::specs ? "s." : "o.";
}

const ColumnMap& filter_columns() {
  static const auto* columns = [] {
    auto* map = new ColumnMap{
        // the job's own columns
        {"priority", "j.priority"},
        {"attempts", "j.attempts"},
        // the paper's names for the population masses
        {"m1", "o.largest_mass_kg"},
        {"m2", "o.second_mass_kg"},
        {"m_pw", "o.power_law_mass_kg"},
        {"m_sr", "o.sub_resolution_mass_kg"},
    };
    // settled filters as 1 settled, 0 not (the CLI reads settled=true|false).
    for (const api::OutcomeColumn& column : api::outcome_columns())
      if (!column.query_name.empty() && column.kind != api::ColumnKind::text &&
          column.home != api::ColumnHome::none)
        (*map)[column.query_name] = table_alias(column.home) + column.name;
    return map;
  }();
  return *columns;
}

const ColumnMap& sort_columns() {
  static const auto* columns = [] {
    auto* map = new ColumnMap(filter_columns());
    for (const api::OutcomeColumn& column : api::outcome_columns())
      if (!column.query_name.empty() && column.kind == api::ColumnKind::text &&
          column.home != api::ColumnHome::none)
        (*map)[column.query_name] = table_alias(column.home) + column.name;
    (*map)["created_at"] = "j.seq";
    (*map)["state"] = "j.state";
    (*map)["id"] = "j.id";
    (*map)["class"] = "o.broad_class";
    return map;
  }();
  return *columns;
}

// --- opaque page tokens: the offset plus a fingerprint of the query they belong to, so a token
// cannot be replayed against a different query.
std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t hash = 1469598103934665603ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

std::string make_page_token(std::uint64_t fingerprint, std::uint64_t offset) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "p1.%016" PRIx64 ".%" PRIx64, fingerprint,
                static_cast<std::uint64_t>(offset ^ (fingerprint & 0xffffffffull)));
  return buffer;
}

std::uint64_t parse_page_token(const std::string& token, std::uint64_t fingerprint) {
  if (token.empty()) return 0;
  std::uint64_t found = 0, masked = 0;
  char tail = 0;
  if (std::sscanf(token.c_str(), "p1.%16" SCNx64 ".%" SCNx64 "%c", &found, &masked, &tail) != 2 ||
      token.size() < 20)
    throw server::InvalidArgument("page_token", "not a page token of this query");
  if (found != fingerprint)
    throw server::InvalidArgument("page_token", "the token belongs to a different query");
  return masked ^ (fingerprint & 0xffffffffull);
}

std::uint32_t effective_page_size(std::uint32_t requested) {
  if (requested == 0) return kDefaultPageSize;
  if (requested > kMaxPageSize)
    throw server::InvalidArgument("page_size", "must be in [0, 1000] (0 = default 50)");
  return requested;
}

std::string state_list_sql(const std::vector<JobState>& states, std::vector<std::string>& binds) {
  std::string sql = "(";
  for (std::size_t i = 0; i < states.size(); ++i) {
    sql += i ? ", ?" : "?";
    binds.emplace_back(server::job_state_name(states[i]));
  }
  return sql + ")";
}

}  // namespace

std::vector<std::string> filterable_fields() {
  std::vector<std::string> names;
  for (const auto& [name, column] : filter_columns()) names.push_back(name);
  return names;
}

std::vector<std::string> sortable_fields() {
  std::vector<std::string> names;
  for (const auto& [name, column] : sort_columns()) names.push_back(name);
  return names;
}

ListJobsResult Catalogue::list_jobs(const ListJobsQuery& query) {
  const std::uint32_t page_size = effective_page_size(query.page_size);
  std::vector<std::string> binds;
  std::string where = " WHERE 1";
  std::ostringstream fingerprint_text;
  fingerprint_text << "list|" << query.sweep_id << "|";
  if (!query.states.empty()) {
    where += " AND j.state IN " + state_list_sql(query.states, binds);
    for (auto state : query.states) fingerprint_text << server::job_state_name(state) << ",";
  }
  std::string from = " FROM jobs j JOIN specs s ON s.id = j.spec_id";
  if (!query.sweep_id.empty()) {
    where += " AND j.id IN (SELECT job_id FROM sweep_jobs WHERE sweep_id = ?)";
    binds.push_back(query.sweep_id);
  }
  const std::uint64_t fingerprint = fnv1a(fingerprint_text.str());
  const std::uint64_t offset = parse_page_token(query.page_token, fingerprint);

  ReaderLease reader(*this);
  auto select = reader->prepare("SELECT " + job_column_list() + from + where +
                                " ORDER BY j.seq LIMIT ? OFFSET ?");
  int index = 1;
  for (const auto& value : binds) select.bind(index++, value);
  select.bind(index++, static_cast<std::int64_t>(page_size) + 1);
  select.bind(index++, static_cast<std::int64_t>(offset));
  ListJobsResult result;
  while (select.step()) result.jobs.push_back(read_job(select));
  if (result.jobs.size() > page_size) {
    result.jobs.pop_back();
    result.next_page_token = make_page_token(fingerprint, offset + page_size);
  }
  return result;
}

CatalogueResult Catalogue::query(const CatalogueQuery& query) {
  const std::uint32_t page_size = effective_page_size(query.page_size);
  // Each bound is one more AND in the WHERE clause and each name one more bound variable: about
  // 1,000 filters exceed SQLite's expression depth (an INTERNAL error), so the request is capped.
  const auto cap = [](const char* field, std::size_t given, std::size_t limit, const char* what) {
    if (given > limit)
      throw server::InvalidArgument(field, "at most " + std::to_string(limit) + " " + what +
                                               " per query (got " + std::to_string(given) + ")");
  };
  cap("filters", query.ranges.size(), kMaxQueryFilters, "filters");
  cap("broad", query.broad.size(), kMaxQueryNames, "broad classes");
  cap("guttler", query.guttler.size(), kMaxQueryNames, "Güttler types");
  cap("states", query.states.size(), kMaxQueryNames, "states");
  std::ostringstream fingerprint_text;
  fingerprint_text.precision(17);
  fingerprint_text << "query|";
  std::string where = " WHERE 1";
  std::vector<Value> binds;
  for (std::size_t i = 0; i < query.ranges.size(); ++i) {
    const auto& range = query.ranges[i];
    const auto column = filter_columns().find(range.field);
    if (column == filter_columns().end())
      throw server::InvalidArgument(
          "filters[" + std::to_string(i) + "].field",
          "'" + range.field +
              "' is not a filterable column (e.g. velocity_mps, largest_mass_kg, kappa)");
    // A bound is bound as a double; SQLite would take NaN or ±inf as NULL and match nothing
    //. NaN is refused; -inf for min and +inf for max are open ends; +inf for min or
    // -inf for max can match nothing and are refused as well.
    const double min = range.min.value_or(0.0), max = range.max.value_or(0.0);
    const auto refuse = [&](const char* end, const char* why) {
      return server::InvalidArgument("filters[" + std::to_string(i) + "]." + end,
                                     std::string(why) + " (filter on '" + range.field + "')");
    };
    if (range.min && std::isnan(min)) throw refuse("min", "NaN is not a bound");
    if (range.max && std::isnan(max)) throw refuse("max", "NaN is not a bound");
    if (range.min && std::isinf(min) && min > 0)
      throw refuse("min", "+inf matches nothing; leave min unset for an open end");
    if (range.max && std::isinf(max) && max < 0)
      throw refuse("max", "-inf matches nothing; leave max unset for an open end");
    const bool has_min = range.min && std::isfinite(min), has_max = range.max && std::isfinite(max);
    fingerprint_text << range.field << "[";
    if (has_min) {
      where += " AND " + column->second + " >= ?";
      binds.emplace_back(min);
      fingerprint_text << min;
    }
    fingerprint_text << ",";
    if (has_max) {
      where += " AND " + column->second + " <= ?";
      binds.emplace_back(max);
      fingerprint_text << max;
    }
    fingerprint_text << "]";
  }
  auto add_names = [&](const std::vector<std::string>& names, const char* column) {
    if (names.empty()) return;
    where += std::string(" AND ") + column + " IN (";
    for (std::size_t i = 0; i < names.size(); ++i) {
      where += i ? ", ?" : "?";
      binds.emplace_back(names[i]);
      fingerprint_text << names[i] << ",";
    }
    where += ")";
    fingerprint_text << "|";
  };
  add_names(query.broad, "o.broad_class");
  add_names(query.guttler, "o.guttler_type");
  std::vector<std::string> state_names;
  for (auto state :
       query.states.empty() ? std::vector<JobState>{JobState::succeeded} : query.states)
    state_names.emplace_back(server::job_state_name(state));
  add_names(state_names, "j.state");

  std::string order = " ORDER BY ";
  if (!query.order_by.empty()) {
    const auto column = sort_columns().find(query.order_by);
    if (column == sort_columns().end())
      throw server::InvalidArgument("order_by",
                                    "'" + query.order_by + "' is not a sortable column");
    order += column->second + (query.descending ? " DESC, " : " ASC, ");
  }
  order += query.descending && query.order_by.empty() ? "j.seq DESC" : "j.seq ASC";
  fingerprint_text << "|" << query.order_by << "|" << query.descending;

  const std::uint64_t fingerprint = fnv1a(fingerprint_text.str());
  const std::uint64_t offset = parse_page_token(query.page_token, fingerprint);
  const std::string from =
      " FROM jobs j JOIN specs s ON s.id = j.spec_id LEFT JOIN outcomes o ON o.job_id = j.id";

  ReaderLease reader(*this);
  ReadTransaction snapshot(*reader);  // the count and the page come from the same state
  auto bind_all = [&](Statement& statement) {
    int index = 1;
    for (const auto& value : binds)
      std::visit([&](const auto& v) { statement.bind(index++, v); }, value);
    return index;
  };
  CatalogueResult result;
  {
    auto count = reader->prepare("SELECT count(*)" + from + where);
    bind_all(count);
    count.step();
    result.total = static_cast<std::uint64_t>(count.column_int(0));
  }
  auto select = reader->prepare("SELECT " + job_column_list() + ", o.outcome_json" + from + where +
                                order + " LIMIT ? OFFSET ?");
  int index = bind_all(select);
  select.bind(index++, static_cast<std::int64_t>(page_size) + 1);
  select.bind(index++, static_cast<std::int64_t>(offset));
  while (select.step()) {
    CatalogueEntry entry{read_job(select), select.column_text(kJobColumnCount)};
    result.entries.push_back(std::move(entry));
  }
  if (result.entries.size() > page_size) {
    result.entries.pop_back();
    result.next_page_token = make_page_token(fingerprint, offset + page_size);
  }
  return result;
}

}  // namespace fourpop::catalogue
