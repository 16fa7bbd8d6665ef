#include "main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressDialog>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTimer>
#include <cstdio>

#include "cloud_loader.h"
#include "cloud_view.h"
#include "detection_table.h"
#include "frame_list.h"
#include "param_model.h"
#include "param_panel.h"
#include "polar_view.h"
#include "selection_link.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_pipeline.h"

namespace orchard::gui {

MainWindow::MainWindow(const QStringList& files, const QString& screenshot) : screenshot_(screenshot) {
  setWindowTitle("OrchardLab");
  setAcceptDrops(true);
  const auto& pipeline = trunks::trunkPipeline();
  model_ = new ParamModel(pipeline.defaultParams(), "trunks", this);
  panel_ = new ParamPanel(model_, paramGroupsOf(pipeline));
  polar_ = new PolarView;
  cloud_ = new CloudView;
  table_ = new DetectionTable;
  frames_ = new FrameList;
  status_ = new QLabel;
  statusBar()->addPermanentWidget(status_, 1);

  auto* views = new QSplitter(Qt::Horizontal);
  views->addWidget(polar_);
  views->addWidget(cloud_);
  views->setSizes({900, 600});  // the polar image is wide: bearing x range
  setCentralWidget(views);
  const auto dock = [this](QWidget* w, const QString& title, Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(title);
    d->setWidget(w);
    addDockWidget(area, d);
    return d;
  };
  QDockWidget* params = dock(panel_, tr("Parameters"), Qt::LeftDockWidgetArea);
  QDockWidget* frames = dock(frames_, tr("Frames"), Qt::LeftDockWidgetArea);
  QDockWidget* table = dock(table_, tr("Detections"), Qt::BottomDockWidgetArea);
  tabifyDockWidget(params, frames);
  params->raise();
  resizeDocks({params}, {380}, Qt::Horizontal);
  resizeDocks({table}, {180}, Qt::Vertical);

  // Parameter edits re-run (debounced) from the stage that owns the key.
  connect(model_, &ParamModel::changed, this, [this] { runner_.requestRun(model_->params()); });
  connect(model_, &ParamModel::error, this, &MainWindow::reportError);
  connect(&runner_, &TrunkRunner::finished, this, &MainWindow::showRun);
  connect(&runner_, &TrunkRunner::failed, this, &MainWindow::reportError);
  connect(&runner_, &TrunkRunner::started, this, [this] { status_->setText(tr("running...")); });
  connect(frames_, &FrameList::frameChosen, this, &MainWindow::loadFrame);
  loader_ = new CloudLoader(this);
  progress_ = new QProgressDialog(this);
  progress_->setRange(0, 0);  // the readers report no progress: a busy indicator
  progress_->setMinimumDuration(0);
  progress_->reset();
  progress_->hide();
  connect(progress_, &QProgressDialog::canceled, loader_, &CloudLoader::cancel);
  connect(loader_, &CloudLoader::loaded, this, &MainWindow::showFrame);
  connect(loader_, &CloudLoader::failed, this, [this](const QString& m) {
    progress_->hide();
    reportError(m);
  });
  new SelectionLink(polar_, table_, cloud_, this);  // one selection across the three views

  demoTimer_ = new QTimer(this);
  demoTimer_->setInterval(8000);
  connect(demoTimer_, &QTimer::timeout, this, [this] {
    if (frames_->currentRow() + 1 < frames_->count()) frames_->next();
    else if (frames_->count() > 1) frames_->setCurrentRow(0);
    polar_->startCoinAnimation();
  });

  buildMenus();
  QSettings settings;
  restoreGeometry(settings.value("window/geometry").toByteArray());
  restoreState(settings.value("window/state").toByteArray());
  if (files.isEmpty()) loadDemoScene();
  else frames_->addPaths(files);
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&Open clouds..."), QKeySequence::Open, this, [this] {
    frames_->addPaths(QFileDialog::getOpenFileNames(this, tr("Open point clouds"), {},
                                                    tr("Point clouds (*.pcd *.ply *.xyz *.txt *.csv *.las)")));
  });
  file->addAction(tr("Open &folder..."), this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Open a folder of frames"));
    if (!dir.isEmpty()) frames_->addPaths({dir});
  });
  QMenu* recent = file->addMenu(tr("&Recent"));
  connect(recent, &QMenu::aboutToShow, this, [this, recent] {
    recent->clear();
    for (const QString& p : QSettings().value("recent").toStringList())
      recent->addAction(p, this, [this, p] { frames_->addPaths({p}); });
  });
  file->addSeparator();
  file->addAction(tr("Save &window as PNG..."), this, [this] { saveScreenshot(this); });
  file->addAction(tr("Save &polar view as PNG..."), this, [this] { saveScreenshot(polar_); });
  file->addAction(tr("Save &3D view as PNG..."), this, [this] { saveScreenshot(cloud_); });
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

  QMenu* params = menuBar()->addMenu(tr("&Parameters"));
  params->addAction(tr("&Load preset..."), this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Load preset"), {}, tr("Presets (*.json)"));
    if (!p.isEmpty()) model_->loadPreset(p);
  });
  params->addAction(tr("&Save preset..."), this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, tr("Save preset"), {}, tr("Presets (*.json)"));
    if (!p.isEmpty()) model_->savePreset(p);
  });
  params->addAction(tr("&Reset all to defaults"), this, [this] { model_->resetAll(); });

  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(tr("&Next frame"), QKeySequence(Qt::Key_PageDown), frames_, &FrameList::next);
  view->addAction(tr("&Previous frame"), QKeySequence(Qt::Key_PageUp), frames_, &FrameList::previous);
  for (int level = 0; level < 4; ++level)
    view->addAction(tr("Polar image I_%1").arg(level + 1), QKeySequence(Qt::Key_1 + level), this,
                    [this, level] { if (level < polar_->levelCount()) polar_->showLevel(level); });
  view->addAction(tr("&Density map"), QKeySequence(Qt::Key_D), polar_, &PolarView::showDensity);
  view->addAction(tr("&Animate coins"), QKeySequence(Qt::Key_A), this, [this] { polar_->startCoinAnimation(); });
  // Step through the coins one by one (for demos), or show them all again.
  view->addAction(tr("Next c&oin"), QKeySequence(Qt::Key_Period), this, [this] {
    polar_->stopCoinAnimation();
    const int shown = polar_->visibleCoinCount();
    polar_->setVisibleCoinCount(shown >= polar_->coinCount() ? 1 : shown + 1);
  });
  view->addAction(tr("All coins"), QKeySequence(Qt::Key_Comma), this, [this] {
    polar_->stopCoinAnimation();
    polar_->setVisibleCoinCount(-1);
  });
  view->addAction(tr("Demo &mode"), QKeySequence(Qt::Key_F11), this, &MainWindow::toggleDemoMode);
  QMenu* layers = view->addMenu(tr("Polar &layers"));
  const QStringList names = {tr("Coin starts"), tr("Drops"), tr("Entrances"), tr("Exploration"), tr("Ejected"),
                             tr("Stuck"), tr("I_1 candidates"), tr("Candidates"), tr("5 / 10 m lines"),
                             tr("Ground truth")};
  for (int l = 0; l < PolarView::LayerCount; ++l) {
    QAction* a = layers->addAction(names.value(l));
    a->setCheckable(true);
    a->setChecked(polar_->layerVisible(static_cast<PolarView::Layer>(l)));
    connect(a, &QAction::toggled, this, [this, l](bool on) { polar_->setLayerVisible(static_cast<PolarView::Layer>(l), on); });
  }
  QMenu* colour = view->addMenu(tr("3D &colour"));
  colour->addAction(tr("By &height"), this, [this] { cloud_->setColorMode(CloudView::ColorMode::Height); });
  colour->addAction(tr("By &stage (ground inliers)"), this, [this] { cloud_->setColorMode(CloudView::ColorMode::Stage); });
  colour->addAction(tr("By &RGB"), this, [this] { cloud_->setColorMode(CloudView::ColorMode::Rgb); });
  QMenu* camera = view->addMenu(tr("3D ca&mera"));
  camera->addAction(tr("&Top"), QKeySequence(Qt::Key_T), this, [this] { cloud_->setCameraPreset(CloudView::CameraPreset::Top); });
  camera->addAction(tr("&Side"), QKeySequence(Qt::Key_S), this, [this] { cloud_->setCameraPreset(CloudView::CameraPreset::Side); });
  camera->addAction(tr("Se&nsor"), QKeySequence(Qt::Key_V), this, [this] { cloud_->setCameraPreset(CloudView::CameraPreset::Sensor); });
  for (double size : {1.0, 2.0, 4.0})
    view->addAction(tr("3D point size %1").arg(size), this, [this, size] { cloud_->setPointSize(size); });
}

