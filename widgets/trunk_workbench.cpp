#include "trunk_workbench.h"

#include <QAction>
#include <QFileDialog>
#include <QMenu>
#include <QSplitter>

#include "cloud_view.h"
#include "detection_table.h"
#include "param_model.h"
#include "polar_view.h"
#include "selection_link.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_pipeline.h"

namespace orchard::gui {

TrunkWorkbench::TrunkWorkbench() {
  const auto& pipeline = trunks::trunkPipeline();
  model_ = new ParamModel(pipeline.defaultParams(), "trunks", this);
  polar_ = new PolarView;
  cloud_ = new CloudView;
  table_ = new DetectionTable;
  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(polar_);
  split->addWidget(cloud_);
  split->setSizes({900, 600});  // the polar image is wide: bearing x range
  views_ = split;
  new SelectionLink(polar_, table_, cloud_, this);  // one selection across the three views
  // Parameter edits re-run (debounced) from the stage that owns the key.
  connect(model_, &ParamModel::changed, this, [this] { runner_.requestRun(model_->params()); });
  connect(model_, &ParamModel::error, this, &TrunkWorkbench::failed);
  connect(&runner_, &TrunkRunner::finished, this, &TrunkWorkbench::showRun);
  connect(&runner_, &TrunkRunner::failed, this, &TrunkWorkbench::failed);
}

// The views are handed to the window, which parents (and deletes) them; the
// ones it did not take are ours.
TrunkWorkbench::~TrunkWorkbench() {
  if (!views_->parent()) delete views_;
  if (!table_->parent()) delete table_;
}

std::vector<ParamGroup> TrunkWorkbench::paramGroups() const { return paramGroupsOf(trunks::trunkPipeline()); }

QWidget* TrunkWorkbench::detailView() { return table_; }

void TrunkWorkbench::populateViewMenu(QMenu* view) {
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
  view->addSeparator();
  const auto save = [this](const QImage& image) {
    const QString p = QFileDialog::getSaveFileName(nullptr, tr("Save as PNG"), {}, tr("PNG images (*.png)"));
    if (!p.isEmpty() && !image.save(p, "PNG")) emit failed(tr("cannot write %1").arg(p));
  };
  view->addAction(tr("Save &polar view as PNG..."), this, [this, save] { save(polar_->grab().toImage()); });
  view->addAction(tr("Save 3D &view as PNG..."), this, [this, save] { save(cloud_->grabImage()); });
}

LoadedFrame TrunkWorkbench::demoFrame() {
  OrchardSceneOptions o;
  o.layout = orchardLayout("plum-winter");
  o.cameraYawDeg = 35;
  SyntheticFrame f = renderOrchard(o);
  LoadedFrame frame;
  frame.path = tr("built-in synthetic plum orchard (winter)");
  frame.truth = f.truth;
  frame.cloud = std::make_shared<const PointCloud>(std::move(f.cloud));
  return frame;
}

void TrunkWorkbench::setFrame(const LoadedFrame& f) {
  if (f.truth) polar_->setGroundTruth(*f.truth), cloud_->setGroundTruth(*f.truth);
  else polar_->clearGroundTruth(), cloud_->setGroundTruth({});
  runner_.setFrame(f.cloud);
  runner_.runNow(model_->params());
}

void TrunkWorkbench::setDemoMode(bool on) {
  if (on) polar_->startCoinAnimation();
  else polar_->stopCoinAnimation();
}

void TrunkWorkbench::demoTick() { polar_->startCoinAnimation(); }

void TrunkWorkbench::showRun(TrunkSnapshotPtr s, const orchard::RunReport& report) {
  polar_->setSnapshot(s);
  if (!fitted_) {
    polar_->showLevel(polar_->levelCount() - 1);  // I_N: where the candidates are
    polar_->fitImage();
    fitted_ = true;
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
  emit runFinished(tr("%1 | total %2 ms | ground %3 | candidates %4 | trees %5  (* cached)")
                       .arg(parts.join("  "))
                       .arg(report.totalMs(), 0, 'f', 1)
                       .arg(s->groundIndices.size())
                       .arg(s->selection.detections.size())
                       .arg(trees));
}

}  // namespace orchard::gui
