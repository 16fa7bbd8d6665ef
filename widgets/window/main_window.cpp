#include "window/main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMimeData>
#include <QProgressBar>
#include <QSettings>
#include <QStackedWidget>
#include <QStatusBar>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <cstdio>

#include <QUndoStack>
#include <nlohmann/json.hpp>

#include "annotation/dataset.h"
#include "annotation/session.h"
#include "common/session_io.h"
#include "common/cloud_loader.h"
#include "framework/errors.h"
#include "registry/pipelines.h"
#include "common/bag_dialog.h"
#include "common/bag_time_slider.h"
#include "common/frame_list.h"
#include "common/param_model.h"
#include "common/param_panel.h"
#include "common/view_policy.h"
#include "common/workbench.h"
#include "window/demo_mode.h"
#include "window/message_log.h"
#include "window/threads_menu.h"

namespace orchard::gui {

MainWindow::MainWindow(const Options& options)
    : workbenches_(makeWorkbenches()), screenshot_(options.screenshot) {
  setAcceptDrops(true);
  panels_ = new QStackedWidget;
  mains_ = new QStackedWidget;
  details_ = new QStackedWidget;
  for (auto& wb : workbenches_) {
    panels_->addWidget(new ParamPanel(wb->model(), wb->paramGroups()));
    mains_->addWidget(wb->mainView());
    details_->addWidget(wb->detailView());
    connect(wb.get(), &PipelineWorkbench::runFinished, this, &MainWindow::onRunFinished);
    connect(wb.get(), &PipelineWorkbench::failed, this, &MainWindow::reportError);
    connect(wb.get(), &PipelineWorkbench::frameCreated, this, [this](const QString& path) { frames_->openPath(path); });
    connect(wb.get(), &PipelineWorkbench::notice, this, [this](const QString& m) {
      statusBar()->showMessage(m, 10000);
      if (frames_) frames_->refreshCurrent();  // "saved": the frame is annotated now
    });
  }
  frames_ = new FrameList;
  status_ = new QLabel;
  statusBar()->addPermanentWidget(status_, 1);
  // The central area: the demo title (hidden outside demo mode) over the
  // active pipeline's views.
  auto* central = new QWidget;
  auto* column = new QVBoxLayout(central);
  column->setContentsMargins(0, 0, 0, 0);
  column->setSpacing(0);
  auto* banner = new QLabel;
  column->addWidget(banner);
  // A frame that failed to load replaces the views with its error, so the
  // previous frame's results are never taken for this one's.
  viewsOrError_ = new QStackedWidget;
  viewsOrError_->addWidget(mains_);
  loadError_ = new QLabel;
  loadError_->setObjectName("loadError");
  loadError_->setAlignment(Qt::AlignCenter);
  loadError_->setWordWrap(true);
  loadError_->setMargin(40);
  loadError_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  viewsOrError_->addWidget(loadError_);
  column->addWidget(viewsOrError_, 1);
  setCentralWidget(central);
  demo_ = new DemoMode(this, mains_, banner);
  connect(demo_, &DemoMode::tick, this, [this] {
    if (frames_->currentRow() + 1 < frames_->count()) frames_->next();
    else if (frames_->count() > 1) frames_->setCurrentRow(0);
    active().demoTick();
  });

  QDockWidget* params = addDock(panels_, tr("Parameters"), Qt::LeftDockWidgetArea);
  // The frame list, with a time slider under it while a recording's frames are shown.
  auto* frameColumn = new QWidget;
  auto* frameLayout = new QVBoxLayout(frameColumn);
  frameLayout->setContentsMargins(0, 0, 0, 0);
  frameLayout->addWidget(frames_, 1);
  frameLayout->addWidget(new BagTimeSlider(frames_, frameColumn));
  QDockWidget* frames = addDock(frameColumn, tr("Frames"), Qt::LeftDockWidgetArea);
  QDockWidget* details = addDock(details_, tr("Results"), Qt::BottomDockWidgetArea);
  log_ = new MessageLog;
  logDock_ = addDock(log_, tr("Messages"), Qt::BottomDockWidgetArea);
  tabifyDockWidget(params, frames);
  tabifyDockWidget(details, logDock_);
  params->raise();
  details->raise();
  defaultDocks_ = {params, details};
  logButton_ = new QToolButton;
  logButton_->setAutoRaise(true);
  logButton_->setToolTip(tr("Messages: load errors, pipeline switches, warnings"));
  logButton_->hide();
  statusBar()->addPermanentWidget(logButton_);
  connect(logButton_, &QToolButton::clicked, this, [this] {
    logDock_->show();
    logDock_->raise();
    log_->markRead();
  });
  connect(log_, &MessageLog::unreadChanged, this, [this](int n) {
    logButton_->setVisible(n > 0);
    logButton_->setText(tr("⚠ %n new message(s)", nullptr, n));
  });
  connect(logDock_, &QDockWidget::visibilityChanged, this, [this](bool shown) {
    if (shown) log_->markRead();
  });

  loader_ = new CloudLoader(this);
  busy_ = new QProgressBar;
  busy_->setRange(0, 0);  // the readers report no progress: a busy indicator
  busy_->setMaximumWidth(160);
  busy_->hide();
  cancelLoad_ = new QToolButton;
  cancelLoad_->setText(tr("Cancel"));
  cancelLoad_->hide();
  statusBar()->addPermanentWidget(busy_);
  statusBar()->addPermanentWidget(cancelLoad_);
  connect(cancelLoad_, &QToolButton::clicked, this, [this] {
    loader_->cancel();
    busy_->hide();
    cancelLoad_->hide();
  });
  connect(loader_, &CloudLoader::loaded, this, &MainWindow::showFrame);
  connect(loader_, &CloudLoader::failed, this, [this](const QString& m) {
    busy_->hide();
    cancelLoad_->hide();
    loadError_->setText(tr("<h2>This frame could not be opened</h2><p>%1</p><p>The views show nothing until a frame "
                           "opens: choose another in the Frames list.</p>").arg(m.toHtmlEscaped()));
    viewsOrError_->setCurrentWidget(loadError_);
    details_->setEnabled(false);
    frames_->markFailed(frames_->currentPath(), m);
    reportError(m);
  });
  connect(frames_, &FrameList::frameChosen, this, &MainWindow::loadFrame);
  connect(frames_, &FrameList::framesChanged, this, [this](const QStringList& p) { active().setFrames(p); });
  connect(frames_, &FrameList::error, this, &MainWindow::reportError);
  // A bag opened (command line, File > Open, a dropped file): its topics in a
  // dialog, then the chosen messages as frames.
  connect(frames_, &FrameList::bagOpened, this, [this](const QString& bag) {
    try {
      auto* dialog = new BagDialog(bag, this);
      dialog->setAttribute(Qt::WA_DeleteOnClose);
      connect(dialog, &QDialog::accepted, this, [this, dialog] {
        frames_->addPaths(dialog->frames());
        statusBar()->showMessage(dialog->summary(), 10000);
      });
      dialog->open();
    } catch (const orchard::Error& e) {
      reportError(QString::fromStdString(e.what()));
    }
  });
  connect(frames_, &FrameList::notice, this, [this](const QString& m) { statusBar()->showMessage(m, 10000); });

  buildMenus();
  activate(0);
  if (options.restoreLayout) {
    QSettings settings;
    restoreGeometry(settings.value("window/geometry").toByteArray());
    layoutRestored_ = restoreState(settings.value("window/state").toByteArray());
  }
  const QStringList& files = options.files;
  if (files.size() == 1 && files[0].endsWith(".orchardlab")) openSession(files[0]);
  else if (files.isEmpty()) showFrame(active().demoFrame());
  else frames_->addPaths(files);
  if (options.demo) QTimer::singleShot(0, this, [this] { if (!demo_->active()) toggleDemoMode(); });
}

QDockWidget* MainWindow::addDock(QWidget* w, const QString& title, Qt::DockWidgetArea area) {
  auto* d = new QDockWidget(title, this);
  d->setObjectName(title);
  d->setWidget(w);
  addDockWidget(area, d);
  return d;
}

MainWindow::~MainWindow() = default;

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&Open frames..."), QKeySequence::Open, this, [this] {
    frames_->addPaths(QFileDialog::getOpenFileNames(
        this, tr("Open frames"), {},
        tr("Frames (*.pcd *.ply *.xyz *.txt *.csv *.las *.png *.jpg *.jpeg *.tif *.tiff *.bag *.db3);;"
           "Robot recordings (*.bag *.db3);;"
           "Point clouds (*.pcd *.ply *.xyz *.txt *.csv *.las);;Colour images of RGB-D frames (*.png *.jpg *.jpeg *.tif *.tiff)")));
  });
  file->addAction(tr("Open &folder or dataset..."), this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Open a folder of frames (or a dataset)"));
    if (!dir.isEmpty()) frames_->addPaths({dir});
  });
  file->addSeparator();
  file->addAction(tr("Open s&ession..."), this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Open session"), {}, tr("Sessions (*.orchardlab)"));
    if (!p.isEmpty()) openSession(p);
  });
  file->addAction(tr("Save session &as..."), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S), this, [this] {
    QString p = QFileDialog::getSaveFileName(this, tr("Save session"), {}, tr("Sessions (*.orchardlab)"));
    if (p.isEmpty()) return;
    if (!p.endsWith(".orchardlab")) p += ".orchardlab";
    saveSession(p);
  });
  exportMenu_ = file->addMenu(tr("&Export"));
  QMenu* recent = file->addMenu(tr("&Recent"));
  connect(recent, &QMenu::aboutToShow, this, [this, recent] {
    recent->clear();
    for (const QString& p : QSettings().value("recent").toStringList())
      recent->addAction(p, this, [this, p] { frames_->addPaths({p}); });
  });
  file->addSeparator();
  file->addAction(tr("Save &window as PNG..."), this, [this] { saveScreenshot(this); });
  file->addAction(tr("Save &main view as PNG..."), this, [this] { saveScreenshot(mains_->currentWidget()); });
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

  // Undo/redo act on the active pipeline's stack: annotation edits and
  // parameter changes in one history.
  editMenu_ = menuBar()->addMenu(tr("&Edit"));
  annotateMenu_ = menuBar()->addMenu(tr("&Annotate"));

  QMenu* pipelines = menuBar()->addMenu(tr("P&ipeline"));
  for (int i = 0; i < static_cast<int>(workbenches_.size()); ++i)
    pipelines->addAction(workbenches_[static_cast<std::size_t>(i)]->title(), this, [this, i] { activate(i); });

  QMenu* params = menuBar()->addMenu(tr("&Parameters"));
  params->addAction(tr("&Load preset..."), this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Load preset"), {}, tr("Presets (*.json)"));
    if (!p.isEmpty()) active().model()->loadPreset(p);
  });
  params->addAction(tr("&Save preset..."), this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, tr("Save preset"), {}, tr("Presets (*.json)"));
    if (!p.isEmpty()) active().model()->savePreset(p);
  });
  params->addAction(tr("&Reset all to defaults"), this, [this] { active().model()->resetAll(); });
  params->addSeparator();
  addThreadsMenu(params);
  viewMenu_ = menuBar()->addMenu(tr("&View"));
  // Owned by the window, not only by the menu: demo mode hides the menu bar,
  // and a hidden menu bar's shortcuts do not fire.
  demoAction_ = new QAction(tr("Demo &mode"), this);
  demoAction_->setShortcut(QKeySequence(Qt::Key_F11));
  demoAction_->setCheckable(true);
  connect(demoAction_, &QAction::triggered, this, &MainWindow::toggleDemoMode);
  addAction(demoAction_);
  auto* leaveDemo = new QAction(this);
  leaveDemo->setShortcut(QKeySequence(Qt::Key_Escape));
  connect(leaveDemo, &QAction::triggered, this, [this] { if (demo_->active()) toggleDemoMode(); });
  addAction(leaveDemo);
  for (auto [key, step] : {std::pair{Qt::Key_PageDown, &FrameList::next}, std::pair{Qt::Key_PageUp, &FrameList::previous}}) {
    auto* a = new QAction(this);
    a->setShortcut(QKeySequence(key));
    a->setShortcutContext(Qt::WindowShortcut);
    connect(a, &QAction::triggered, frames_, step);
    addAction(a);
  }
}