void MainWindow::loadFrame(const QString& path) {
  // Off the GUI thread; a progress dialog with cancel appears if it is slow.
  loader_->load(path);
  progress_->setLabelText(tr("Loading %1 ...").arg(QFileInfo(path).fileName()));
  QTimer::singleShot(400, this, [this] {
    if (loader_->busy()) progress_->show();
  });
}

void MainWindow::showFrame(const LoadedFrame& f) {
  progress_->hide();
  truth_ = f.truth;
  if (truth_) polar_->setGroundTruth(*truth_), cloud_->setGroundTruth(*truth_);
  else polar_->clearGroundTruth(), cloud_->setGroundTruth({});
  runner_.setFrame(f.cloud);
  runner_.runNow(model_->params());
  setWindowTitle("OrchardLab - " + QFileInfo(f.path).fileName());
  addRecent(f.path);
}

void MainWindow::loadDemoScene() {
  OrchardSceneOptions o;
  o.layout = orchardLayout("plum-winter");
  o.cameraYawDeg = 35;
  SyntheticFrame f = renderOrchard(o);
  truth_ = f.truth;
  polar_->setGroundTruth(f.truth);
  cloud_->setGroundTruth(f.truth);
  runner_.setFrame(std::make_shared<const PointCloud>(std::move(f.cloud)));
  runner_.runNow(model_->params());
  setWindowTitle("OrchardLab - built-in synthetic plum orchard (winter)");
}

