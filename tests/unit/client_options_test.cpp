// The CLI's mapping of flags to requests: spec flags -> CollisionSpec, --filter -> RangeFilter,
// enum names, and every exit code (gRPC status codes and CLI11 parse errors).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "connection.hpp"
#include "exit_codes.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "health_check.hpp"
#include "query_flags.hpp"
#include "spec_flags.hpp"
#include "support/temp_dir.hpp"

namespace fourpop::client {
namespace {

// Parses `args` with the spec flags of one subcommand, as the CLI does.
v1::CollisionSpec spec_from_args(std::vector<std::string> args) {
  CLI::App app{"test"};
  SpecFlags flags;
  add_spec_flags(app, flags);
  std::vector<const char*> argv{"test"};
  for (const auto& a : args) argv.push_back(a.c_str());
  app.parse(int(argv.size()), argv.data());
  return build_spec(flags);
}

struct CliResult {
  int code;
  std::string out, err;
};

CliResult run(std::vector<std::string> args) {
  std::vector<const char*> argv{"fourpop"};
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = run_cli(int(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

TEST(ClientSpecFlags, EveryFlagSetsItsField) {
  const auto spec = spec_from_args({"--target-radius",     "0.1",
                                    "--projectile-radius", "0.06",
                                    "--target-phi",        "0.4",
                                    "--projectile-phi",    "0.3",
                                    "--velocity",          "17.5",
                                    "--impact-parameter",  "0.02",
                                    "--spacing",           "0.005",
                                    "--end-time",          "0.8",
                                    "--material",          "sio2-geretshauser2010",
                                    "--material-override", "bulk_modulus_rbd_pa=5000"});
  EXPECT_EQ(spec.target().radius_m(), 0.1);
  EXPECT_EQ(spec.projectile().radius_m(), 0.06);
  EXPECT_EQ(spec.target().filling_factor(), 0.4);
  EXPECT_EQ(spec.projectile().filling_factor(), 0.3);
  EXPECT_EQ(spec.velocity_mps(), 17.5);
  EXPECT_EQ(spec.impact_parameter_m(), 0.02);
  EXPECT_EQ(spec.lattice_spacing_m(), 0.005);
  EXPECT_EQ(spec.end_time_s(), 0.8);
  EXPECT_EQ(spec.material().preset(), "sio2-geretshauser2010");
  ASSERT_EQ(spec.material().overrides().count("bulk_modulus_rbd_pa"), 1u);
  EXPECT_EQ(spec.material().overrides().at("bulk_modulus_rbd_pa"), 5000.0);
}

TEST(ClientSpecFlags, WithoutSpecFileFillingFactorsAndSpacingTakeTheReferenceDefaults) {
  const auto spec = spec_from_args({"--velocity", "1"});
  EXPECT_EQ(spec.target().filling_factor(), kReferenceFillingFactor);
  EXPECT_EQ(spec.projectile().filling_factor(), kReferenceFillingFactor);
  EXPECT_EQ(spec.lattice_spacing_m(), kDefaultLatticeSpacing_m);
  EXPECT_EQ(spec.velocity_mps(), 1.0);
  EXPECT_EQ(spec.target().radius_m(), 0.0);  // left for validation to refuse by name
}

TEST(ClientSpecFlags, FlagsOverrideTheSpecFileAndKeepTheRest) {
  const testing::TempDir dir;
  const auto path = dir.path() / "spec.json";
  {
    std::ofstream file(path);
    file << R"({"target": {"radius_m": 0.10, "filling_factor": 0.35},
                "projectile": {"radius_m": 0.06, "filling_factor": 0.35},
                "velocity_mps": 17.5, "impact_parameter_m": 0.0,
                "lattice_spacing_m": 0.0026, "end_time_s": 0.8})";
  }
  const auto spec =
      spec_from_args({"--spec", path.string(), "--velocity", "5", "--target-phi", "0.5"});
  EXPECT_EQ(spec.velocity_mps(), 5.0);
  EXPECT_EQ(spec.target().filling_factor(), 0.5);
  EXPECT_EQ(spec.target().radius_m(), 0.10);
  EXPECT_EQ(spec.projectile().radius_m(), 0.06);
  EXPECT_EQ(spec.projectile().filling_factor(), 0.35);
  EXPECT_EQ(spec.lattice_spacing_m(), 0.0026);
  EXPECT_EQ(spec.end_time_s(), 0.8);
}

TEST(ClientSpecFlags, MalformedMaterialOverrideIsAUsageError) {
  for (const char* bad :
       {"bulk_modulus_rbd_pa", "=5", "bulk_modulus_rbd_pa=five", "bulk_modulus_rbd_pa=5x"}) {
    try {
      spec_from_args({"--material-override", bad});
      FAIL() << bad;
    } catch (const CommandError& e) {
      EXPECT_EQ(e.code(), ExitCode::usage) << bad;
    }
  }
}

TEST(ClientFilter, ClosedOpenAndExactRanges) {
  auto f = parse_filter("velocity_mps=1:10");
  EXPECT_EQ(f.field(), "velocity_mps");
  ASSERT_TRUE(f.has_min() && f.has_max());
  EXPECT_EQ(f.min(), 1.0);
  EXPECT_EQ(f.max(), 10.0);

  f = parse_filter("kappa=:1.5");
  EXPECT_FALSE(f.has_min());
  ASSERT_TRUE(f.has_max());
  EXPECT_EQ(f.max(), 1.5);

  f = parse_filter("largest_mass_kg=0.5:");
  ASSERT_TRUE(f.has_min());
  EXPECT_FALSE(f.has_max());
  EXPECT_EQ(f.min(), 0.5);

  f = parse_filter("velocity_mps=5");
  ASSERT_TRUE(f.has_min() && f.has_max());
  EXPECT_EQ(f.min(), 5.0);
  EXPECT_EQ(f.max(), 5.0);

  f = parse_filter("impact_parameter_m=-1e-3:2.5e-2");
  EXPECT_EQ(f.min(), -1e-3);
  EXPECT_EQ(f.max(), 2.5e-2);

  // Flags are stored as 1/0: settled=true is the exact value 1.
  f = parse_filter("settled=true");
  EXPECT_EQ(f.field(), "settled");
  ASSERT_TRUE(f.has_min() && f.has_max());
  EXPECT_EQ(f.min(), 1.0);
  EXPECT_EQ(f.max(), 1.0);
  f = parse_filter("settled=false");
  EXPECT_EQ(f.min(), 0.0);
  EXPECT_EQ(f.max(), 0.0);
}

TEST(ClientFilter, MalformedFiltersAreUsageErrors) {
  for (const char* bad :
       {"velocity_mps", "=1:2", "velocity_mps=", "velocity_mps=:", "velocity_mps=a:b",
        "velocity_mps=1:2:3", "velocity_mps=3:1", "velocity_mps=1x:2"}) {
    try {
      parse_filter(bad);
      FAIL() << bad;
    } catch (const CommandError& e) {
      EXPECT_EQ(e.code(), ExitCode::usage) << bad;
      EXPECT_NE(std::string(e.what()).find("velocity_mps"), std::string::npos) << e.what();
    }
  }
}

TEST(ClientFilter, EnumNamesAreCaseInsensitive) {
  EXPECT_EQ(parse_job_state("succeeded"), v1::SUCCEEDED);
  EXPECT_EQ(parse_broad_class("Fragmentation"), v1::FRAGMENTATION);
  EXPECT_EQ(parse_guttler_type("s1-s3"), v1::S1_S3);
  EXPECT_EQ(parse_guttler_type("F2"), v1::F2);
  try {
    parse_broad_class("splat");
    FAIL();
  } catch (const CommandError& e) {
    EXPECT_EQ(e.code(), ExitCode::usage);
    EXPECT_NE(std::string(e.what()).find("BOUNCING"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_job_state("job_state_unspecified"), CommandError);
}

TEST(ClientFilter, QueryFlagsBuildTheRequest) {
  CLI::App app{"test"};
  QueryFlags flags;
  add_query_flags(app, flags);
  const char* argv[] = {
      "test",      "--filter",          "velocity_mps=1:10", "--filter", "kappa=:2",
      "--class",   "sticking,bouncing", "--guttler",         "F1",       "--state",
      "succeeded", "--order-by",        "largest_mass_kg",   "--desc"};
  app.parse(int(std::size(argv)), argv);
  const auto request = build_query(flags);
  ASSERT_EQ(request.filters_size(), 2);
  EXPECT_EQ(request.filters(1).field(), "kappa");
  ASSERT_EQ(request.broad_size(), 2);
  EXPECT_EQ(request.broad(0), v1::STICKING);
  EXPECT_EQ(request.broad(1), v1::BOUNCING);
  ASSERT_EQ(request.guttler_size(), 1);
  EXPECT_EQ(request.guttler(0), v1::F1);
  ASSERT_EQ(request.states_size(), 1);
  EXPECT_EQ(request.states(0), v1::SUCCEEDED);
  EXPECT_EQ(request.order_by(), "largest_mass_kg");
  EXPECT_TRUE(request.descending());
}

TEST(ClientExitCodes, GrpcStatusCodes) {
  using grpc::StatusCode;
  EXPECT_EQ(exit_code_for(StatusCode::OK), ExitCode::ok);
  EXPECT_EQ(exit_code_for(StatusCode::INVALID_ARGUMENT), ExitCode::usage);
  EXPECT_EQ(exit_code_for(StatusCode::NOT_FOUND), ExitCode::not_found);
  EXPECT_EQ(exit_code_for(StatusCode::UNAUTHENTICATED), ExitCode::unauthenticated);
  EXPECT_EQ(exit_code_for(StatusCode::PERMISSION_DENIED), ExitCode::unauthenticated);
  EXPECT_EQ(exit_code_for(StatusCode::UNAVAILABLE), ExitCode::unavailable);
  EXPECT_EQ(exit_code_for(StatusCode::DEADLINE_EXCEEDED), ExitCode::unavailable);
  EXPECT_EQ(exit_code_for(StatusCode::CANCELLED), ExitCode::cancelled);
  for (auto code : {StatusCode::FAILED_PRECONDITION, StatusCode::RESOURCE_EXHAUSTED,
                    StatusCode::INTERNAL, StatusCode::UNKNOWN, StatusCode::UNIMPLEMENTED,
                    StatusCode::ALREADY_EXISTS, StatusCode::ABORTED})
    EXPECT_EQ(exit_code_for(code), ExitCode::failure) << int(code);
  EXPECT_EQ(as_int(ExitCode::cancelled), 6);
  EXPECT_EQ(as_int(ExitCode::unavailable), 5);
}

TEST(ClientExitCodes, ParseErrorsBecomeUsage) {
  EXPECT_EQ(exit_code_for_parse_error(0), ExitCode::ok);  // --help
  EXPECT_EQ(exit_code_for_parse_error(105), ExitCode::usage);
  EXPECT_EQ(exit_code_for_parse_error(106), ExitCode::usage);
}

TEST(ClientExitCodes, UnavailableMessageNamesTheAddress) {
  const auto message =
      describe_status(grpc::Status(grpc::StatusCode::UNAVAILABLE, "connection refused"),
                      "127.0.0.1:1", "listing jobs", 10);
  EXPECT_EQ(message, "cannot reach fourpopd at 127.0.0.1:1: connection refused");
  const auto late = describe_status(grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "late"),
                                    "h:2", "listing jobs", 3);
  EXPECT_NE(late.find("cannot reach fourpopd at h:2"), std::string::npos);
  EXPECT_NE(late.find("3 s"), std::string::npos);
}

TEST(ClientExitCodes, CommandLineMistakesExitTwo) {
  EXPECT_EQ(run({}).code, 2);              // no command
  EXPECT_EQ(run({"frobnicate"}).code, 2);  // unknown command (ExtrasError)
  EXPECT_EQ(run({"status"}).code, 2);      // missing JOB (RequiredError)
  EXPECT_EQ(run({"list", "--no-such-flag"}).code, 2);
  EXPECT_EQ(run({"--format", "yaml", "list"}).code, 2);  // not an allowed format
  EXPECT_EQ(run({"run", "--velocity", "fast"}).code, 2);
  const auto help = run({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("submit"), std::string::npos);
}

TEST(ClientExitCodes, InvalidRunSpecExitsTwoNamingTheField) {
  const auto result =
      run({"run", "--target-radius", "0.03", "--projectile-radius", "0.015", "--velocity", "1",
           "--spacing", "0.005", "--end-time", "0.002", "--target-phi", "0.9"});
  EXPECT_EQ(result.code, 2);
  EXPECT_NE(result.err.find("target.filling_factor"), std::string::npos) << result.err;
  // The material's range, not a fixed declaration's: φ ≥ φ_max was once refused as outside
  // "(0, 0.58)", which said nothing of φ_min.
  EXPECT_NE(result.err.find("allowed range [0.12, 0.58)"), std::string::npos) << result.err;
}

TEST(ClientExitCodes, UnreadableTokenFileIsAUsageError) {
  ConnectionOptions options;
  options.token_file = "/nonexistent/fourpop-token";
  try {
    resolve_token(options);
    FAIL();
  } catch (const CommandError& e) {
    EXPECT_EQ(e.code(), ExitCode::usage);
  }
  const testing::TempDir dir;
  const auto path = dir.path() / "token";
  {
    std::ofstream file(path);
    file << "  s3cret \nsecond line\n";
  }
  options.token_file = path.string();
  EXPECT_EQ(resolve_token(options), "s3cret");
  options.token = "explicit";
  EXPECT_EQ(resolve_token(options), "explicit");
}

TEST(ClientHealth, WireFormatOfTheHealthMessages) {
  EXPECT_EQ(encode_health_request(""), "");
  EXPECT_EQ(encode_health_request("ab"), std::string("\x0A\x02"
                                                     "ab",
                                                     4));
  EXPECT_EQ(decode_health_response(""), ServingStatus::unknown);
  EXPECT_EQ(decode_health_response(std::string("\x08\x01", 2)), ServingStatus::serving);
  EXPECT_EQ(decode_health_response(std::string("\x08\x02", 2)), ServingStatus::not_serving);
  EXPECT_EQ(decode_health_response(std::string("\x08", 1)), std::nullopt);
  EXPECT_EQ(decode_health_response(std::string("\x08\x09", 2)), std::nullopt);
}

}  // namespace
}  // namespace fourpop::client
