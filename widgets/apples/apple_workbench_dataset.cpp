// The apple workbench's dataset metrics: every frame of the frame list, run
// and scored off the GUI thread after each parameter change (debounced; a
// newer change cancels the running one and stale results are dropped). The
// tables appear under the current frame's in the Metrics tab. Frames without
// ground truth are run but not scored.
#include <QCoreApplication>
#include <QPointer>
#include <QThread>

#include "common/annotation_document.h"
#include "apples/apple_workbench.h"
#include "apples/apple_dataset.h"
#include "framework/errors.h"
#include "common/param_model.h"

namespace orchard::gui {

void AppleWorkbench::setFrames(const QStringList& paths) {
  frames_ = paths;
  dataset_.clear();
  datasetText_.clear();
  const quint64 generation = ++datasetGeneration_;
  if (paths.isEmpty()) return;
  QPointer<AppleWorkbench> self(this);
  QThread* thread = QThread::create([self, generation, paths] {
    std::vector<apples::AppleBatchInput> inputs;
    QStringList problems;
    for (const QString& p : paths) {  // frame by frame: one bad file leaves the others
      try {
        orchard::Dataset one{"", "apples", {{p.toStdString(), orchard::sidecarPathFor(p.toStdString())}}};
        auto in = apples::loadAppleInputs(one, nullptr);
        inputs.push_back(std::move(in.front()));
      } catch (const std::exception& e) {
        problems << QString::fromStdString(e.what());
      }
    }
    QMetaObject::invokeMethod(QCoreApplication::instance(), [self, generation, inputs, problems] {
      if (!self || generation != self->datasetGeneration_) return;
      if (!problems.isEmpty()) emit self->failed(tr("Dataset metrics leave out: %1").arg(problems.join("; ")));
      self->dataset_ = inputs;
      self->scoreDataset();
    });
  });
  connect(thread, &QThread::finished, thread, &QObject::deleteLater);
  thread->start();
}

void AppleWorkbench::scoreDataset() {
  if (dataset_.size() < 2) return;  // one frame: its own metrics say it all
  datasetCancel_.cancel();
  datasetCancel_ = orchard::CancelToken{};
  const quint64 generation = ++datasetGeneration_;
  std::vector<apples::AppleBatchInput> inputs = dataset_;
  // The open frame's annotations may be newer than its sidecar on disk.
  for (std::size_t i = 0; i < inputs.size() && static_cast<int>(i) < frames_.size(); ++i)
    if (frames_[static_cast<int>(i)] == framePath_) {
      inputs[i].truth = doc_->truth().apples;
      inputs[i].truthExhaustive = doc_->truth().exhaustive;
    }
  const orchard::ParamSet params = model_->params();
  const orchard::CancelToken cancel = datasetCancel_;
  const int frames = static_cast<int>(inputs.size());
  QPointer<AppleWorkbench> self(this);
  QThread* thread = QThread::create([self, generation, inputs, params, cancel, frames] {
    QString text;
    try {
      const auto result = apples::runAppleBatch(inputs, params, 1, apples::AppleEvalOptions{}, cancel);
      int annotated = 0;
      for (const auto& f : result.frames) annotated += f.evaluation.has_value();
      if (result.total)
        text = QString::fromStdString(apples::appleEvaluationMarkdown(
            *result.total, tr("Whole dataset (%1 of %2 frames annotated)").arg(annotated).arg(frames).toStdString()));
    } catch (const orchard::Cancelled&) {
      return;  // a newer change is being scored
    } catch (const std::exception& e) {
      text = tr("Dataset metrics failed: %1").arg(QString::fromStdString(e.what()));
    }
    QMetaObject::invokeMethod(QCoreApplication::instance(), [self, generation, text] {
      if (self) self->showDatasetScore(generation, text);
    });
  });
  connect(thread, &QThread::finished, thread, &QObject::deleteLater);
  thread->start();
}

void AppleWorkbench::showDatasetScore(quint64 generation, const QString& markdown) {
  if (generation != datasetGeneration_) return;  // stale: a newer run is under way
  datasetText_ = markdown;
  showMetrics();
}

}  // namespace orchard::gui
