#pragma once
// Every figure of a stereo evaluation, described once: its key (CSV, JSON,
// metrics), label, table, how it is read from one image's score and which
// direction is better. Tables, exports, the GUI's metrics panel and sweeps
// all go through this list.
#include <string>
#include <vector>

#include "framework/pipeline_interface.h"
#include "stereo/stereo_eval.h"

namespace orchard::stereo {

struct ScoreColumn {
  std::string key, label, table;  // table: "I", "II", "III", "IV", "full"
  double (*get)(const StereoImageScore&);
  Metric::Better better;
  bool fraction;       // a 0..1 rate (shown as a percentage in panels)
  bool percentPoints;  // already in % (bad pixels), two decimals in tables
};
const std::vector<ScoreColumn>& stereoScoreColumns();

struct ScoreTable {
  std::string id, title, note;
};
const std::vector<ScoreTable>& stereoScoreTables();

}  // namespace orchard::stereo
