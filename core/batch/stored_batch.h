#pragma once
// A batch run into a batch folder (batch/batch_store.h): one frame loaded,
// run, scored, written and dropped at a time, so memory does not grow with
// the number of frames; a shard's frames only; with `resume`, frames whose
// result is already there are skipped (a failed one is run again: its file
// may have been fixed). The results equal those of one unsharded run: every
// frame is run with the same parameters and seed, whatever the shard.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "batch/batch_store.h"
#include "batch/shard.h"
#include "framework/cancel.h"
#include "framework/params.h"
#include "framework/pipeline_interface.h"

namespace orchard {

struct StoredBatchProgress {
  std::size_t done = 0;     // frames of the shard finished (run now or already there)
  std::size_t total = 0;    // frames of the shard
  std::size_t skipped = 0;  // already there (resume)
  std::size_t failed = 0;   // run now and failed
  double seconds = 0;       // spent running frames in this process
  std::string file;         // the frame just finished
  std::string error;        // its error, "" when it ran
};
using StoredBatchCallback = std::function<void(const StoredBatchProgress&)>;

struct StoredBatchOptions {
  Shard shard;
  bool resume = false;
  bool failFast = false;  // stop at the first frame that fails (it is still stored)
};

// The manifest of a batch of `frames` (paths made absolute, so shards started
// from other folders of one machine or cluster agree).
BatchManifest batchManifest(const PipelineInterface& pipeline, const std::vector<DatasetFrame>& frames,
                            const ParamSet& params, double matchRadius);

// Runs the shard's frames into `store`. Without `resume`, a shard whose frames
// already have results is refused before anything runs (IoError naming the
// folder: nothing is overwritten). Frame errors are stored and counted, not
// thrown (unless failFast); Cancelled propagates between frames.
StoredBatchProgress runStoredBatch(const PipelineInterface& pipeline, const BatchStore& store, const ParamSet& params,
                                   const StoredBatchOptions& options, const StoredBatchCallback& onFrame = {},
                                   const CancelToken& cancel = {});

}  // namespace orchard
