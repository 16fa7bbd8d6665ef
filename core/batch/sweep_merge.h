#pragma once
// The parts of one sweep run as shards (`sweep --shard I/N --out part_I.csv`,
// one parameter value in N per task) gathered into the CSV one unsharded
// sweep writes: the provenance header once, then the rows by value.
#include <string>
#include <utility>
#include <vector>

namespace orchard {

// `parts`: (file name, CSV text). Every part must come from the same sweep:
// the same header lines (but "date" and "shard"), the same columns, and
// together shards 0..N-1 exactly once. IoError naming the part that differs
// or the shard that is missing.
std::string mergeSweepCsv(const std::vector<std::pair<std::string, std::string>>& parts);

}  // namespace orchard
