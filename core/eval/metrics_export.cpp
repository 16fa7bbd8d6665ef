#include "eval/metrics_export.h"

#include <sstream>

#include "annotation/frame_truth.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "framework/provenance.h"

namespace orchard {
namespace {

std::string lowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string escapeHtml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<std::string> splitRow(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|') {
      const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return cells;
}

// The Markdown we write ourselves -- "###" headings, pipe tables, "![c](p)"
// figures, paragraphs -- as HTML. Not a general Markdown renderer: only what
// metricsMarkdown and the pipelines' tables produce.
std::string markdownToHtml(const std::string& md) {
  std::ostringstream html;
  std::istringstream in(md);
  std::string line;
  bool inTable = false, headerDone = false;
  while (std::getline(in, line)) {
    const bool tableLine = !line.empty() && line[0] == '|';
    if (inTable && !tableLine) {
      html << "</table>\n";
      inTable = false;
    }
    if (tableLine) {
      if (line.find("---") != std::string::npos && line.find_first_not_of("|-: ") == std::string::npos) {
        headerDone = true;
        continue;
      }
      if (!inTable) {
        html << "<table>\n";
        inTable = true;
        headerDone = false;
      }
      const char* tag = headerDone ? "td" : "th";
      html << "<tr>";
      for (const auto& c : splitRow(line)) html << "<" << tag << ">" << escapeHtml(c) << "</" << tag << ">";
      html << "</tr>\n";
    } else if (line.rfind("#", 0) == 0) {
      const auto level = line.find_first_not_of('#');
      html << "<h" << level << ">" << escapeHtml(line.substr(level + 1)) << "</h" << level << ">\n";
    } else if (line.rfind("![", 0) == 0) {
      const auto close = line.find("](");
      const std::string caption = line.substr(2, close - 2);
      const std::string src = line.substr(close + 2, line.size() - close - 3);
      html << "<figure><img src=\"" << escapeHtml(src) << "\" alt=\"" << escapeHtml(caption)
           << "\"><figcaption>" << escapeHtml(caption) << "</figcaption></figure>\n";
    } else if (!line.empty()) {
      html << "<p>" << escapeHtml(line) << "</p>\n";
    }
  }
  if (inTable) html << "</table>\n";
  return html.str();
}

std::string provenanceMarkdown(const nlohmann::json& p) {
  std::ostringstream md;
  md << "### Provenance\n\n";
  md << "- OrchardLab " << p.value("orchardlab_version", "?") << " (commit " << p.value("git_commit", "?") << ")\n";
  md << "- Date: " << p.value("date", "?") << "\n";
  if (p.contains("pipeline")) md << "- Pipeline: " << p["pipeline"].get<std::string>() << "\n";
  if (p.contains("seed")) md << "- Seed: " << p["seed"].dump() << "\n";
  if (p.contains("params")) md << "- Parameters: `" << p["params"].dump() << "`\n";
  if (p.contains("inputs"))
    for (const auto& in : p["inputs"])
      md << "- Input: " << in.value("file", "?") << " (FNV-1a " << in.value("fnv1a64", "?") << ")\n";
  return md.str();
}

}  // namespace

nlohmann::json exportProvenance(const std::vector<std::string>& inputs, const ParamSet& params,
                                const std::string& pipeline) {
  nlohmann::json p = provenanceJson(inputs);
  p["pipeline"] = pipeline;
  p["params"] = params.toJson(pipeline)["params"];
  if (params.has("seed")) p["seed"] = params.integer("seed");
  return p;
}

std::string csvProvenanceHeader(const nlohmann::json& p) {
  std::ostringstream out;
  for (const char* key : {"orchardlab_version", "git_commit", "date", "pipeline", "seed"})
    if (p.contains(key)) out << "# " << key << ": " << (p[key].is_string() ? p[key].get<std::string>() : p[key].dump()) << "\n";
  if (p.contains("params")) out << "# params: " << p["params"].dump() << "\n";
  if (p.contains("inputs"))
    for (const auto& in : p["inputs"]) out << "# input: " << in.value("file", "") << " " << in.value("fnv1a64", "") << "\n";
  return out.str();
}

std::string metricsJson(const MetricsExport& m) {
  nlohmann::ordered_json j;
  j["title"] = m.title;
  j["provenance"] = m.provenance;
  j["total"] = m.total.json;
  auto frames = nlohmann::ordered_json::array();
  for (const auto& [name, e] : m.frames) frames.push_back({{"frame", name}, {"evaluation", e.json}});
  j["frames"] = std::move(frames);
  auto figures = nlohmann::ordered_json::array();
  for (const auto& [caption, path] : m.figures) figures.push_back({{"caption", caption}, {"file", path}});
  j["figures"] = std::move(figures);
  return j.dump(2) + "\n";
}

std::string metricsCsv(const MetricsExport& m) {
  // Each evaluation's CSV has its own header line; the frame column goes in front.
  std::ostringstream out;
  out << csvProvenanceHeader(m.provenance);
  auto rows = [&out](const std::string& frame, const std::string& csv, bool header) {
    std::istringstream in(csv);
    std::string line;
    bool first = true;
    while (std::getline(in, line)) {
      if (first) {
        if (header) out << "frame," << line << "\n";
        first = false;
        continue;
      }
      if (!line.empty()) out << '"' << frame << "\"," << line << "\n";
    }
  };
  rows("ALL", m.total.csv, true);
  for (const auto& [name, e] : m.frames) rows(name, e.csv, false);
  return out.str();
}

std::string metricsMarkdown(const MetricsExport& m) {
  std::ostringstream md;
  md << "# " << m.title << "\n\n## Whole dataset\n\n" << m.total.markdown << "\n";
  if (!m.frames.empty()) {
    md << "## Per frame\n\n";
    for (const auto& [name, e] : m.frames) md << "### " << name << "\n\n" << e.markdown << "\n";
  }
  for (const auto& [heading, body] : m.sections) md << "## " << heading << "\n\n" << body << "\n";
  if (!m.figures.empty()) {
    md << "## Figures\n\n";
    for (const auto& [caption, path] : m.figures) md << "![" << caption << "](" << path << ")\n\n";
  }
  md << provenanceMarkdown(m.provenance);
  return md.str();
}

std::string metricsHtml(const MetricsExport& m) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << escapeHtml(m.title)
       << "</title>\n<style>body{font-family:sans-serif;max-width:60em;margin:2em auto}"
          "table{border-collapse:collapse}td,th{border:1px solid #999;padding:.2em .6em;text-align:right}"
          "img{max-width:100%}p,td,th,li{overflow-wrap:anywhere}"
          "table{display:block;max-width:100%;overflow-x:auto}</style></head><body>\n"
       << markdownToHtml(metricsMarkdown(m)) << "</body></html>\n";
  return html.str();
}

void exportFrameTruth(const FrameTruth& truth, const nlohmann::json& provenance, const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == "csv") {
    writeFileAtomically(path, csvProvenanceHeader(provenance) + frameTruthCsv(truth));
  } else if (ext == "json") {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(frameTruthToJson(truth, path));
    j["provenance"] = provenance;  // ignored by the loader: the file still loads as ground truth
    writeFileAtomically(path, j.dump(2) + "\n");
  } else {
    throw Error(path + ": ground truth is exported as .json or .csv");
  }
}

void writeMetrics(const MetricsExport& m, const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == "json") writeFileAtomically(path, metricsJson(m));
  else if (ext == "csv") writeFileAtomically(path, metricsCsv(m));
  else if (ext == "md") writeFileAtomically(path, metricsMarkdown(m));
  else if (ext == "html" || ext == "htm") writeFileAtomically(path, metricsHtml(m));
  else throw Error(path + ": metrics are written as .json, .csv, .md or .html");
}

}  // namespace orchard
