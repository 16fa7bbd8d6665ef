#pragma once
// The workbench window. It only wires widgets together: the parameter panel
// edits the model, the runner re-runs the pipeline off the GUI thread, and the
// views (polar, 3D, table) show each finished run and share one selection.
#include <QMainWindow>
#include <QStringList>
#include <optional>

#include "eval/trunk_truth.h"
#include "pipeline_runner.h"

class QLabel;
class QProgressDialog;
class QTimer;

namespace orchard::gui {

class CloudLoader;
class CloudView;
class DetectionTable;
struct LoadedFrame;
class FrameList;
class ParamModel;
class ParamPanel;
class PolarView;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  // files empty: the built-in synthetic orchard. screenshot non-empty: save
  // the window as PNG after the first run, then quit (exit code 0 on success).
  MainWindow(const QStringList& files, const QString& screenshot);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  void buildMenus();
  void loadFrame(const QString& path);
  void showFrame(const LoadedFrame& frame);
  void loadDemoScene();
  void showRun(TrunkSnapshotPtr snapshot, const orchard::RunReport& report);
  void saveScreenshot(QWidget* what);
  void toggleDemoMode();
  void addRecent(const QString& path);
  void reportError(const QString& message);

  ParamModel* model_ = nullptr;
  ParamPanel* panel_ = nullptr;
  TrunkRunner runner_;
  PolarView* polar_ = nullptr;
  CloudView* cloud_ = nullptr;
  DetectionTable* table_ = nullptr;
  FrameList* frames_ = nullptr;
  QLabel* status_ = nullptr;
  QTimer* demoTimer_ = nullptr;
  CloudLoader* loader_ = nullptr;
  QProgressDialog* progress_ = nullptr;
  std::optional<orchard::TrunkGroundTruth> truth_;
  QString screenshot_;
  bool demo_ = false;
};

}  // namespace orchard::gui
