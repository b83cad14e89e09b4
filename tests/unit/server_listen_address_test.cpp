// fourpopd's --listen address (server/src/grpc/listen_address.hpp): the port is decimal in
// 0..65535 and required (gRPC would bind 443 for a missing one and wrap 99999 to 34463), and only
// a literal loopback address counts as loopback for the no-token rule: a host name, however it
// starts, does not.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "grpc/listen_address.hpp"

namespace fourpop::server {
namespace {

// The message parse_listen_address refuses `listen` with ("" when it accepts it).
std::string refusal(const std::string& listen) {
  try {
    parse_listen_address(listen);
    return {};
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
}

TEST(ListenAddress, LiteralAddressesAndHostNamesWithTheirPorts) {
  const auto v4 = parse_listen_address("127.0.0.1:50051");
  EXPECT_EQ(v4.kind, ListenAddress::Kind::ipv4);
  EXPECT_EQ(v4.host, "127.0.0.1");
  EXPECT_EQ(v4.port, 50051);
  const auto v6 = parse_listen_address("[::1]:1");
  EXPECT_EQ(v6.kind, ListenAddress::Kind::ipv6);
  EXPECT_EQ(v6.host, "::1");
  EXPECT_EQ(v6.port, 1);
  const auto name = parse_listen_address("fourpop.example.org:65535");
  EXPECT_EQ(name.kind, ListenAddress::Kind::name);
  EXPECT_EQ(name.port, 65535);
  EXPECT_EQ(parse_listen_address("0.0.0.0:0").port, 0);  // 0: a free port (docs/service.md)
  EXPECT_EQ(parse_listen_address("[::]:443").kind, ListenAddress::Kind::ipv6);
}

TEST(ListenAddress, APortOutsideTheRangeMissingOrNotDecimalIsRefusedNamingTheRange) {
  for (const char* listen :
       {"127.0.0.1:99999", "127.0.0.1:65536", "0.0.0.0:4294967297", "127.0.0.1",
        "127.0.0.1:", "[::1]", "[::1]:", "[::1]50051", "127.0.0.1:-1", "127.0.0.1:+80",
        "127.0.0.1: 80", "127.0.0.1:0x50", "127.0.0.1:80a", "localhost", "localhost:https"}) {
    const std::string why = refusal(listen);
    EXPECT_NE(why.find("0..65535"), std::string::npos) << listen << ": " << why;
    EXPECT_NE(why.find("port"), std::string::npos) << listen << ": " << why;
  }
  EXPECT_NE(refusal("127.0.0.1:99999").find("port '99999' is outside the allowed range 0..65535"),
            std::string::npos)
      << refusal("127.0.0.1:99999");
  EXPECT_NE(refusal("127.0.0.1").find("the port is missing"), std::string::npos);
}

TEST(ListenAddress, AMissingOrMalformedHostIsRefused) {
  EXPECT_NE(refusal(":50051").find("the host is missing"), std::string::npos);
  EXPECT_NE(refusal("::1:50051").find("in brackets"), std::string::npos);
  EXPECT_NE(refusal("[::1:50051").find("no closing ']'"), std::string::npos);
  EXPECT_NE(refusal("[not-v6]:50051").find("not an IPv6 address"), std::string::npos);
  for (const char* listen :
       {"127.1:50051", "0x7f.0.0.1:50051", "2130706433:50051", "127.0.0.01:50051", "bad_name:50051",
        "-x.example:1", "a..b:1", "unix:/tmp/socket", "ipv4:127.0.0.1:50051", "host name:1"})
    EXPECT_FALSE(refusal(listen).empty()) << listen << " was accepted";
  // A long or unprintable address is quoted by its first printable bytes only.
  const std::string long_host(10'000, 'a');
  EXPECT_LT(refusal(long_host + ":1").size(), 400u);
  EXPECT_EQ(refusal("\x01\x02:1").find('\x01'), std::string::npos);
}

TEST(ListenAddress, OnlyLiteralLoopbackAddressesAreLoopback) {
  for (const char* listen : {"127.0.0.1:50051", "127.0.0.1:0", "127.1.2.3:9", "127.255.255.255:9",
                             "[::1]:50051", "[0:0:0:0:0:0:0:1]:5"})
    EXPECT_TRUE(is_loopback_address(listen)) << listen;
  // A host name is never loopback here, whatever it looks like: it could resolve to 0.0.0.0.
  for (const char* listen :
       {"127.example.org:50051", "127.0.0.1.nip.io:50051", "127.anything:1", "localhost:50051",
        "localhost.localdomain:1", "0.0.0.0:50051", "[::]:50051", "10.0.0.1:50051", "128.0.0.1:1",
        "[::ffff:127.0.0.1]:1", "[::2]:1",
        // refused by the parser, so not loopback either
        "127.0.0.1", "127.0.0.1:99999", "127.1:1", ":50051"})
    EXPECT_FALSE(is_loopback_address(listen)) << listen;
}

TEST(ListenAddress, TheNoTokenRefusalSaysWhyAHostNameNeedsAToken) {
  const std::string name =
      token_required_refusal("localhost:50051", parse_listen_address("localhost:50051"));
  EXPECT_NE(name.find("without --auth-token-file"), std::string::npos) << name;
  EXPECT_NE(name.find("literal loopback address"), std::string::npos) << name;
  const std::string any = token_required_refusal("0.0.0.0:1", parse_listen_address("0.0.0.0:1"));
  EXPECT_NE(any.find("not a loopback address"), std::string::npos) << any;
}

}  // namespace
}  // namespace fourpop::server
