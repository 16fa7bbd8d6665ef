#pragma once
// What the workbench window needs from a pipeline, so that a new pipeline
// plugs into the window without changes to it: its parameters (the window
// generates the panel), its views, its View-menu entries, a demo frame, and
// a status line after each run. One subclass per pipeline; the registry in
// workbench.cpp lists them.
#include <QObject>
#include <QString>
#include <QStringList>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "common/cloud_loader.h"
#include "common/param_panel.h"

class QMenu;
class QUndoStack;
class QWidget;

namespace orchard::gui {

class ParamModel;

class PipelineWorkbench : public QObject {
  Q_OBJECT

 public:
  using QObject::QObject;
  virtual QString name() const = 0;   // the pipeline id: presets, CLI, sessions
  virtual QString title() const = 0;  // "Trunks from shadows (RA-L 2018)"
  virtual ParamModel* model() = 0;
  virtual std::vector<ParamGroup> paramGroups() const = 0;
  virtual QWidget* mainView() = 0;     // the central area
  virtual QWidget* detailView() = 0;   // a bottom dock (e.g. the detections table)
  virtual void populateViewMenu(QMenu* menu) = 0;
  virtual LoadedFrame demoFrame() = 0;  // the built-in scene shown with no file
  virtual void setFrame(const LoadedFrame& frame) = 0;  // runs the pipeline on it
  virtual void setDemoMode(bool on) = 0;
  virtual void demoTick() = 0;  // once per demo-mode frame change

  // Annotation and review: the menu entries (with their shortcuts), the one
  // undo stack holding annotation edits and parameter changes, exports.
  virtual void populateAnnotateMenu(QMenu* menu) = 0;
  virtual void populateExportMenu(QMenu* menu) = 0;
  virtual QUndoStack* undoStack() = 0;
  // Writes pending annotations to their sidecars (frame change, session
  // save, close); false when a write failed (the autosave still has them).
  virtual bool commitAnnotations() = 0;
  // All frames of the session, for dataset-wide metrics and sweeps.
  virtual void setFrames(const QStringList& paths) = 0;
  // What a session file keeps of the views (levels, layers, zoom...).
  virtual nlohmann::json viewState() const = 0;
  virtual void restoreViewState(const nlohmann::json& state) = 0;

 signals:
  void runFinished(const QString& status);  // status line (stage times and counts)
  void failed(const QString& message);
  void notice(const QString& message);  // for the status bar: done, nothing went wrong
  // A frame the workbench made (a re-observed view, written to `path`): the
  // window adds it to the frame list and opens it.
  void frameCreated(const QString& path);
};

// Every pipeline the window offers, in menu order.
std::vector<std::unique_ptr<PipelineWorkbench>> makeWorkbenches();

}  // namespace orchard::gui
