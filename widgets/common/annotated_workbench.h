#pragma once
// What every pipeline's workbench has in common around annotation: the one
// undo stack of the pipeline, the parameter model and the annotation document
// on it, the open frame, committing, and File > Export. A pipeline's
// workbench derives from this and adds its views.
#include <QString>
#include <QStringList>
#include <QUndoStack>
#include <nlohmann/json.hpp>

#include "common/workbench.h"

namespace orchard::gui {

class AnnotationDocument;

class AnnotatedWorkbench : public PipelineWorkbench {
  Q_OBJECT

 public:
  // `pipeline` names the presets and the provenance ("trunks", "apples").
  AnnotatedWorkbench(const orchard::ParamSet& defaults, const QString& pipeline);
  ~AnnotatedWorkbench() override;  // commits the open frame's annotations

  ParamModel* model() override { return model_; }
  QUndoStack* undoStack() override { return &undo_; }
  bool commitAnnotations() override;
  void populateExportMenu(QMenu* menu) override;
  AnnotationDocument* annotations() const { return doc_; }

  // Exports (the menu entries call these after asking for a file name).
  bool exportTruth(const QString& path);
  virtual bool exportMetrics(const QString& path) = 0;

 protected:
  // Commits the previous frame and opens this one's annotations.
  void openAnnotations(const LoadedFrame& frame);
  // exportProvenance of the open frame and its sidecar.
  nlohmann::json provenance() const;
  // "Save annotations" and a disabled line that explains the gestures.
  void addSaveAndHelp(QMenu* menu, const QString& gestures);

  QUndoStack undo_;  // first: the model and the document push onto it
  ParamModel* model_ = nullptr;
  AnnotationDocument* doc_ = nullptr;
  QString framePath_;
  QStringList frames_;

 private:
  std::string pipeline_;
};

}  // namespace orchard::gui
