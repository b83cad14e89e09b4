// Spec JSON and spec validation at their edges: trailing commas, duplicate keys, bare NaN and 1e999
// are refused naming the key, line and column; an explicit lattice spacing of 0 is refused while
// an unset one takes the default; names echoed in errors are capped.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fourpop/api/convert.hpp"
#include "fourpop/api/strict_json.hpp"
#include "fourpop/error.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "grpc/collision_service.hpp"
#include "support/fixtures.hpp"

namespace fourpop::api {
namespace {

const std::string kBody = R"("target": {"radius_m": 0.03, "filling_factor": 0.35},
 "projectile": {"radius_m": 0.015, "filling_factor": 0.35},
 "end_time_s": 0.002)";

// The SpecError spec_from_json raises for `json`, or a failure when it accepts it.
SpecError refusal(const std::string& json) {
  try {
    spec_from_json(json);
  } catch (const SpecError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << json;
  return SpecError("none", "accepted");
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(SpecJson, ValidSpecsStillParse) {
  const auto spec = spec_from_json("{" + kBody + R"(, "velocity_mps": 1.5,
      "material": {"overrides": {"bulk_modulus_rbd_pa": 4500}}, "numerics": {"kernel": "wendland_c2"}})");
  EXPECT_EQ(spec.velocity_mps(), 1.5);
  EXPECT_EQ(spec.material().overrides().at("bulk_modulus_rbd_pa"), 4500);
  EXPECT_NO_THROW(spec_from_json("{}"));
  EXPECT_NO_THROW(spec_from_json(" {\"velocityMps\": 2, \"target\": {\"radiusM\": 1e-2}}\n"));
  EXPECT_NO_THROW(spec_from_json(R"({"velocity_mps": 1e-999, "end_time_s": -0.0})"));
  EXPECT_NO_THROW(spec_from_json(R"({"material": {"preset": "sio2-geretshauser2010\u0000x"}})"));
}

// Found by the spec JSON fuzzer: "-0e9" read as -0.0 but its printed form "-0" as +0.0, so the
// spec changed on a round trip (and had two canonical identities).
TEST(SpecJson, NegativeZeroReadsAsZeroSoTheRoundTripIsExact) {
  for (const char* json : {R"({"velocity_mps": -0e9})", R"({"velocity_mps": -0.0})",
                           R"({"material": {"overrides": {"bulk_modulus_rbd_pa": -0.0}}})",
                           R"({"target": {"angular_velocity_radps": {"x": -0.0}}})"}) {
    const auto spec = spec_from_json(json);
    const auto again = spec_from_json(to_json(spec, false));
    EXPECT_EQ(spec.SerializeAsString(), again.SerializeAsString()) << json;
    EXPECT_FALSE(std::signbit(spec.velocity_mps())) << json;
  }
}

TEST(SpecJson, TrailingCommasAreRefused) {
  auto e = refusal(R"({"velocity_mps": 1,})");
  EXPECT_TRUE(contains(e.what(), "trailing comma")) << e.what();
  e = refusal(R"({"target": {"radius_m": 0.03,}})");
  EXPECT_TRUE(contains(e.what(), "trailing comma")) << e.what();
  EXPECT_EQ(e.field(), "target");
  e = refusal(R"({"grid": [1, 2,]})");
  EXPECT_TRUE(contains(e.what(), "trailing comma")) << e.what();
}

TEST(SpecJson, DuplicateKeysAreRefusedNamingTheKey) {
  auto e = refusal("{" + kBody + ",\n \"velocity_mps\": 1,\n \"velocity_mps\": 20}");
  EXPECT_EQ(e.field(), "velocity_mps");
  EXPECT_TRUE(contains(e.what(), "duplicate key 'velocity_mps'")) << e.what();
  EXPECT_TRUE(contains(e.what(), "line 5, column 2")) << e.what();
  // protobuf reads both JSON names of a field: that is a duplicate too.
  e = refusal(R"({"target": {"radius_m": 0.03, "radiusM": 1}})");
  EXPECT_EQ(e.field(), "target.radius_m");
  // Map keys are compared as they are.
  e = refusal(
      R"({"material": {"overrides": {"bulk_modulus_rbd_pa": 1, "bulk_modulus_rbd_pa": 2}}})");
  EXPECT_EQ(e.field(), "material.overrides.bulk_modulus_rbd_pa");
  e = refusal(R"({"velocity_mps": 1, "velocity_\u006dps": 2})");
  EXPECT_EQ(e.field(), "velocity_mps");
}

TEST(SpecJson, BareNanInfinityAndHugeNumbersNameTheField) {
  for (const char* value :
       {"NaN", "Infinity", "-Infinity", "1e999", "-1e999", "0x10", "+1", "01"}) {
    const std::string json = "{" + kBody + ",\n \"velocity_mps\": " + value + "}";
    const auto e = refusal(json);
    EXPECT_EQ(e.field(), "velocity_mps") << value << ": " << e.what();
    EXPECT_TRUE(contains(e.what(), "line 4, column 18")) << value << ": " << e.what();
  }
  const auto e = refusal(R"({"target": {"angular_velocity_radps": {"x": 1e400}}})");
  EXPECT_EQ(e.field(), "target.angular_velocity_radps.x");
  EXPECT_TRUE(contains(e.what(), "out of the range of a double")) << e.what();
}

// protobuf's JSON parser reads a quoted number for a numeric field, hex and a '+' included:
// "0x10" ran at 16 m/s. A quoted number is a wrong type, refused naming the field, in messages,
// in the overrides map and in nested messages alike; strings and enum names stay quoted.
TEST(SpecJson, QuotedNumbersAreRefusedNamingTheField) {
  for (const char* value : {"\"0x10\"", "\"0X1p3\"", "\"+2\"", "\"2\"", "\"1e1\"", "\"NaN\""}) {
    const std::string json = "{" + kBody + ",\n \"velocity_mps\": " + value + "}";
    const auto e = refusal(json);
    EXPECT_EQ(e.field(), "velocity_mps") << value << ": " << e.what();
    EXPECT_TRUE(contains(e.what(), "line 4, column 18")) << value << ": " << e.what();
    EXPECT_TRUE(contains(e.what(), "a number, not a string")) << value << ": " << e.what();
  }
  auto e = refusal(R"({"target": {"radius_m": "0.03"}})");
  EXPECT_EQ(e.field(), "target.radius_m") << e.what();
  e = refusal(R"({"target": {"angularVelocityRadps": {"x": "1"}}})");
  EXPECT_EQ(e.field(), "target.angular_velocity_radps.x") << e.what();
  e = refusal(R"({"material": {"overrides": {"bulk_modulus_rbd_pa": "1e6"}}})");
  EXPECT_EQ(e.field(), "material.overrides.bulk_modulus_rbd_pa") << e.what();
  e = refusal(R"({"numerics": {"threads": "2"}})");
  EXPECT_EQ(e.field(), "numerics.threads") << e.what();
  // Text fields keep their strings.
  EXPECT_NO_THROW(
      spec_from_json(R"({"material": {"preset": "sio2-geretshauser2010"}, )" + kBody + "}"));
}

TEST(SpecJson, MalformedDocumentsAreRefusedWithoutCrashing) {
  for (const char* bad :
       {"", "{", "}", "[", "{\"a\"", "{\"a\":", "{\"a\":1", "{\"a\" 1}", "{a:1}", "{\"a\":1}}",
        "{\"a\":\"\\x\"}", "{\"a\":\"\n\"}", "{\"a\":tru}", "{'a':1}", "{\"a\":1} // comment",
        "{\"a\":\"\\u12\"}", "{\"a\":1.}", "{\"a\":1e}", "{\"a\":-}"}) {
    EXPECT_THROW(spec_from_json(bad), SpecError) << bad;
  }
  const std::string deep = std::string(100, '[') + std::string(100, ']');
  const auto e = refusal("{\"a\":" + deep + "}");
  EXPECT_TRUE(contains(e.what(), "deeper than")) << e.what();
}

TEST(SpecJson, LongKeysAndValuesAreShownShortened) {
  const std::string key(20000, 'k');
  const auto e = refusal("{\"" + key + "\": 1, \"" + key + "\": 2}");
  EXPECT_LT(std::string(e.what()).size(), 300u) << std::string(e.what()).size();
}

TEST(SpecLatticeSpacing, ExplicitZeroIsRefusedAndUnsetTakesTheDefault) {
  const auto zero = spec_from_json("{" + kBody + R"(, "velocity_mps": 1, "lattice_spacing_m": 0})");
  EXPECT_TRUE(zero.has_lattice_spacing_m());
  try {
    validate_spec(from_proto(zero));
    FAIL() << "lattice_spacing_m = 0 was accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.field(), "lattice_spacing_m");
    EXPECT_TRUE(contains(e.what(), "allowed range")) << e.what();
  }
  const auto unset = spec_from_json("{" + kBody + R"(, "velocity_mps": 1})");
  EXPECT_FALSE(unset.has_lattice_spacing_m());
  EXPECT_EQ(from_proto(unset).lattice_spacing_m, 0.0026);
  // The wire format is unchanged: an old client's unset (or 0, which proto3 never sent) field
  // reads as unset.
  v1::CollisionSpec old_client;
  old_client.set_velocity_mps(1);
  v1::CollisionSpec received;
  ASSERT_TRUE(received.ParseFromString(old_client.SerializeAsString()));
  EXPECT_FALSE(received.has_lattice_spacing_m());
}

TEST(SpecNames, LongPresetOverrideAndKernelNamesAreRefusedWithAShortMessage) {
  CollisionSpec spec = testing::tiny_spec();
  spec.material.preset = std::string(20000, 'p');
  try {
    validate_spec(spec);
    FAIL();
  } catch (const SpecError& e) {
    EXPECT_EQ(e.field(), "material.preset");
    EXPECT_LT(std::string(e.what()).size(), 200u);
    EXPECT_TRUE(contains(e.what(), "20000 bytes")) << e.what();
  }
  spec = testing::tiny_spec();
  spec.material.overrides[std::string(20000, 'o')] = 1.0;
  try {
    validate_spec(spec);
    FAIL();
  } catch (const SpecError& e) {
    EXPECT_EQ(e.field(), "material.overrides");
    EXPECT_LT(std::string(e.what()).size(), 200u);
  }
  v1::CollisionSpec message = to_proto(testing::tiny_spec());
  message.mutable_numerics()->set_kernel(std::string(20000, 'w'));
  try {
    from_proto(message);
    FAIL();
  } catch (const SpecError& e) {
    EXPECT_EQ(e.field(), "numerics.kernel");
    EXPECT_LT(std::string(e.what()).size(), 200u);
  }
}

TEST(SpecNames, ErrorMessagesSentToClientsAreBounded) {
  const std::string long_message = "material.preset: " + std::string(50000, 'x');
  const std::string bounded = server::bounded_error_message(long_message);
  EXPECT_LE(bounded.size(), server::kMaxErrorMessageBytes);
  EXPECT_EQ(bounded.rfind("material.preset: ", 0), 0u);
  EXPECT_TRUE(contains(bounded, std::to_string(long_message.size()) + " bytes")) << bounded;
  EXPECT_EQ(server::bounded_error_message("short"), "short");
}

}  // namespace
}  // namespace fourpop::api