void MainWindow::activatePipeline(const QString& name) {
  for (int i = 0; i < static_cast<int>(workbenches_.size()); ++i)
    if (workbenches_[static_cast<std::size_t>(i)]->name() == name) activate(i);
}

void MainWindow::activate(int index) {
  const int previous = active_;
  if (index != active_) active().commitAnnotations();
  active_ = index;
  panels_->setCurrentIndex(index);
  mains_->setCurrentIndex(index);
  details_->setCurrentIndex(index);
  viewMenu_->clear();
  // The shortcuts live on the window's own actions (buildMenus), so the
  // menu entries only show them.
  viewMenu_->addAction(tr("&Next frame\tPgDown"), frames_, &FrameList::next);
  viewMenu_->addAction(tr("&Previous frame\tPgUp"), frames_, &FrameList::previous);
  viewMenu_->addAction(demoAction_);
  viewMenu_->addAction(logDock_->toggleViewAction());
  QAction* keep = viewMenu_->addAction(tr("&Keep the view between frames"));
  keep->setCheckable(true);
  keep->setChecked(keepViewsAcrossFrames());
  keep->setToolTip(tr("Off: each new frame is fitted. On: the camera and zoom stay as you left them, "
                      "for stepping through one sequence."));
  connect(keep, &QAction::toggled, this, [](bool on) { setKeepViewsAcrossFrames(on); });
  viewMenu_->addSeparator();
  active().populateViewMenu(viewMenu_);
  rebuildPipelineMenus();
  frames_->setPipeline(active().name());
  setWindowTitle("OrchardLab - " + active().title());
  if (index != previous) note(tr("Pipeline: %1").arg(active().title()));
  updateDemoTitle();
  // The open frame goes to the pipeline now shown (each keeps its own
  // parameters, annotations and cache).
  if (!frames_->currentPath().isEmpty() && loader_) {
    active().setFrames(frames_->paths());
    loadFrame(frames_->currentPath());
  }
}

