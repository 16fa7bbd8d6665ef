#pragma once
// Writing metrics of any pipeline as JSON, CSV, Markdown or HTML, each with
// its provenance (OrchardLab version and commit, date, input file hashes,
// pipeline, parameters, seed) -- the one export path for the CLI and the GUI.
// A pipeline's evaluation supplies its own tables (EvaluationText); this file
// only lays them out, so apples and trunks share the report format.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "framework/params.h"

namespace orchard {

// One evaluation rendered by its pipeline.
struct EvaluationText {
  std::string markdown;  // a Markdown table (and lines under it)
  std::string csv;       // header line + rows
  nlohmann::json json;
};

struct MetricsExport {
  std::string title;
  nlohmann::json provenance;  // exportProvenance(...)
  EvaluationText total;       // over the dataset
  std::vector<std::pair<std::string, EvaluationText>> frames;  // per frame, by name
  // Figures (plots, annotated screenshots) for Markdown/HTML: caption and
  // image path relative to the report.
  std::vector<std::pair<std::string, std::string>> figures;
  // Extra sections (e.g. a sweep table) appended verbatim to Markdown/HTML.
  std::vector<std::pair<std::string, std::string>> sections;  // heading, Markdown
};

// provenanceJson(inputs) plus "pipeline", "params" (every value) and "seed".
nlohmann::json exportProvenance(const std::vector<std::string>& inputs, const ParamSet& params,
                                const std::string& pipeline);

std::string metricsJson(const MetricsExport& m);      // {"title","provenance","total","frames":[{"frame",...}]}
std::string metricsCsv(const MetricsExport& m);       // "# " provenance lines, then frame,<pipeline columns>
std::string metricsMarkdown(const MetricsExport& m);  // tables, figures, provenance
std::string metricsHtml(const MetricsExport& m);      // self-contained page (images by relative path)
// By extension: .json .csv .md .html (atomic). Throws orchard::Error for others.
void writeMetrics(const MetricsExport& m, const std::string& path);

// Ground truth as an export: .json (the sidecar format, which loads back,
// plus a "provenance" object) or .csv (frameTruthCsv with "# " provenance
// lines). Atomic; orchard::Error for other extensions.
struct FrameTruth;
void exportFrameTruth(const FrameTruth& truth, const nlohmann::json& provenance, const std::string& path);

// "# key: value" lines for CSV files (readers skip them with comment='#').
std::string csvProvenanceHeader(const nlohmann::json& provenance);

}  // namespace orchard
