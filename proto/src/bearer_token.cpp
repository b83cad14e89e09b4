#include "fourpop/api/bearer_token.hpp"

namespace fourpop::api {
namespace {

constexpr std::string_view kUtf8ByteOrderMark = "\xEF\xBB\xBF";

// The kind of a byte that is not printable ASCII, in words a user can act on.
const char* kind_of(unsigned char byte) {
  if (byte == '\t') return "a tab";
  if (byte == '\r' || byte == '\n') return "a line break";
  if (byte == 0) return "a NUL byte";
  if (byte < 0x20 || byte == 0x7F) return "a control byte";
  return "a non-ASCII byte";
}

}  // namespace

std::optional<std::string> bearer_token_problem(std::string_view token) {
  const std::string rule = "a token is printable ASCII (0x20-0x7E) of at most " +
                           std::to_string(kMaxBearerTokenBytes) + " bytes";
  if (token.size() > kMaxBearerTokenBytes)
    return "the token is " + std::to_string(token.size()) + " bytes long; " + rule +
           " (gRPC's metadata limit is 8 KiB for all headers of a call)";
  if (token.substr(0, kUtf8ByteOrderMark.size()) == kUtf8ByteOrderMark)
    return "the token starts with a UTF-8 byte-order mark (save the file as plain ASCII); " + rule;
  for (std::size_t i = 0; i < token.size(); ++i) {
    const auto byte = static_cast<unsigned char>(token[i]);
    if (byte < 0x20 || byte > 0x7E)
      return "the token holds " + std::string(kind_of(byte)) + " at byte " + std::to_string(i + 1) +
             "; " + rule;
  }
  return std::nullopt;
}

}  // namespace fourpop::api
