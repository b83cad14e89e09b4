#include "grpc/listen_address.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <stdexcept>

namespace fourpop::server {
namespace {

constexpr std::size_t kShownBytes = 64;
constexpr std::size_t kMaxHostNameBytes = 253;  // RFC 1035 §2.3.4, without the final dot
constexpr std::string_view kPortRange = "the allowed range 0..65535 (0 picks a free port)";

// The address as the message quotes it: control and non-ASCII bytes as '?', the first bytes only.
std::string shown(std::string_view text) {
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < kShownBytes; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += c < 0x20 || c >= 0x7f ? '?' : static_cast<char>(c);
  }
  if (text.size() > kShownBytes) out += "...";
  return out + "'";
}

[[noreturn]] void refuse(std::string_view listen, const std::string& why) {
  throw std::invalid_argument(shown(listen) + ": " + why);
}

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}
bool is_letter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

std::uint16_t parse_port(std::string_view listen, std::string_view port) {
  if (port.empty())
    refuse(listen, "the port is missing (HOST:PORT, port in " + std::string(kPortRange) + ")");
  unsigned long value = 0;
  for (const char c : port) {
    if (!is_digit(c))
      refuse(listen,
             "port " + shown(port) + " is not a decimal number in " + std::string(kPortRange));
    value = value * 10 + static_cast<unsigned long>(c - '0');
    if (value > kMaxListenPort)
      refuse(listen, "port " + shown(port) + " is outside " + std::string(kPortRange));
  }
  return static_cast<std::uint16_t>(value);
}

// RFC 1123 host name: dot-separated labels of letters, digits and inner hyphens. The last label
// must start with a letter, so "127.1", "0x7f.1" or "2130706433" (which the resolver would read
// as shortened or hex IPv4 addresses) are not taken for names.
bool is_host_name(std::string_view host) {
  if (host.empty() || host.size() > kMaxHostNameBytes) return false;
  std::size_t label_start = 0;
  while (true) {
    const auto dot = host.find('.', label_start);
    const auto label = host.substr(
        label_start, dot == std::string_view::npos ? std::string_view::npos : dot - label_start);
    if (label.empty() || label.size() > 63 || label.front() == '-' || label.back() == '-')
      return false;
    for (const char c : label)
      if (!is_letter(c) && !is_digit(c) && c != '-') return false;
    if (dot == std::string_view::npos) return is_letter(label.front());
    label_start = dot + 1;
  }
}

}  // namespace

bool ListenAddress::loopback() const {
  if (kind == Kind::ipv4) {
    in_addr address{};
    return inet_pton(AF_INET, host.c_str(), &address) == 1 && (ntohl(address.s_addr) >> 24) == 127;
  }
  if (kind == Kind::ipv6) {
    in6_addr address{};
    return inet_pton(AF_INET6, host.c_str(), &address) == 1 && IN6_IS_ADDR_LOOPBACK(&address);
  }
  return false;
}

ListenAddress parse_listen_address(std::string_view listen) {
  ListenAddress address;
  std::string_view port;
  if (!listen.empty() && listen.front() == '[') {
    const auto close = listen.find(']');
    if (close == std::string_view::npos) refuse(listen, "the IPv6 address has no closing ']'");
    address.host = std::string(listen.substr(1, close - 1));
    address.kind = ListenAddress::Kind::ipv6;
    const auto rest = listen.substr(close + 1);
    if (rest.empty() || rest.front() != ':')
      refuse(listen, "the port is missing ([IPv6]:PORT, port in " + std::string(kPortRange) + ")");
    port = rest.substr(1);
    in6_addr parsed{};
    if (inet_pton(AF_INET6, address.host.c_str(), &parsed) != 1)
      refuse(listen, shown(address.host) + " is not an IPv6 address");
  } else {
    const auto colon = listen.rfind(':');
    if (colon == std::string_view::npos)
      refuse(listen, "the port is missing (HOST:PORT, port in " + std::string(kPortRange) + ")");
    address.host = std::string(listen.substr(0, colon));
    port = listen.substr(colon + 1);
    in_addr parsed{};
    if (address.host.empty())
      refuse(listen,
             "the host is missing (0.0.0.0 or [::] for every interface, 127.0.0.1 for this "
             "machine only)");
    if (address.host.find(':') != std::string::npos)
      refuse(listen, "an IPv6 address goes in brackets ([::1]:PORT)");
    if (inet_pton(AF_INET, address.host.c_str(), &parsed) == 1)
      address.kind = ListenAddress::Kind::ipv4;
    else if (is_host_name(address.host))
      address.kind = ListenAddress::Kind::name;
    else
      refuse(listen, "host " + shown(address.host) +
                         " is neither a dotted-quad IPv4 address, a bracketed IPv6 address nor a "
                         "host name");
  }
  address.port = parse_port(listen, port);
  return address;
}

std::string token_required_refusal(std::string_view listen, const ListenAddress& address) {
  return "refusing to listen on " + shown(listen) + " without --auth-token-file: " +
         (address.kind == ListenAddress::Kind::name
              ? std::string("a host name (localhost too) may resolve off loopback; only a literal "
                            "loopback address (127.0.0.0/8 or [::1]) is served without a token")
              : std::string("not a loopback address (127.0.0.0/8 or [::1])"));
}

bool is_loopback_address(std::string_view listen) {
  try {
    return parse_listen_address(listen).loopback();
  } catch (const std::invalid_argument&) {
    return false;
  }
}

}  // namespace fourpop::server
