// What a bearer token may hold (fourpop/api/bearer_token.hpp), the rule the CLI and the daemon
// both apply before a token reaches gRPC metadata: printable ASCII of at most 4096 bytes, and a
// refusal that says why without showing the token.
#include <gtest/gtest.h>

#include <string>

#include "fourpop/api/bearer_token.hpp"

namespace fourpop::api {
namespace {

const std::string kSecret = "s3cret-Token_value";

TEST(BearerToken, PrintableAsciiUpToTheLimitIsAccepted) {
  EXPECT_EQ(bearer_token_problem(kSecret), std::nullopt);
  EXPECT_EQ(bearer_token_problem("abc+/=~-._ with inner space"), std::nullopt);
  EXPECT_EQ(bearer_token_problem(std::string(kMaxBearerTokenBytes, 'x')), std::nullopt);
  std::string every_printable;
  for (char c = 0x20; c <= 0x7E; ++c) every_printable += c;
  EXPECT_EQ(bearer_token_problem(every_printable), std::nullopt);
}

TEST(BearerToken, ABytegRpcCannotCarryIsRefusedNamingItsKindAndPositionButNotTheToken) {
  const struct {
    std::string token;
    const char* says;
  } cases[] = {
      {"\xEF\xBB\xBF" + kSecret, "UTF-8 byte-order mark"},
      {kSecret + "\t" + kSecret, "a tab at byte 19"},
      {kSecret + std::string(1, '\0') + kSecret, "a NUL byte at byte 19"},
      {kSecret + "\x01", "a control byte at byte 19"},
      {kSecret + "\x7F", "a control byte at byte 19"},
      {kSecret + "\r" + kSecret, "a line break at byte 19"},
      {"caf\xC3\xA9" + kSecret, "a non-ASCII byte at byte 4"},
  };
  for (const auto& c : cases) {
    const auto problem = bearer_token_problem(c.token);
    ASSERT_TRUE(problem.has_value()) << c.says;
    EXPECT_NE(problem->find(c.says), std::string::npos) << *problem;
    EXPECT_NE(problem->find("printable ASCII (0x20-0x7E)"), std::string::npos) << *problem;
    EXPECT_EQ(problem->find(kSecret), std::string::npos) << *problem;
    EXPECT_EQ(problem->find("s3cret"), std::string::npos) << *problem;
    for (const char byte : *problem)
      EXPECT_TRUE(byte >= 0x20 && byte <= 0x7E) << "unprintable byte in the message: " << *problem;
  }
}

TEST(BearerToken, ATokenAboveTheLimitIsRefusedNamingItsLengthAndTheLimit) {
  const std::string token(kMaxBearerTokenBytes + 1, 'x');
  const auto problem = bearer_token_problem(token);
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("4097 bytes"), std::string::npos) << *problem;
  EXPECT_NE(problem->find("at most 4096 bytes"), std::string::npos) << *problem;
  EXPECT_EQ(problem->find("xxxxxxxx"), std::string::npos) << *problem;
  EXPECT_TRUE(bearer_token_problem(std::string(20'000, 'y')).has_value());
}

}  // namespace
}  // namespace fourpop::api
