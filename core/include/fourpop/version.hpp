#pragma once
// The code version recorded in every outcome's provenance ("0.1.0+<git describe>"), so a
// catalogue row names the code that made it. Defined in a source generated at configure time,
// so a new commit recompiles one file, not everything that includes a core header.
namespace fourpop {
const char* code_version() noexcept;
}
