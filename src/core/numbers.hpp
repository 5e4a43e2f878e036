// Strict parsing of the numbers people type: decimal, finite, no trailing
// characters. Shared by the orientation specs, the command line and scenario
// files so that all of them accept and reject exactly the same text.
#pragma once

#include <string_view>
#include <vector>

#include "core/result.hpp"

namespace attitude {

// One finite number. Leading and trailing spaces are allowed, as is a leading
// '+'. The message says what is wrong with the text, quoting it.
Result<double> parse_number(std::string_view text);

// A comma-separated list of exactly `count` finite numbers (count 0: any
// number of them, at least one).
Result<std::vector<double>> parse_number_list(std::string_view text, size_t count);

}  // namespace attitude
