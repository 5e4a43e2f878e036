// What attitude golden may write, shared by run, bless and merge
// (golden_command.cpp, golden_merge_command.cpp).
#pragma once

#include <iosfwd>
#include <string>

#include "cli/commands.hpp"
#include "core/result.hpp"

namespace attitude::cli {

// The results folder is ours when it is new, empty, or holds a results.json
// from an earlier run (finished, interrupted or killed: the run writes one
// before it starts): then the files of that run go. Anything else is the
// user's, and untouched. Without `explicitly_given`, a default inside `dir`
// is refused.
Result<bool> prepare_results(const std::string& results, bool explicitly_given,
                             const std::string& dir);

// --junit FILE: a file of ours (JUnit written by an earlier run) or a new
// one; never a folder, and never someone else's file.
Result<bool> check_junit_path(const std::string& path);

// attitude golden merge RESULTS... --results DIR (golden_merge_command.cpp).
int run_golden_merge(const GoldenArgs& args, std::ostream& out, std::ostream& err);

}  // namespace attitude::cli
