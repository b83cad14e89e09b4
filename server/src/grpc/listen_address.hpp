#pragma once
// fourpopd's --listen address (docs/service.md, "Running it" and "Security"): HOST:PORT, where
// HOST is a literal IPv4 address in dotted-quad form, a literal IPv6 address in brackets, or a
// host name, and PORT is decimal in 0..65535 (0: the kernel picks a free port). It is parsed here,
// before gRPC sees it, because gRPC 1.51 takes a missing port as 443 and a port above 65535
// modulo 65536 (":99999" binds 34463, ":65536" a random port).
//
// Loopback, which the daemon serves without a token, is decided on literal addresses only:
// 127.0.0.0/8 and ::1. A host name, "localhost" included, counts as off loopback: what it
// resolves to is not known when the rule is applied and may change before gRPC binds it (a name
// "127.example" that resolves to 0.0.0.0 would serve every interface).
#include <cstdint>
#include <string>
#include <string_view>

namespace fourpop::server {

inline constexpr unsigned kMaxListenPort = 65535;

struct ListenAddress {
  enum class Kind { ipv4, ipv6, name };
  std::string host;  // as given, without the brackets of an IPv6 literal
  Kind kind = Kind::name;
  std::uint16_t port = 0;  // 0: a free port, chosen at bind time
  // A literal address in 127.0.0.0/8 or ::1; never a host name.
  bool loopback() const;
};

// Throws std::invalid_argument saying what is wrong and what is allowed (a missing or empty port,
// a port outside 0..65535 or not decimal, a missing host, an IPv6 address without brackets, a
// host that is neither an address nor a host name). The address is quoted in the message, cut
// to its first bytes.
ListenAddress parse_listen_address(std::string_view listen);

// Why `address` (parsed from `listen`) may not be served without a token: the refusal a daemon
// without --auth-token-file gives for any address that is not literal loopback.
std::string token_required_refusal(std::string_view listen, const ListenAddress& address);

// True only for a literal loopback address with a valid port; false for a host name and for
// anything parse_listen_address refuses.
bool is_loopback_address(std::string_view listen);

}  // namespace fourpop::server
