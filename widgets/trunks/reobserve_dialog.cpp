#include "trunks/reobserve_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QRegularExpression>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QStandardPaths>
#include <QVBoxLayout>

#include <cmath>

#include "annotation/frame_truth.h"
#include "forestry/stem_map.h"
#include "io/cloud_io.h"
#include "synth/reobserve_frame.h"
#include "synth/sensor_presets.h"
#include "trunks/pose_map_view.h"

namespace orchard::gui {

namespace {

QDoubleSpinBox* spin(double lo, double hi, double step, int decimals, const QString& suffix) {
  auto* s = new QDoubleSpinBox;
  s->setRange(lo, hi);
  s->setSingleStep(step);
  s->setDecimals(decimals);
  s->setSuffix(suffix);
  s->setKeyboardTracking(false);
  return s;
}

// "-1.5" -> "-1.5", "2.00" -> "2": short, sortable, file-name safe.
QString number(double v) { return QString::number(std::round(v * 10) / 10, 'f', 1).remove(QRegularExpression("\\.0$")); }

}  // namespace

ReobserveDialog::ReobserveDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("View the scan as a sensor"));
  setModal(false);
  setObjectName("reobserveDialog");
  map_ = new PoseMapView;
  sensor_ = new QComboBox;
  for (const auto& p : orchard::sensorPresets()) sensor_->addItem(QString::fromStdString(p.label), QString::fromStdString(p.id));
  x_ = spin(-1e7, 1e7, 0.5, 2, tr(" m"));
  y_ = spin(-1e7, 1e7, 0.5, 2, tr(" m"));
  height_ = spin(0.1, 20, 0.1, 2, tr(" m"));
  height_->setValue(1.0);
  yaw_ = spin(-180, 180, 5, 1, tr("°"));
  yaw_->setWrapping(true);
  pitch_ = spin(-45, 80, 1, 1, tr("°"));
  pitch_->setValue(10);
  seed_ = new QSpinBox;
  seed_->setRange(1, 1000000);
  seed_->setValue(1);
  x_->setToolTip(tr("Position in the scan's coordinates (a click on the map)"));
  height_->setToolTip(tr("Height of the sensor above the ground under it"));
  yaw_->setToolTip(tr("Heading, counter-clockwise from the scan's +x (a drag on the map)"));
  pitch_->setToolTip(tr("Downward pitch"));
  seed_->setToolTip(tr("Seed of the sensor's noise and dropouts: the same seed gives the same view"));
  auto* form = new QFormLayout;
  form->addRow(tr("Sensor"), sensor_);
  form->addRow(tr("x"), x_);
  form->addRow(tr("y"), y_);
  form->addRow(tr("Height above ground"), height_);
  form->addRow(tr("Heading"), yaw_);
  form->addRow(tr("Pitch (down)"), pitch_);
  form->addRow(tr("Seed"), seed_);
  go_ = new QPushButton(tr("View it as a sensor"));
  go_->setObjectName("reobserveButton");
  go_->setDefault(true);
  derive_ = new QPushButton(tr("Derive the tree map from the scan"));
  derive_->setObjectName("deriveTreeMap");
  derive_->setToolTip(tr("Stems of the breast-height slice (1.0-1.6 m above the ground), a circle fitted to each: "
                         "the ground truth carried into the views"));
  status_ = new QLabel;
  status_->setWordWrap(true);
  status_->setObjectName("reobserveStatus");
  auto* side = new QVBoxLayout;
  auto* hint = new QLabel(tr("On the map: click to place the sensor, drag from there to aim it; the wheel zooms."));
  hint->setWordWrap(true);
  side->addWidget(hint);
  side->addLayout(form);
  side->addWidget(go_);
  side->addWidget(derive_);
  side->addWidget(status_);
  side->addStretch(1);
  auto* close = new QDialogButtonBox(QDialogButtonBox::Close);
  side->addWidget(close);
  auto* row = new QHBoxLayout(this);
  row->addWidget(map_, 1);
  row->addLayout(side);
  resize(980, 620);

  connect(close, &QDialogButtonBox::rejected, this, &QDialog::hide);
  connect(go_, &QPushButton::clicked, this, &ReobserveDialog::reobserve);
  connect(derive_, &QPushButton::clicked, this, &ReobserveDialog::deriveTreeMap);
  connect(map_, &PoseMapView::poseEdited, this, [this](double x, double y, double yaw) {
    const QSignalBlocker bx(x_), by(y_), byaw(yaw_);
    x_->setValue(x);
    y_->setValue(y);
    yaw_->setValue(yaw);
    syncMap();
  });
  for (QDoubleSpinBox* s : {x_, y_, yaw_}) connect(s, &QDoubleSpinBox::valueChanged, this, &ReobserveDialog::syncMap);
  connect(sensor_, &QComboBox::currentIndexChanged, this, &ReobserveDialog::syncMap);
}

void ReobserveDialog::setScan(const QString& path, std::shared_ptr<const orchard::PointCloud> scan,
                              const std::optional<orchard::FrameTruth>& treeMap) {
  path_ = path;
  scan_ = std::move(scan);
  treeMap_ = treeMap;
  map_->setScan(scan_, treeMap_);
  const QRectF b = map_->scanBounds();
  status_->setText(treeMap_ ? tr("The scan's tree map (%1 trees) is carried into the view.").arg(treeMap_->trunks.size())
                            : tr("The scan has no tree map (sidecar): derive one from the scan, or the view will "
                                 "have no ground truth."));
  if (!b.isNull()) setPose(b.left() - 1.0, b.center().y(), height_->value(), 0, pitch_->value());
}

