// Splitting a golden run across processes and machines, and joining the
// pieces again (docs/golden.md, "Shards"):
//   case_cost        what one scenario costs to render and compare, in relative units
//   ShardSpec, parse_shard   --shard K/N
//   shard_of         the cases of shard K of N: a deterministic, cost-balanced partition
//   join_reports     reports of one backend from several workers or shards -> one
//   read_results     a results folder's results.json back into reports, for golden merge
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "golden/golden.hpp"

namespace attitude::golden {

// Relative cost of a case: per image a fixed part (device calls, the
// comparison's setup), one proportional to the pixels times the MSAA samples
// and one per viewport, plus the round-off experiment's simulated frames.
// Fitted to the per-image seconds of results.json on llvmpipe and lavapipe
// (shards.cpp gives the figures); only ratios matter.
double case_cost(const Case& c);

struct ShardSpec {
    int index = 1;  // 1-based
    int count = 1;
    friend bool operator==(const ShardSpec&, const ShardSpec&) = default;
};
// "K/N" with 1 <= K <= N <= 10000; the message names --shard and what was typed.
Result<ShardSpec> parse_shard(const std::string& text);

// The positions in `cases` of the cases in shard `shard`: the cases sorted by
// cost (largest first, then by name), each given to the shard with the least
// cost so far (the lowest index on a tie). The same folder gives every
// machine the same partition; every case is in exactly one shard; the
// positions come back in the order of `cases`.
std::vector<std::size_t> shard_of(const std::vector<Case>& cases, ShardSpec shard);

// Joins the reports of workers or shards: one report per backend (in
// backend order), its images those of every part in (scenario, frame) order,
// its device that of the first part that made one (a part whose device
// differs is noted in device_error), device_ok only when every part's was,
// seconds the largest part's (they ran at once).
std::vector<BackendReport> join_reports(std::vector<BackendReport> parts);

// What golden merge reads from one results folder.
struct ResultsFolder {
    std::string folder;              // as given
    std::string goldens;             // the goldens folder the run compared against
    std::optional<ShardSpec> shard;  // when the run was one shard of several
    bool finished = false;
    std::string interrupted;  // "SIGINT", "SIGTERM" or ""
    std::vector<std::string> orphans;
    bool strict = false;
    double seconds = 0;
    std::vector<BackendReport> reports;  // one per backend, as the run wrote them
};
// Reads FOLDER/results.json; the message names the folder and what is wrong.
Result<ResultsFolder> read_results(const std::string& folder);

}  // namespace attitude::golden
