#pragma once
// What a bearer token may hold, checked by the CLI (client/src/connection.cpp) and the daemon
// (server/src/grpc/auth.cpp) before the token reaches gRPC metadata. gRPC 1.51 aborts the client
// process on a metadata value outside printable ASCII and prints the value, token and all; and it
// refuses a call whose headers pass its 8 KiB metadata limit with a status that reads like a
// server fault. A token is therefore printable ASCII (0x20-0x7E) and at most
// kMaxBearerTokenBytes long, which leaves the rest of the 8 KiB to the call's other headers.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace fourpop::api {

inline constexpr std::size_t kMaxBearerTokenBytes = 4096;

// nullopt for a usable token, otherwise why not: the kind of the first offending byte and its
// 1-based position, or the length and the limit. The text never contains the token or any of
// its bytes, so it can be printed and logged.
std::optional<std::string> bearer_token_problem(std::string_view token);

}  // namespace fourpop::api
