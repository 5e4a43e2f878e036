// Output helpers shared by the subcommands: JSON values for the math types, and
// fixed-width numbers for the human-readable tables.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>

#include "core/numbers.hpp"
#include "math/mat.hpp"
#include "math/quat.hpp"

namespace attitude::cli {

using Json = nlohmann::ordered_json;

Json to_json(Vec3 v);
Json to_json(Vec4 v);
Json to_json(Quat q);
Json to_json(const Mat3& m);  // row-major rows
Json to_json(const Mat4& m);

// "%*.*f" that never prints "-0.000".
std::string fixed(double value, int width, int decimals);
// shortest(double): core/numbers.hpp, the one layout of every number written.
using attitude::shortest;
std::string vec_text(Vec3 v, int decimals = 4);
std::string quat_text(Quat q, int decimals = 4);
void print_matrix(std::ostream& out, const std::string& indent, const Mat4& m, int decimals = 6);
void print_matrix(std::ostream& out, const std::string& indent, const Mat3& m, int decimals = 6);

// Writes j to out, with -0 printed as 0. Returns false (and writes nothing)
// if any number is NaN or infinite: no input may make attitude print one.
bool write_json(std::ostream& out, Json j);

// "attitude: error: <message>" on stderr, the one shape of every error.
void print_error(std::ostream& err, const std::string& message);

// Exit statuses (SPEC section 6).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

}  // namespace attitude::cli
