#pragma once
// Catalogue query flags shared by `query` and `export`: --filter FIELD=MIN:MAX, --class,
// --guttler, --state, --order-by, --desc.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "fourpop/v1/service.pb.h"

namespace fourpop::client {

// "velocity_mps=1:10" (inclusive), "kappa=:1.5" / "kappa=0.5:" (open end), "velocity_mps=5"
// (exactly 5). Throws CommandError(usage) naming the accepted forms.
v1::RangeFilter parse_filter(const std::string& text);

// Case-insensitive names of the proto enums; "-" reads as "_" (s1-s3 = S1_S3). Each throws
// CommandError(usage) listing the allowed names.
v1::JobState parse_job_state(const std::string& text);
v1::BroadClass parse_broad_class(const std::string& text);
v1::GuttlerType parse_guttler_type(const std::string& text);

struct QueryFlags {
  std::vector<std::string> filters;
  std::vector<std::string> broad;
  std::vector<std::string> guttler;
  std::vector<std::string> states;
  std::string order_by;
  bool descending = false;
};

void add_query_flags(CLI::App& command, QueryFlags& flags);

// The request (without paging) that the flags describe.
v1::QueryCatalogueRequest build_query(const QueryFlags& flags);

}  // namespace fourpop::client
