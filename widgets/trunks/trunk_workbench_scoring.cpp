// Live scoring in the trunk workbench: the current frame's metrics after each
// run and each annotation edit, the whole dataset's from the DatasetScorer
// after each parameter change, sweeps over the dataset, and jumping to a
// miss or false positive.
#include <QCoreApplication>
#include <QFileInfo>
#include <QPointer>
#include <QTabWidget>
#include <QThread>

#include "annotation/dataset.h"
#include "common/annotation_document.h"
#include "common/annotation_tool.h"
#include "trunks/dataset_scorer.h"
#include "framework/errors.h"
#include "trunks/metrics_panel.h"
#include "common/param_model.h"
#include "trunks/polar_view.h"
#include "trunks/sweep_panel.h"
#include "trunks/top_down_view.h"
#include "trunks/trunk_workbench.h"
#include "trunks/trunk_dataset.h"

namespace orchard::gui {

void TrunkWorkbench::wireScoring() {
  metrics_ = new MetricsPanel;
  sweep_ = new SweepPanel;
  scorer_ = new DatasetScorer(this);
  details_->insertTab(1, metrics_, tr("Metrics"));
  details_->insertTab(2, sweep_, tr("Sweep"));
  sweep_->setParams(model_->params());
  connect(model_, &ParamModel::changed, this, [this] {
    // One preset or undo emits changed() once per key: the baseline for
    // "better / worse" moves once, to the values before all of them.
    if (!baselinePending_) {
      baselinePending_ = true;
      metrics_->parametersChanged();
      QMetaObject::invokeMethod(this, [this] { baselinePending_ = false; }, Qt::QueuedConnection);
    }
    sweep_->setParams(model_->params());
    if (scorer_->frameCount() > 0) scorer_->requestScore(model_->params());
  });
  connect(doc_, &AnnotationDocument::changed, this, [this] {
    scoreFrame();
    const int i = currentDatasetIndex();
    if (i >= 0) scorer_->updateTruth(i, doc_->truth());
  });
  connect(scorer_, &DatasetScorer::scored, this, &TrunkWorkbench::showDatasetScore);
  connect(scorer_, &DatasetScorer::failed, this, &TrunkWorkbench::failed);
  connect(metrics_, &MetricsPanel::jumpTo, this, &TrunkWorkbench::jumpTo);
  connect(sweep_, &SweepPanel::applyValue, this, [this](const QString& key, double v) { model_->set(key, v); });
  connect(sweep_, &SweepPanel::sweepFailed, this, &TrunkWorkbench::failed);
}

int TrunkWorkbench::currentDatasetIndex() const { return static_cast<int>(datasetPaths_.indexOf(framePath_)); }

void TrunkWorkbench::setFrames(const QStringList& paths) {
  frames_ = paths;
  loadDataset(paths);
}

// The frames are read off the GUI thread (a dataset can be gigabytes); a
// newer frame list makes an older load's result stale.
void TrunkWorkbench::loadDataset(const QStringList& paths) {
  const quint64 generation = ++datasetGeneration_;
  if (paths.isEmpty()) {
    useDataset(generation, {}, {});
    return;
  }
  QPointer<TrunkWorkbench> self(this);
  QThread* thread = QThread::create([self, generation, paths] {
    orchard::Dataset d;
    d.pipeline = "trunks";
    for (const QString& p : paths) d.frames.push_back({p.toStdString(), orchard::sidecarPathFor(p.toStdString())});
    std::vector<trunks::TrunkBatchInput> inputs;
    QString error;
    QStringList loaded;
    // Frame by frame, so one unreadable file (or corrupt sidecar) leaves the others scored.
    for (const auto& f : d.frames) {
      try {
        orchard::Dataset one{d.path, d.pipeline, {f}};
        auto in = trunks::loadTrunkInputs(one, nullptr);
        inputs.push_back(std::move(in.front()));
        loaded << QString::fromStdString(f.frame);
      } catch (const orchard::Error& e) {
        error = QString::fromStdString(e.what());
      }
    }
    QMetaObject::invokeMethod(QCoreApplication::instance(), [self, generation, inputs = std::move(inputs), loaded, error]() mutable {
      if (!self) return;
      if (!error.isEmpty()) emit self->failed(tr("Dataset metrics leave out a frame: %1").arg(error));
      self->useDataset(generation, std::move(inputs), loaded);
    });
  });
  connect(thread, &QThread::finished, thread, &QObject::deleteLater);
  thread->start();
}

void TrunkWorkbench::useDataset(quint64 generation, std::vector<trunks::TrunkBatchInput> inputs, QStringList paths) {
  if (generation != datasetGeneration_) return;  // a newer frame list is loading
  datasetPaths_ = paths;
  // The open frame's annotations may be newer than its sidecar on disk.
  const int i = currentDatasetIndex();
  if (i >= 0) inputs[static_cast<std::size_t>(i)].truth = doc_->truth();
  sweep_->setInputs(inputs);
  scorer_->setInputs(std::move(inputs));
  if (!paths.isEmpty()) scorer_->scoreNow(model_->params());
  else metrics_->setDatasetEvaluation(std::nullopt, 0, 0);
}

void TrunkWorkbench::scoreFrame() {
  if (!snapshot_) return;
  const auto accepted = trunks::acceptedTrunks(snapshot_->selection.detections);
  const orchard::FrameTruth& truth = doc_->truth();
  if (truth.trunks.empty()) {
    metrics_->setFrameEvaluation(std::nullopt);
    metrics_->clearFrameErrors();
    return;
  }
  const orchard::TrunkEvaluation e = orchard::evaluateTrunks(accepted, truth);
  metrics_->setFrameEvaluation(e);
  metrics_->setFrameErrors(e, accepted, truth);
}

void TrunkWorkbench::showDatasetScore(const DatasetScore& score) {
  metrics_->setDatasetEvaluation(score.total, score.annotatedFrames, static_cast<int>(datasetPaths_.size()));
}

void TrunkWorkbench::jumpTo(double x, double y, bool missed, int index) {
  polar_->centreOnGround(x, y);
  topDown_->centreOnGround(x, y);
  if (missed) {
    tool_->selectTruth(index);
    return;
  }
  // index counts accepted detections; the views count all of them.
  int seen = -1;
  const auto& dets = snapshot_ ? snapshot_->selection.detections : std::vector<trunks::TrunkDetection>{};
  for (std::size_t i = 0; i < dets.size(); ++i)
    if (dets[i].accepted && ++seen == index) emit polar_->detectionSelected(static_cast<int>(i));
}

}  // namespace orchard::gui
