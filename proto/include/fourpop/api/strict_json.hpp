#pragma once
// A strict pre-check of spec JSON before protobuf's JSON parser maps it: protobuf
// 3.21 accepts a trailing comma and duplicate keys (the last silently wins), and for a bare NaN
// or 1e999 it reports a parser excerpt instead of the field. This checker reads RFC 8259 JSON
// and refuses, naming the key path and the line and column:
//   - anything that is not JSON (trailing commas, bare NaN/Infinity, hex, comments, ...);
//   - a key given twice in one object (for message objects "radiusM" and "radius_m" are the same
//     field, as protobuf's JSON names make them);
//   - a number that does not fit a double (1e999);
//   - nesting deeper than kMaxJsonDepth;
//   - with a schema (the message the document maps to), a quoted number for a numeric field:
//     protobuf reads "0x10", "0X1p3" or "+2" there as 16, 8 and 2. Only a 64-bit integer may be
//     quoted (protobuf's own JSON form for it), and then only as a plain decimal.
#include <cstddef>
#include <string_view>

namespace google::protobuf {
class Descriptor;
}

namespace fourpop::api {

inline constexpr std::size_t kMaxJsonDepth = 32;

// Throws SpecError(field, "line L, column C: ...") where field is the key path ("target.radius_m",
// "material.overrides.NAME", "spec" at the top level). Keys and text shown are shortened.
void check_strict_json(std::string_view json, const google::protobuf::Descriptor* schema = nullptr);

}  // namespace fourpop::api