void ReobserveDialog::setPose(double x, double y, double heightAboveGround, double yawDeg, double pitchDeg) {
  const QSignalBlocker bx(x_), by(y_), byaw(yaw_);
  x_->setValue(x);
  y_->setValue(y);
  height_->setValue(heightAboveGround);
  yaw_->setValue(yawDeg);
  pitch_->setValue(pitchDeg);
  syncMap();
}

void ReobserveDialog::setSensor(const QString& presetId) {
  const int i = sensor_->findData(presetId);
  if (i >= 0) sensor_->setCurrentIndex(i);
}

orchard::SensorPose ReobserveDialog::pose() const {
  return {x_->value(), y_->value(), height_->value(), yaw_->value(), pitch_->value()};
}

QString ReobserveDialog::sensorId() const { return sensor_->currentData().toString(); }

orchard::VirtualCamera ReobserveDialog::camera() const { return orchard::sensorPreset(sensorId().toStdString()).camera; }

void ReobserveDialog::syncMap() {
  const orchard::VirtualCamera c = camera();
  map_->setSensor(x_->value(), y_->value(), yaw_->value(), c.hfovDeg, c.maxRange);
}

QString ReobserveDialog::outputPath() const {
  const QFileInfo scan(path_);
  QString dir = scan.absolutePath();
  if (path_.isEmpty() || !QFileInfo(dir).isWritable())  // a read-only data folder stays untouched
    dir = QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) + "/reobserved";
  const QString stem = path_.isEmpty() ? QStringLiteral("scan") : scan.completeBaseName();
  return QDir(dir).filePath(QStringLiteral("%1.view-%2-x%3-y%4-h%5-yaw%6-pitch%7-seed%8.pcd")
                                .arg(stem, sensorId(), number(x_->value()), number(y_->value()), number(height_->value()),
                                     number(yaw_->value()), number(pitch_->value()))
                                .arg(seed_->value()));
}

void ReobserveDialog::setBusy(bool busy) {
  busy_ = busy;
  go_->setEnabled(!busy);
  derive_->setEnabled(!busy);
}

void ReobserveDialog::deriveTreeMap() {
  if (busy_ || !scan_) return;
  setBusy(true);
  status_->setText(tr("Deriving the tree map…"));
  auto scan = scan_;
  const std::string name = path_.isEmpty() ? std::string("the built-in scene") : QFileInfo(path_).fileName().toStdString();
  jobs_.start([this, scan, name]() -> BackgroundJobs::Handback {
    QString error;
    std::optional<orchard::FrameTruth> map;
    try {
      map = orchard::forestry::stemMapTruth(orchard::forestry::mapStems(*scan), name);
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    return [this, map, error] {
      setBusy(false);
      if (!error.isEmpty()) {
        status_->setText(tr("No tree map: %1").arg(error));
        emit failed(tr("Tree map: %1").arg(error));
        return;
      }
      treeMap_ = map;
      map_->setScan(scan_, treeMap_);
      syncMap();
      status_->setText(tr("Derived %1 stems from the scan's breast-height slice; they are carried into the view.")
                           .arg(map->trunks.size()));
      emit treeMapReady(static_cast<int>(map->trunks.size()));
    };
  });
}

void ReobserveDialog::reobserve() {
  if (busy_ || !scan_) return;
  setBusy(true);
  status_->setText(tr("Re-observing…"));
  const QString out = outputPath();
  const double x = x_->value(), y = y_->value(), h = height_->value(), yaw = yaw_->value(), pitch = pitch_->value();
  const auto seed = static_cast<std::uint64_t>(seed_->value());
  const orchard::VirtualCamera cam = camera();
  const QString source = tr("re-observed from %1 (%2 at x %3, y %4, %5 m above ground, heading %6°, pitch %7°, seed %8)")
                             .arg(path_.isEmpty() ? tr("the built-in scene") : QFileInfo(path_).fileName(), sensorId())
                             .arg(x).arg(y).arg(h).arg(yaw).arg(pitch).arg(seed);
  auto scan = scan_;
  auto map = treeMap_;
  jobs_.start([this, scan, map, out, x, y, h, yaw, pitch, seed, cam, source]() -> BackgroundJobs::Handback {
    QString error;
    int trees = -1;
    try {
      orchard::SensorPose pose{x, y, orchard::groundHeightAt(*scan, x, y) + h, yaw, pitch};
      orchard::ReobservedFrame f = orchard::reobserveFrame(*scan, map, pose, cam, seed);
      QDir().mkpath(QFileInfo(out).absolutePath());
      orchard::saveCloud(f.cloud, out.toStdString());
      if (f.truth) {
        f.truth->source = source.toStdString();
        f.truth->frame = QFileInfo(out).fileName().toStdString();
        orchard::saveFrameTruth(*f.truth, orchard::sidecarPathFor(out.toStdString()));
        trees = static_cast<int>(f.truth->trunks.size());
      }
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    return [this, out, error, trees] {
      setBusy(false);
      if (!error.isEmpty()) {
        status_->setText(tr("Not re-observed: %1").arg(error));
        emit failed(tr("View it as a sensor: %1").arg(error));
        return;
      }
      status_->setText(trees >= 0 ? tr("Written %1 with %2 trees of the map in view.").arg(QFileInfo(out).fileName()).arg(trees)
                                  : tr("Written %1.").arg(QFileInfo(out).fileName()));
      emit created(out);
    };
  });
}

}  // namespace orchard::gui
