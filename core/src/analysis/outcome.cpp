#include "fourpop/analysis/outcome.hpp"

namespace fourpop {

// The names are the proto enum value names (proto/fourpop/v1/collision.proto).
const char* broad_class_name(BroadClass c) {
  switch (c) {
    case BroadClass::unspecified:
      return "BROAD_CLASS_UNSPECIFIED";
    case BroadClass::sticking:
      return "STICKING";
    case BroadClass::bouncing:
      return "BOUNCING";
    case BroadClass::fragmentation:
      return "FRAGMENTATION";
    case BroadClass::unresolved:
      return "UNRESOLVED";
  }
  return "BROAD_CLASS_UNSPECIFIED";
}

const char* guttler_type_name(GuttlerType t) {
  switch (t) {
    case GuttlerType::unspecified:
      return "GUTTLER_TYPE_UNSPECIFIED";
    case GuttlerType::s1_s3:
      return "S1_S3";
    case GuttlerType::s4:
      return "S4";
    case GuttlerType::b1:
      return "B1";
    case GuttlerType::b2:
      return "B2";
    case GuttlerType::f1:
      return "F1";
    case GuttlerType::f2:
      return "F2";
    case GuttlerType::f3:
      return "F3";
    case GuttlerType::sticking_fragmentation_transition:
      return "STICKING_FRAGMENTATION_TRANSITION";
    case GuttlerType::bouncing_fragmentation_transition:
      return "BOUNCING_FRAGMENTATION_TRANSITION";
  }
  return "GUTTLER_TYPE_UNSPECIFIED";
}

}  // namespace fourpop
