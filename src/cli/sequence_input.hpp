// The keys of a sequence as interp and export take them: --key TIME:SPEC
// repeated, or a glTF file's rotation channel (--model FILE --animation
// N[:NODE]); interp_sequence.cpp reads them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "core/result.hpp"
#include "math/sequence.hpp"

namespace attitude::cli {

struct SequenceInput {
    std::vector<Keyframe> keys;
    std::vector<std::string> specs;             // as typed, or quat: for a file's keys
    std::vector<CubicTangents> tangents;        // a CUBICSPLINE channel's
    std::optional<SequenceMethod> own_sampler;  // the file's sampler, shown as one more method
    Json animation;                             // what the keys came from, for --json
    std::string title;                          // and for the table
};

// From --key (at least two, times strictly increasing) or, when no --key is
// given, from --model and --animation. Messages name the argument as typed.
Result<SequenceInput> read_sequence_input(const InterpArgs& args);

// --scenario FILE as the arguments it stands for: the file's keys as --from
// and --to, as --key TIME:SPEC, or as --model and --animation; its methods
// and curves, order, long way and t values, each unless given on the command
// line too. Keys given beside it are refused. Interp and export read it.
Result<InterpArgs> args_from_scenario(const InterpArgs& args);

}  // namespace attitude::cli
