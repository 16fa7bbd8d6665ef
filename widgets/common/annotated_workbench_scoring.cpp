// Live scoring in every pipeline's workbench, through the pipeline's
// interface: the current frame's figures after each run and each annotation
// edit, the whole dataset's from the DatasetScorer after each parameter
// change, sweeps over the dataset, and jumping to a miss or false positive.
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QScrollArea>
#include <QTabWidget>

#include "annotation/frame_truth.h"
#include "common/annotated_workbench.h"
#include "common/annotation_document.h"
#include "common/dataset_scorer.h"
#include "common/param_model.h"
#include "common/sweep_panel.h"
#include "eval/metrics_export.h"
#include "framework/errors.h"
#include "framework/provenance.h"

namespace orchard::gui {

void AnnotatedWorkbench::wireScoring(QTabWidget* tabs, int index) {
  metricsPanel_ = new MetricsPanel;
  sweep_ = new SweepPanel(pipeline_);
  scorer_ = new DatasetScorer(pipeline_, this);
  // In scroll areas: the metrics' tables and the sweep's form and charts
  // would otherwise set the whole results dock's minimum height (300-400 px),
  // leaving the views a strip at the default window size.
  const auto scrolled = [](QWidget* w) {
    auto* area = new QScrollArea;
    area->setWidgetResizable(true);
    area->setFrameShape(QFrame::NoFrame);
    area->setWidget(w);
    return area;
  };
  tabs->insertTab(index, scrolled(metricsPanel_), tr("Metrics"));
  tabs->insertTab(index + 1, scrolled(sweep_), tr("Sweep"));
  sweep_->setParams(model_->params());
  connect(model_, &ParamModel::changed, this, [this] {
    // One preset or undo emits changed() once per key: the baseline for
    // "better / worse" moves once, to the values before all of them.
    if (!baselinePending_) {
      baselinePending_ = true;
      metricsPanel_->parametersChanged();
      QMetaObject::invokeMethod(this, [this] { baselinePending_ = false; }, Qt::QueuedConnection);
    }
    sweep_->setParams(model_->params());
    if (scorer_->frameCount() > 0) scorer_->requestScore(model_->params());
  });
  connect(doc_, &AnnotationDocument::changed, this, [this] {
    scoreFrame();
    const int i = currentDatasetIndex();
    if (i >= 0) scorer_->updateTruth(i, doc_->groundTruth());
  });
  connect(scorer_, &DatasetScorer::scored, this, [this](const DatasetScore& score) {
    metricsPanel_->setDatasetMetrics(score.total ? std::optional(pipeline_.metrics(*score.total)) : std::nullopt,
                                     score.annotatedFrames, static_cast<int>(datasetPaths_.size()));
    datasetScored(score);
  });
  connect(scorer_, &DatasetScorer::failed, this, &PipelineWorkbench::failed);
  connect(metricsPanel_, &MetricsPanel::jumpTo, this, [this](const MetricsPanel::ErrorItem& e) { jumpTo(e); });
  connect(sweep_, &SweepPanel::applyValue, this, [this](const QString& key, double v) { model_->set(key, v); });
  connect(sweep_, &SweepPanel::sweepFailed, this, &PipelineWorkbench::failed);
}

int AnnotatedWorkbench::currentDatasetIndex() const { return static_cast<int>(datasetPaths_.indexOf(framePath_)); }

void AnnotatedWorkbench::setFrames(const QStringList& paths) {
  frames_ = paths;
  loadDataset(paths);
}

// The frames are read off the GUI thread (a dataset can be gigabytes); a
// newer frame list makes an older load's result stale. One unreadable file
// (or corrupt sidecar) is left out, and named, so the others are scored.
void AnnotatedWorkbench::loadDataset(const QStringList& paths) {
  const quint64 generation = ++datasetGeneration_;
  if (paths.isEmpty()) {
    useDataset(generation, nullptr, {});
    return;
  }
  const orchard::PipelineInterface* pipeline = &pipeline_;
  datasetJobs_.start([this, pipeline, generation, paths]() -> BackgroundJobs::Handback {
    std::vector<orchard::FrameFiles> files;
    for (const QString& p : paths) files.push_back({p.toStdString(), orchard::sidecarPathFor(p.toStdString()), true, {}});
    std::vector<std::string> skipped;
    std::shared_ptr<orchard::FrameSet> frames;
    QString error;
    try {
      frames = pipeline->load(files, nullptr, &skipped);
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    for (const auto& s : skipped) error += (error.isEmpty() ? "" : "; ") + QString::fromStdString(s);
    QStringList loaded;
    for (std::size_t i = 0; frames && i < frames->size(); ++i) loaded << QString::fromStdString(frames->name(i));
    return [this, generation, frames, loaded, error] {
      if (!error.isEmpty()) emit failed(tr("Dataset metrics leave out a frame: %1").arg(error));
      useDataset(generation, frames, loaded);
    };
  });
}

void AnnotatedWorkbench::useDataset(quint64 generation, std::shared_ptr<orchard::FrameSet> frames, QStringList paths) {
  if (generation != datasetGeneration_) return;  // a newer frame list is loading
  datasetPaths_ = paths;
  // The open frame's annotations may be newer than its sidecar on disk.
  const int i = currentDatasetIndex();
  if (frames && i >= 0) frames->setTruth(static_cast<std::size_t>(i), doc_->groundTruth());
  if (frames) sweep_->setInputs(*frames);
  scorer_->setInputs(frames);
  if (!paths.isEmpty()) scorer_->scoreNow(model_->params());
  else metricsPanel_->setDatasetMetrics(std::nullopt, 0, 0);
}

void AnnotatedWorkbench::scoreFrame() {
  std::optional<orchard::Evaluation> e;
  try {
    e = evaluateOpenFrame();
  } catch (const std::exception& ex) {  // values the evaluation refuses (NaN): say so, show none
    emit failed(tr("No metrics for this frame: %1").arg(QString::fromStdString(ex.what())));
  }
  if (!e) {
    metricsPanel_->setFrameMetrics(std::nullopt);
    metricsPanel_->clearFrameErrors();
    frameScored(nullptr);
    return;
  }
  metricsPanel_->setFrameMetrics(pipeline_.metrics(*e));
  metricsPanel_->setFrameErrors(frameErrors(*e));
  frameScored(&*e);
}

bool AnnotatedWorkbench::exportMetrics(const QString& path) {
  if (!hasRun()) {
    emit failed(tr("Nothing to export yet: the pipeline has not run"));
    return false;
  }
  orchard::MetricsExport m;
  m.title = pipeline_.evaluationTitle();
  try {
    m.provenance = provenance();
    const auto& score = scorer_->lastScore();
    if (score && score->total && score->params.specs().size() == model_->params().specs().size()) {
      m.total = pipeline_.evaluationText(*score->total);
      for (std::size_t i = 0; i < score->perFrame.size() && i < static_cast<std::size_t>(datasetPaths_.size()); ++i)
        if (score->perFrame[i])
          m.frames.emplace_back(QFileInfo(datasetPaths_[static_cast<int>(i)]).fileName().toStdString(),
                                pipeline_.evaluationText(*score->perFrame[i]));
      for (const QString& f : datasetPaths_)
        m.provenance["inputs"].push_back({{"file", f.toStdString()}, {"fnv1a64", orchard::fileHash(f.toStdString())}});
    } else if (const auto e = evaluateOpenFrame()) {
      m.total = pipeline_.evaluationText(*e);
      const std::string frame = QFileInfo(framePath_).fileName().toStdString();
      m.frames.emplace_back(frame.empty() ? "frame" : frame, m.total);
    } else {
      throw orchard::Error("no ground truth to score against: annotate the frame first");
    }
    // Plots and screenshots beside the report, linked by relative path.
    const QFileInfo info(path);
    if (!sweep_->points().empty()) {
      for (const QString& c : sweep_->saveCharts(info.absolutePath(), info.completeBaseName()))
        m.figures.emplace_back(tr("Sweep of %1").arg(sweep_->sweptKey()).toStdString(), QFileInfo(c).fileName().toStdString());
      const QString csv = info.completeBaseName() + "_sweep.csv";
      QFile out(info.dir().filePath(csv));
      if (out.open(QIODevice::WriteOnly | QIODevice::Truncate)) out.write(sweep_->csv().toUtf8());
      m.sections.emplace_back(tr("Sweep").toStdString(),
                              tr("Values of %1 and their scores: %2").arg(sweep_->sweptKey(), csv).toStdString());
    }
    addFigures(m, path);
    orchard::writeMetrics(m, path.toStdString());
  } catch (const std::exception& e) {
    emit failed(QString::fromStdString(e.what()));
    return false;
  }
  return true;
}

}  // namespace orchard::gui
