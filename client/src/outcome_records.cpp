#include "outcome_records.hpp"

#include <google/protobuf/util/json_util.h>

#include <fstream>

#include "exit_codes.hpp"

namespace fourpop::client {

std::vector<v1::Outcome> read_outcome_records(const std::string& path, const std::string& flag) {
  std::ifstream file(path);
  if (!file) throw CommandError(ExitCode::usage, flag + ": cannot read '" + path + "'");
  std::vector<v1::Outcome> outcomes;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = true;  // records written by a newer fourpop still read
  std::string line;
  for (std::size_t number = 1; std::getline(file, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    v1::Outcome outcome;
    const auto status = google::protobuf::util::JsonStringToMessage(line, &outcome, options);
    if (!status.ok())
      throw CommandError(ExitCode::usage, flag + ": '" + path + "' line " + std::to_string(number) +
                                              " is not an outcome record (export --format jsonl "
                                              "writes them): " +
                                              std::string(status.message()));
    outcomes.push_back(std::move(outcome));
  }
  return outcomes;
}

}  // namespace fourpop::client
