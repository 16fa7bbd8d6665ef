#include "common/annotated_workbench.h"

#include <QAction>
#include <QFileInfo>
#include <QMenu>

#include "common/annotation_document.h"
#include "common/cloud_view.h"
#include "common/param_model.h"
#include "common/workbench_actions.h"

namespace orchard::gui {

AnnotatedWorkbench::AnnotatedWorkbench(const orchard::PipelineInterface& pipeline) : pipeline_(pipeline) {
  model_ = new ParamModel(pipeline.defaultParams(), QString::fromStdString(pipeline.id()), this);
  model_->setUndoStack(&undo_);
  doc_ = new AnnotationDocument(&undo_, this);
  connect(model_, &ParamModel::error, this, &PipelineWorkbench::failed);
  connect(doc_, &AnnotationDocument::error, this, &PipelineWorkbench::failed);
  connect(doc_, &AnnotationDocument::recovered, this, &PipelineWorkbench::failed);
}

AnnotatedWorkbench::~AnnotatedWorkbench() { doc_->commit(); }

bool AnnotatedWorkbench::commitAnnotations() { return doc_->commit(); }

void AnnotatedWorkbench::openAnnotations(const LoadedFrame& f) {
  // Every pipeline's 3D views fit the new frame (or keep the view, by choice).
  for (CloudView* v : mainView()->findChildren<CloudView*>()) v->beginFrame();
  framePath_ = f.path;
  doc_->open(QFileInfo::exists(f.path) ? f.path : QString(), f.truthPath, f.truth);
}

void AnnotatedWorkbench::populateExportMenu(QMenu* menu) {
  addExportActions(menu, this, [this](const QString& p) { return exportTruth(p); },
                   [this](const QString& p) { return exportMetrics(p); });
}

nlohmann::json AnnotatedWorkbench::provenance() const {
  return frameProvenance(framePath_, *doc_, model_->params(), pipeline_.id());
}

bool AnnotatedWorkbench::exportTruth(const QString& path) {
  const QString error = exportTruthFile(*doc_, provenance(), path);
  if (!error.isEmpty()) emit failed(error);
  return error.isEmpty();
}

void AnnotatedWorkbench::addSaveAndHelp(QMenu* menu, const QString& gestures) {
  menu->addSeparator();
  menu->addAction(tr("&Save annotations"), QKeySequence::Save, this, [this] {
    const bool unsaved = doc_->dirty();
    if (!doc_->commit()) return;  // the document reports why
    const QString file = QFileInfo(doc_->sidecarPath()).fileName();
    emit notice(file.isEmpty() ? tr("Nothing to save: no frame is open")
                : unsaved      ? tr("Annotations saved to %1").arg(file)
                               : tr("Annotations already saved in %1").arg(file));
  });
  menu->addAction(gestures)->setEnabled(false);
}

}  // namespace orchard::gui
