#pragma once
// The workbench window. It only wires widgets together and knows no pipeline:
// each pipeline's workbench (widgets/workbench.h) brings its parameters, views
// and menu entries; the window adds frames, loading, presets, screenshots,
// demo mode and window state, and shows the active pipeline.
#include <QMainWindow>
#include <QStringList>
#include <memory>
#include <vector>

class QAction;
class QDockWidget;
class QLabel;
class QMenu;
class QProgressBar;
class QStackedWidget;
class QToolButton;

namespace orchard::gui {

class CloudLoader;
class DemoMode;
class FrameList;
class MessageLog;
class PipelineWorkbench;
struct LoadedFrame;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  struct Options {
    QStringList files;   // empty: the active pipeline's built-in demo frame
    QString screenshot;  // save the window as PNG after the first run, then quit (0 ok, 2 error)
    bool demo = false;   // start in demo mode
    bool restoreLayout = true;  // the dock layout of the last session (QSettings)
  };
  explicit MainWindow(const Options& options);
  ~MainWindow() override;

  // For tests and scripted sessions: the parts a user sees and drives.
  FrameList* frames() const { return frames_; }
  MessageLog* messages() const { return log_; }
  DemoMode* demo() const { return demo_; }
  PipelineWorkbench& activeWorkbench() { return active(); }
  void activatePipeline(const QString& name);
  void toggleDemoMode();

 protected:
  void closeEvent(QCloseEvent* event) override;
  void showEvent(QShowEvent* event) override;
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
  void addRecent(const QString& path);
  void reportError(const QString& message);
  void note(const QString& message);  // an info line in the message log
  void updateDemoTitle();
  QDockWidget* addDock(QWidget* w, const QString& title, Qt::DockWidgetArea area);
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
  QStackedWidget* viewsOrError_ = nullptr;  // mains_, or loadError_ after a failed load
  QLabel* loadError_ = nullptr;
  QStackedWidget* details_ = nullptr;  // one detail view per pipeline
  QMenu* viewMenu_ = nullptr;
  QMenu* editMenu_ = nullptr;
  QMenu* annotateMenu_ = nullptr;
  QMenu* exportMenu_ = nullptr;
  FrameList* frames_ = nullptr;
  QLabel* status_ = nullptr;
  MessageLog* log_ = nullptr;
  QDockWidget* logDock_ = nullptr;
  QToolButton* logButton_ = nullptr;  // status bar: the unread count, opens the log
  DemoMode* demo_ = nullptr;
  QAction* demoAction_ = nullptr;
  CloudLoader* loader_ = nullptr;
  // Loading shows in the status bar, never in a dialog: a busy bar and a
  // cancel button, after 400 ms.
  QProgressBar* busy_ = nullptr;
  QToolButton* cancelLoad_ = nullptr;
  QString screenshot_;
  bool layoutRestored_ = false;
  std::vector<QDockWidget*> defaultDocks_;  // parameters, results: sized on first show
};

}  // namespace orchard::gui