void MainWindow::rebuildPipelineMenus() {
  editMenu_->clear();
  QAction* undo = active().undoStack()->createUndoAction(editMenu_, tr("&Undo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = active().undoStack()->createRedoAction(editMenu_, tr("&Redo"));
  redo->setShortcuts({QKeySequence::Redo, QKeySequence(Qt::CTRL | Qt::Key_Y)});
  editMenu_->addAction(undo);
  editMenu_->addAction(redo);
  annotateMenu_->clear();
  active().populateAnnotateMenu(annotateMenu_);
  exportMenu_->clear();
  active().populateExportMenu(exportMenu_);
}

bool MainWindow::saveSession(const QString& path) {
  try {
    orchard::saveSession(captureSession(active(), *frames_), path.toStdString());
  } catch (const orchard::Error& e) {
    reportError(QString::fromStdString(e.what()));
    return false;
  }
  statusBar()->showMessage(tr("Session saved to %1").arg(path), 5000);
  return true;
}

bool MainWindow::openSession(const QString& path) {
  try {
    const orchard::Session s = orchard::loadSession(path.toStdString());
    int index = -1;
    for (int i = 0; i < static_cast<int>(workbenches_.size()); ++i)
      if (workbenches_[static_cast<std::size_t>(i)]->name().toStdString() == s.pipeline) index = i;
    if (index < 0) throw orchard::IoError(path.toStdString(), "pipeline \"" + s.pipeline + "\" is not available");
    active().commitAnnotations();
    activate(index);
    applySession(s, active(), *frames_);
  } catch (const orchard::Error& e) {
    reportError(QString::fromStdString(e.what()));
    return false;
  }
  return true;
}

void MainWindow::loadFrame(const QString& path) {
  // A frame only another pipeline reads (a colour image while the trunks are
  // shown) switches to that pipeline, which then loads it.
  const std::string file = path.toStdString();
  // A file one pipeline claims (a stereo pair's first image) opens there,
  // unless the pipeline shown claims it too (the stereo-trunks chain).
  const auto* shown = orchard::findPipeline(active().name().toStdString());
  const bool shownClaims = shown && shown->claims(file);
  for (int i = 0; i < static_cast<int>(workbenches_.size()) && !shownClaims; ++i) {
    const auto* p = orchard::findPipeline(workbenches_[static_cast<std::size_t>(i)]->name().toStdString());
    if (i != active_ && p && p->claims(file)) {
      activate(i);
      if (frames_->currentPath() == path) return;  // activate() loaded it
      break;
    }
  }
  if (!orchard::isFrameFile(active().name().toStdString(), file)) {
    for (int i = 0; i < static_cast<int>(workbenches_.size()); ++i)
      if (orchard::isFrameFile(workbenches_[static_cast<std::size_t>(i)]->name().toStdString(), file)) {
        activate(i);
        if (frames_->currentPath() == path) return;  // activate() loaded it
        break;
      }
  }
  // Off the GUI thread; a busy bar with cancel appears if it is slow.
  loader_->load(path);
  busy_->setFormat(tr("Loading %1").arg(QFileInfo(path).fileName()));
  busy_->setToolTip(busy_->format());
  QTimer::singleShot(400, this, [this] {
    const bool slow = loader_->busy();
    busy_->setVisible(slow);
    cancelLoad_->setVisible(slow);
  });
}

void MainWindow::showFrame(const LoadedFrame& f) {
  busy_->hide();
  cancelLoad_->hide();
  viewsOrError_->setCurrentWidget(mains_);
  details_->setEnabled(true);
  active().setFrame(f);
  frames_->refresh(frames_->rowOf(f.path));
  setWindowTitle("OrchardLab - " + QFileInfo(f.path).fileName());
  updateDemoTitle();
  if (QFileInfo::exists(f.path)) addRecent(f.path);
}

void MainWindow::onRunFinished(const QString& status) {
  status_->setText(status);
  if (screenshot_.isEmpty()) return;
  const QString out = screenshot_;
  screenshot_.clear();
  QTimer::singleShot(500, this, [this, out] {
    const bool ok = grab().save(out, "PNG");
    if (!ok) std::fprintf(stderr, "orchardlab: error: cannot write %s\n", qPrintable(out));
    QApplication::exit(ok ? 0 : 1);
  });
}

void MainWindow::saveScreenshot(QWidget* what) {
  const QString p = QFileDialog::getSaveFileName(this, tr("Save as PNG"), {}, tr("PNG images (*.png)"));
  if (!p.isEmpty() && !what->grab().save(p, "PNG")) reportError(tr("cannot write %1").arg(p));
}

void MainWindow::toggleDemoMode() {
  if (demo_->active()) demo_->leave();
  else demo_->enter();
  demoAction_->setChecked(demo_->active());
  updateDemoTitle();
  active().setDemoMode(demo_->active());
}

void MainWindow::updateDemoTitle() {
  if (!demo_) return;
  const QString path = frames_->currentPath();
  QString frame;
  if (!path.isEmpty()) {
    frame = QFileInfo(path).fileName();
    if (frames_->count() > 1) frame += tr("  (frame %1 of %2)").arg(frames_->currentRow() + 1).arg(frames_->count());
  }
  demo_->setTitle(active().title(), frame);
}

void MainWindow::addRecent(const QString& path) {
  QSettings settings;
  QStringList r = settings.value("recent").toStringList();
  r.removeAll(path);
  r.prepend(path);
  settings.setValue("recent", r.mid(0, 10));
}

void MainWindow::reportError(const QString& message) {
  if (!screenshot_.isEmpty()) {
    // --screenshot runs unattended: fail with the message instead of waiting.
    std::fprintf(stderr, "orchardlab: error: %s\n", qPrintable(message));
    QTimer::singleShot(0, [] { QApplication::exit(2); });
    return;
  }
  // Never a dialog: see MessageLog.
  statusBar()->showMessage(message, 10000);
  log_->post(MessageLog::Level::Error, message);
}

void MainWindow::note(const QString& message) {
  if (log_) log_->post(MessageLog::Level::Info, message);
}

void MainWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  // The first layout is sized against the window as shown, not the one the
  // constructor had: the parameters get room for a slider, the results a
  // few table rows, the views the rest.
  if (!layoutRestored_ && !defaultDocks_.empty()) {
    resizeDocks({defaultDocks_[0]}, {440}, Qt::Horizontal);
    resizeDocks({defaultDocks_[1]}, {240}, Qt::Vertical);
    defaultDocks_.clear();
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  for (auto& wb : workbenches_) wb->commitAnnotations();
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& u : event->mimeData()->urls())
    if (u.isLocalFile()) paths << u.toLocalFile();
  frames_->addPaths(paths);
}

}  // namespace orchard::gui
