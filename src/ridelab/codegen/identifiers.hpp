#pragma once
// The generated code's C prefix: a FIS name made a C identifier, and the check that a --name is
// one (C99's keywords, its reserved names, the generated file's own rl_ names, kMaxPrefix).
#include <string>
#include <string_view>

namespace ridelab::codegen {

/// The FIS name made a C identifier: letters, digits and '_' kept, others '_', a leading digit
/// prefixed with '_'; "fis" when nothing is left.
std::string c_identifier(std::string_view name);
/// True when `s` is a valid C identifier that is not a C keyword.
bool is_c_identifier(std::string_view s) noexcept;

}  // namespace ridelab::codegen