void MainWindow::showRun(TrunkSnapshotPtr s, const orchard::RunReport& report) {
  const bool first = !polar_->levelCount();
  polar_->setSnapshot(s);
  if (first) {
    polar_->showLevel(polar_->levelCount() - 1);  // I_N: where the candidates are
    polar_->fitImage();
  }
  cloud_->setCloud(*s->cloud, s->groundFromInput, s->groundIndices);
  cloud_->setDetections(s->selection.detections);
  table_->setDetections(s->selection.detections);
  // Like the paper's Table III: each stage's time, then the counts.
  QStringList parts;
  int trees = 0;
  for (const auto& d : s->selection.detections) trees += d.accepted;
  for (const auto& st : report.stages)
    parts << QString("%1 %2 ms%3").arg(QString::fromStdString(st.id)).arg(st.ms, 0, 'f', 1).arg(st.reused ? "*" : "");
  status_->setText(tr("%1 | total %2 ms | ground %3 | candidates %4 | trees %5  (* cached)")
                       .arg(parts.join("  "))
                       .arg(report.totalMs(), 0, 'f', 1)
                       .arg(s->groundIndices.size())
                       .arg(s->selection.detections.size())
                       .arg(trees));
  if (!screenshot_.isEmpty()) {
    const QString out = screenshot_;
    screenshot_.clear();
    QTimer::singleShot(500, this, [this, out] {
      const bool ok = grab().save(out, "PNG");
      if (!ok) reportError(tr("cannot write %1").arg(out));
      QApplication::exit(ok ? 0 : 1);
    });
  }
}

void MainWindow::saveScreenshot(QWidget* what) {
  const QString p = QFileDialog::getSaveFileName(this, tr("Save as PNG"), {}, tr("PNG images (*.png)"));
  if (p.isEmpty()) return;
  const QImage image = what == cloud_ ? cloud_->grabImage() : what->grab().toImage();
  if (!image.save(p, "PNG")) reportError(tr("cannot write %1").arg(p));
}

void MainWindow::toggleDemoMode() {
  demo_ = !demo_;
  QFont f = QApplication::font();
  f.setPointSizeF(f.pointSizeF() * (demo_ ? 1.6 : 1 / 1.6));
  QApplication::setFont(f);
  if (demo_) {
    showFullScreen();
    polar_->startCoinAnimation();
    demoTimer_->start();
  } else {
    showNormal();
    demoTimer_->stop();
    polar_->stopCoinAnimation();
  }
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
  statusBar()->showMessage(message, 10000);
  if (screenshot_.isEmpty() && isVisible()) QMessageBox::warning(this, tr("OrchardLab"), message);
}

void MainWindow::closeEvent(QCloseEvent* event) {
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
