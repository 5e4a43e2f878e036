// The orientation spec language of SPEC section 6, used by every subcommand and
// by scenario files: `fixed:xyz:0,90,0`, `axis:0,1,0:90`, `quat:1,0,0,0`, ...
#pragma once

#include <string>
#include <string_view>

#include "core/result.hpp"
#include "math/orientation.hpp"

namespace attitude {

// Parses one spec. Angles are degrees, the exponential map radians. The error
// message describes the problem in the spec's own terms ("fixed: unknown order
// 'xxy'"); callers prefix the argument or JSON path it came from.
Result<Orientation> parse_orientation_spec(std::string_view spec);

// Writes an orientation back as a spec that parses to the same key: its
// authored form with numbers that round-trip.
std::string to_spec(const Orientation& orientation);

// The syntax summary printed by --help and in error messages.
std::string_view orientation_spec_help();

}  // namespace attitude
