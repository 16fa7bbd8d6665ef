#pragma once
// The workbench window. It only wires widgets together and knows no pipeline:
// each pipeline's workbench (widgets/workbench.h) brings its parameters, views
// and menu entries; the window adds frames, loading, presets, screenshots,
// demo mode and window state, and shows the active pipeline.
#include <QMainWindow>
#include <QStringList>
#include <memory>
#include <vector>

class QLabel;
class QMenu;
class QProgressDialog;
class QStackedWidget;
class QTimer;

namespace orchard::gui {

class CloudLoader;
class FrameList;
class PipelineWorkbench;
struct LoadedFrame;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  // files empty: the active pipeline's built-in demo frame. screenshot
  // non-empty: save the window as PNG after the first run, then quit (exit
  // code 0 on success, 2 on an error).
  MainWindow(const QStringList& files, const QString& screenshot);
  ~MainWindow() override;

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  PipelineWorkbench& active() { return *workbenches_[static_cast<std::size_t>(active_)]; }
  void buildMenus();
  void activate(int index);
  void loadFrame(const QString& path);
  void showFrame(const LoadedFrame& frame);
  void onRunFinished(const QString& status);
  void saveScreenshot(QWidget* what);
  void toggleDemoMode();
  void addRecent(const QString& path);
  void reportError(const QString& message);
  void rebuildPipelineMenus();
 public:
  // Sessions (*.orchardlab): frames, parameters, view state; annotations are
  // committed to their sidecars. false (and a message) on error.
  bool saveSession(const QString& path);
  bool openSession(const QString& path);
 private:

  std::vector<std::unique_ptr<PipelineWorkbench>> workbenches_;
  int active_ = 0;
  QStackedWidget* panels_ = nullptr;   // one parameter panel per pipeline
  QStackedWidget* mains_ = nullptr;    // one main view per pipeline
  QStackedWidget* details_ = nullptr;  // one detail view per pipeline
  QMenu* viewMenu_ = nullptr;
  QMenu* editMenu_ = nullptr;
  QMenu* annotateMenu_ = nullptr;
  QMenu* exportMenu_ = nullptr;
  FrameList* frames_ = nullptr;
  QLabel* status_ = nullptr;
  QTimer* demoTimer_ = nullptr;
  CloudLoader* loader_ = nullptr;
  QProgressDialog* progress_ = nullptr;
  QString screenshot_;
  bool demo_ = false;
};

}  // namespace orchard::gui
