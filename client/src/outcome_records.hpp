#pragma once
// Outcome records from a JSONL file as `fourpop export --format jsonl` writes it (one protobuf
// JSON fourpop.v1.Outcome a line): what `predict --from` and `report --from` read locally.
#include <string>
#include <vector>

#include "fourpop/v1/collision.pb.h"

namespace fourpop::client {

// Every record of `path` (blank lines skipped; fields a newer fourpop wrote are ignored). Throws
// CommandError(usage) naming `flag`, the file and the line when a line is not an outcome record.
std::vector<v1::Outcome> read_outcome_records(const std::string& path, const std::string& flag);

}  // namespace fourpop::client
