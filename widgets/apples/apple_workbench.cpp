#include "apples/apple_workbench.h"

#include <QColor>
#include <QEvent>
#include <QFileInfo>
#include <QHeaderView>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <algorithm>

#include "common/detection_status.h"
#include <QTextBrowser>
#include <QTimer>
#include <QUndoView>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "common/annotation_document.h"
#include "apples/apple_image_view.h"
#include "apples/apple_annotation.h"
#include "apples/apple_eval.h"
#include "common/cloud_view.h"
#include "common/dataset_scorer.h"
#include "common/param_model.h"
#include "registry/pipelines.h"
#include "rgbd/rgbd_io.h"
#include "synth/apple_camera.h"

namespace orchard::gui {
namespace {

// The 3D view's frame is z-up with x forward (as the trunk pipeline's ground
// frame, so its camera presets fit); apples live in the camera frame (x
// right, y down, z forward).
Eigen::Isometry3f viewFromCamera() {
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return t;
}

std::uint32_t rgbOf(const QColor& c) {
  return (static_cast<std::uint32_t>(c.red()) << 16) | (static_cast<std::uint32_t>(c.green()) << 8) |
         static_cast<std::uint32_t>(c.blue());
}

const QColor kAll(95, 100, 108), kDistance(80, 130, 210), kColour(225, 60, 60), kDetection(40, 220, 70),
    kTruth(40, 140, 255), kSelected(255, 230, 0), kRejected(255, 40, 40);
constexpr double kRejectedMatch = 0.01;  // m, as the image view

}  // namespace

AppleWorkbench::AppleWorkbench() : AnnotatedWorkbench(orchard::pipelineById("apples")) {
  image_ = new AppleImageView;
  cloud_ = new CloudView;
  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(image_);
  split->addWidget(cloud_);
  split->setSizes({800, 600});
  views_ = split;
  views_->installEventFilter(this);  // the demo frame on first show (see eventFilter)

  table_ = new QTableWidget(0, 8);
  table_->setHorizontalHeaderLabels({tr("Status"), tr("Apple"), tr("x mm"), tr("y mm"), tr("z mm"), tr("Diameter mm"),
                                     tr("Points"), tr("Inliers")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  filter_ = new StatusFilter(table_, kStatusColumn);
  metrics_ = new QTextBrowser;
  metrics_->setOpenLinks(false);
  details_ = new QTabWidget;
  details_->addTab(tableWithFilter(table_, filter_), tr("Detections"));
  wireScoring(details_, 1);  // Metrics (▲/▼) and Sweep
  details_->addTab(metrics_, tr("Tables"));
  auto* history = new QUndoView(&undo_);
  history->setEmptyLabel(tr("<opened>"));
  details_->addTab(history, tr("History"));

  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    if (syncing_) return;
    const auto rows = table_->selectionModel()->selectedRows();
    const int row = rows.isEmpty() ? -1 : rows.front().row();
    const int detections = snapshot_ ? static_cast<int>(snapshot_->apples.size()) : 0;
    if (row < detections) return selectDetection(row);
    selectDetection(-1);  // a missed-truth row: its truth apple
    selectApple(table_->item(row, 1)->data(Qt::UserRole).toInt());
  });
  connect(image_, &AppleImageView::truthSelected, this, &AppleWorkbench::selectApple);
  connect(image_, &AppleImageView::detectionSelected, this, &AppleWorkbench::selectDetection);
  connect(image_, &AppleImageView::addRequested, this, &AppleWorkbench::addAppleAt);
  connect(doc_, &AnnotationDocument::changed, this, &AppleWorkbench::showTruth);
  connect(model_, &ParamModel::changed, this, [this] { runner_.requestRun(model_->params()); });
  connect(&runner_, &AppleRunner::finished, this, &AppleWorkbench::showRun);
  connect(&runner_, &AppleRunner::failed, this, &AppleWorkbench::failed);
}

// The window parents (and deletes) the views it took; the others are ours.
AppleWorkbench::~AppleWorkbench() {
  if (!views_->parent()) delete views_;
  if (!details_->parent()) delete details_;
}

QWidget* AppleWorkbench::detailView() { return details_; }

bool AppleWorkbench::eventFilter(QObject* watched, QEvent* event) {
  // The window shows only the first pipeline's demo; this one brings its own
  // scene the first time it is shown without a frame (queued: after the show).
  if (watched == views_ && event->type() == QEvent::Show && !haveFrame_)
    QTimer::singleShot(0, this, [this] {
      if (!haveFrame_) setFrame(demoFrame());
    });
  return PipelineWorkbench::eventFilter(watched, event);
}

LoadedFrame AppleWorkbench::demoFrame() {
  AppleTreeOptions o;
  o.seed = 1;  // the default camera: the paper's Kinect, 640 x 480
  SyntheticAppleFrame f = renderAppleTree(o);
  LoadedFrame frame;
  frame.path = tr("built-in synthetic apple tree (seed 1)");
  frame.cloud = std::make_shared<const PointCloud>(rgbdToCloud(f.frame));
  frame.rgbd = std::make_shared<const RgbdFrame>(std::move(f.frame));
  FrameTruth truth;
  truth.source = "synthetic apple tree, seed 1";
  truth.apples = std::move(f.truth);
  frame.truth = std::move(truth);
  return frame;
}

void AppleWorkbench::setFrame(const LoadedFrame& f) {
  haveFrame_ = true;
  selectedTruth_ = selectedDetection_ = -1;
  metricsPanel()->resetFrameBaseline();
  image_->setSelectedTruth(-1);
  openAnnotations(f);  // commits the previous frame
  if (f.rgbd) runner_.setRgbd(f.rgbd);
  else if (f.cloud) runner_.setCloud(f.cloud);
  else {
    emit failed(tr("%1: the frame has neither images nor a cloud").arg(f.path));
    return;
  }
  runner_.runNow(model_->params());
}


void AppleWorkbench::showRun(AppleSnapshotPtr s) {
  snapshot_ = s;
  selectedDetection_ = -1;  // indices of the previous run mean nothing now
  image_->setSnapshot(s);
  fillTable(nullptr);  // statuses follow from scoreFrame (frameScored)
  showCloud();
  showSpheres();
  showMetrics();
  scoreFrame();
  // Like the paper's Table 4: each phase's time, then the counts.
  QStringList parts;
  for (const auto& st : s->report.stages)
    parts << QString("%1 %2 ms%3").arg(QString::fromStdString(st.id)).arg(st.ms, 0, 'f', 1).arg(st.reused ? "*" : "");
  emit runFinished(tr("%1 | total %2 ms | P_d %3 | P_r %4 | clusters %5 | circles %6 | apples %7  (* cached)")
                       .arg(parts.join("  "))
                       .arg(s->report.totalMs(), 0, 'f', 1)
                       .arg(s->distanceKept.size())
                       .arg(s->colorKept.size())
                       .arg(s->clusters.size())
                       .arg(s->circles.size())
                       .arg(s->apples.size()));
}

// One row per detection, its status from the frame's score (matched, false
// positive, or only "accepted" when the frame has no ground truth or does not
// label every fruit), then the truth apples nothing matched.
void AppleWorkbench::fillTable(const orchard::Evaluation* evaluation) {
  syncing_ = true;
  table_->clearContents();
  const int n = snapshot_ ? static_cast<int>(snapshot_->apples.size()) : 0;
  const auto* e = evaluation ? &std::any_cast<const apples::AppleEvaluation&>(*evaluation) : nullptr;
  const orchard::AppleTruthList& truth = doc_->truth().apples;
  std::vector<DetectionStatus> status(static_cast<std::size_t>(n), DetectionStatus::Accepted);
  std::vector<int> missed;
  if (e) {
    const apples::AppleEvalOptions defaults;  // the options evaluateOpenFrame leaves as they are
    for (const auto& m : e->matches) {
      if (m.detection < 0 || m.detection >= n || m.truth < 0 || m.truth >= static_cast<int>(truth.size())) continue;
      const std::string& kind = truth[static_cast<std::size_t>(m.truth)].kind;
      const bool ignored = std::find(defaults.ignoredKinds.begin(), defaults.ignoredKinds.end(), kind) != defaults.ignoredKinds.end();
      status[static_cast<std::size_t>(m.detection)] = ignored ? DetectionStatus::DontCare : DetectionStatus::Matched;
    }
    for (int d : e->falsePositiveIndices)
      if (d >= 0 && d < n) status[static_cast<std::size_t>(d)] = DetectionStatus::FalsePositive;
    for (int t : e->missed)
      if (t >= 0 && t < static_cast<int>(truth.size())) missed.push_back(t);
  }
  table_->setRowCount(n + static_cast<int>(missed.size()));
  const auto put = [this](int row, DetectionStatus st, const QStringList& cells) {
    table_->setItem(row, kStatusColumn, statusItem(st));
    for (int c = 0; c < cells.size(); ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      if (st == DetectionStatus::MissedTruth || st == DetectionStatus::FalsePositive) item->setForeground(statusColour(st));
      table_->setItem(row, c + 1, item);
    }
  };
  const auto mm = [](double m) { return QString::number(m * 1000, 'f', 1); };
  for (int i = 0; i < n; ++i) {
    const auto& a = snapshot_->apples[static_cast<std::size_t>(i)];
    put(i, status[static_cast<std::size_t>(i)],
        {QString::number(i), mm(a.centre.x()), mm(a.centre.y()), mm(a.centre.z()), mm(a.diameter),
         QString::number(a.indices.size()), QString::number(a.inliers)});
  }
  for (std::size_t k = 0; k < missed.size(); ++k) {
    const orchard::AppleTruth& a = truth[static_cast<std::size_t>(missed[k])];
    const int row = n + static_cast<int>(k);
    put(row, DetectionStatus::MissedTruth,
        {tr("truth %1").arg(a.id.empty() ? QString::number(missed[k]) : QString::fromStdString(a.id)),
         mm(a.centre.x()), mm(a.centre.y()), mm(a.centre.z()), a.diameter > 0 ? mm(a.diameter) : QStringLiteral("–"),
         QStringLiteral("–"), QStringLiteral("–")});
    table_->item(row, 1)->setData(Qt::UserRole, missed[k]);  // which truth apple the row is
  }
  filter_->apply();
  if (selectedDetection_ >= 0 && selectedDetection_ < n) table_->selectRow(selectedDetection_);
  syncing_ = false;
}

void AppleWorkbench::showCloud() {
  if (!snapshot_ || !snapshot_->cloud) {
    cloud_->clear();
    shownCloud_.reset();
    return;
  }
  const AppleSnapshot& s = *snapshot_;
  if (s.cloud != shownCloud_) {  // a parameter change keeps the points: only colours change
    cloud_->setCloud(*s.cloud, viewFromCamera());
    shownCloud_ = s.cloud;
  }
  if (!stageColours_) {
    cloud_->setPointColors({});
    cloud_->setColorMode(CloudView::ColorMode::Rgb);
    return;
  }
  // Later stages paint over earlier ones: all, P_d, P_r, then each cluster.
  std::vector<std::uint32_t> colours(s.cloud->size(), rgbOf(kAll));
  const auto paint = [&](const apples::IndexList& idx, std::uint32_t c) {
    for (std::uint32_t i : idx)
      if (i < colours.size()) colours[i] = c;
  };
  paint(s.distanceKept, rgbOf(kDistance));
  paint(s.colorKept, rgbOf(kColour));
  for (std::size_t c = 0; c < s.clusters.size(); ++c)  // golden-angle hues: neighbours differ
    paint(s.clusters[c], rgbOf(QColor::fromHsv(static_cast<int>((c * 137 + 40) % 360), 190, 255)));
  cloud_->setPointColors(colours);
}

void AppleWorkbench::showSpheres() {
  std::vector<CloudView::SphereMark> marks;
  const FrameTruth& t = doc_->truth();
  if (snapshot_)
    for (std::size_t i = 0; i < snapshot_->apples.size(); ++i) {
      const auto& a = snapshot_->apples[i];
      bool rejected = false;
      for (const auto& r : t.rejected) rejected |= r.object == "apple" && (r.position - a.centre).norm() < kRejectedMatch;
      const QColor c = static_cast<int>(i) == selectedDetection_ ? kSelected : rejected ? kRejected : kDetection;
      // A little larger than the fit and translucent: the fruit's points lie on
      // the sphere and would hide it (or fight it for depth).
      marks.push_back({a.centre, a.diameter / 2 + 0.003, c, false, 0.55});
    }
  for (std::size_t i = 0; i < t.apples.size(); ++i) {
    const auto& a = t.apples[i];
    if (!a.centreKnown || !(a.diameter > 0)) continue;  // an estimated centre is not drawn as if exact
    marks.push_back({a.centre, a.diameter / 2 + 0.006, static_cast<int>(i) == selectedTruth_ ? kSelected : kTruth, true, 1});
  }
  cloud_->setSpheres(marks);
}

void AppleWorkbench::showTruth() {
  const FrameTruth& t = doc_->truth();
  if (selectedTruth_ >= static_cast<int>(t.apples.size())) selectedTruth_ = -1;
  image_->setGroundTruth(t);
  image_->setSelectedTruth(selectedTruth_);
  showSpheres();
  showMetrics();
}

std::string AppleWorkbench::frameMarkdown() const {
  if (!snapshot_) return {};
  std::vector<apples::DetectedApple> detected;
  for (const auto& a : snapshot_->apples) detected.push_back({a.centre, a.diameter, a.u, a.v});
  apples::AppleEvalOptions o;
  o.exhaustiveTruth = doc_->truth().exhaustive;
  const apples::AppleEvaluation e = apples::evaluateApples(detected, doc_->truth().apples, o);  // throws on NaN
  return apples::appleEvaluationMarkdown(e, tr("Apple detection performance").toStdString());
}

std::optional<orchard::Evaluation> AppleWorkbench::evaluateOpenFrame() const {
  if (!snapshot_ || doc_->truth().apples.empty()) return std::nullopt;
  std::vector<apples::DetectedApple> detected;
  for (const auto& a : snapshot_->apples) detected.push_back({a.centre, a.diameter, a.u, a.v});
  apples::AppleEvalOptions o;
  o.exhaustiveTruth = doc_->truth().exhaustive;
  return orchard::Evaluation(apples::evaluateApples(detected, doc_->truth().apples, o));
}

// Misses by their box centre, false detections by their pixel, in image
// order (top to bottom): where the user looks for them.
std::vector<MetricsPanel::ErrorItem> AppleWorkbench::frameErrors(const orchard::Evaluation& evaluation) const {
  const auto& e = std::any_cast<const apples::AppleEvaluation&>(evaluation);
  const auto& truth = doc_->truth().apples;
  std::vector<MetricsPanel::ErrorItem> out;
  for (int i : e.missed) {
    if (i < 0 || i >= static_cast<int>(truth.size())) continue;
    const AppleTruth& t = truth[static_cast<std::size_t>(i)];
    const double u = t.box ? 0.5 * (t.box->u0 + t.box->u1) : NAN, v = t.box ? 0.5 * (t.box->v0 + t.box->v1) : NAN;
    out.push_back({tr("missed apple %1 (%2 mm) at pixel %3, %4")
                       .arg(QString::fromStdString(t.id.empty() ? std::to_string(i) : t.id))
                       .arg(t.diameter * 1000, 0, 'f', 0)
                       .arg(u, 0, 'f', 0)
                       .arg(v, 0, 'f', 0),
                   u, v, true, i, std::isfinite(v) ? v : 0});
  }
  for (int i : e.falsePositiveIndices) {
    if (!snapshot_ || i < 0 || i >= static_cast<int>(snapshot_->apples.size())) continue;
    const auto& a = snapshot_->apples[static_cast<std::size_t>(i)];
    out.push_back({tr("false positive %1 (%2 mm) at pixel %3, %4")
                       .arg(i)
                       .arg(a.diameter * 1000, 0, 'f', 0)
                       .arg(a.u, 0, 'f', 0)
                       .arg(a.v, 0, 'f', 0),
                   a.u, a.v, false, i, std::isfinite(a.v) ? a.v : 0});
  }
  return out;
}

void AppleWorkbench::frameScored(const orchard::Evaluation* evaluation) { fillTable(evaluation); }

void AppleWorkbench::jumpTo(const MetricsPanel::ErrorItem& error) {
  if (error.missed) selectApple(error.index);
  else selectDetection(error.index);
}

void AppleWorkbench::datasetScored(const DatasetScore& score) {
  datasetText_.clear();
  // One frame: its own tables say it all.
  if (score.total && score.perFrame.size() >= 2)
    datasetText_ = QString::fromStdString(pipeline().evaluationMarkdown(
        *score.total, tr("Whole dataset (%1 of %2 frames annotated)")
                          .arg(score.annotatedFrames)
                          .arg(score.perFrame.size())
                          .toStdString()));
  showMetrics();
}

void AppleWorkbench::showMetrics() {
  if (!snapshot_) {
    metrics_->setPlainText(tr("The pipeline has not run yet."));
    return;
  }
  QString text;
  try {
    text = QString::fromStdString(frameMarkdown());
  } catch (const std::exception& e) {
    metrics_->setPlainText(tr("No metrics: %1").arg(QString::fromStdString(e.what())));
    return;
  }
  if (doc_->truth().apples.empty())
    text += tr("\n\nThis frame has no ground truth: double-click a fruit to add an apple, or select a detection "
               "and press G to accept it.");
  if (!doc_->truth().exhaustive) text += tr("\n\nThe truth labels only some fruits: unmatched detections are unlabelled, FPR undefined.");
  if (!datasetText_.isEmpty()) text += "\n\n" + datasetText_;
  metrics_->setMarkdown(text);
}

void AppleWorkbench::selectApple(int index) {
  if (index < -1 || index >= static_cast<int>(doc_->truth().apples.size())) index = -1;
  selectedTruth_ = index;
  image_->setSelectedTruth(index);
  showSpheres();
}

void AppleWorkbench::selectDetection(int index) {
  const int n = snapshot_ ? static_cast<int>(snapshot_->apples.size()) : 0;
  if (index < -1 || index >= n) index = -1;
  selectedDetection_ = index;
  image_->highlightDetection(index);
  syncing_ = true;
  if (index < 0) table_->clearSelection();
  else table_->selectRow(index);
  syncing_ = false;
  showSpheres();
}

void AppleWorkbench::setDefaultDiameter(double metres) {
  if (std::isfinite(metres) && metres > 0) defaultDiameter_ = metres;
}

void AppleWorkbench::setTruthExhaustive(bool on) { doc_->setExhaustive(on); }  // undoable; showTruth re-scores

void AppleWorkbench::setStageColours(bool on) {
  stageColours_ = on;
  showCloud();
}

bool AppleWorkbench::addAppleAt(double u, double v) {
  if (!snapshot_) return false;
  std::optional<AppleTruth> a;
  if (snapshot_->rgbd) a = apples::appleAtPixel(*snapshot_->rgbd, u, v, defaultDiameter_);
  else if (snapshot_->cloud && snapshot_->intrinsics)
    a = apples::appleAtPixel(*snapshot_->cloud, *snapshot_->intrinsics, u, v, defaultDiameter_);
  if (!a) {
    emit failed(tr("No apple added: no depth near pixel (%1, %2)").arg(u, 0, 'f', 0).arg(v, 0, 'f', 0));
    return false;
  }
  // A readable id for spreadsheets, unique in the frame.
  const auto& list = doc_->truth().apples;
  for (int k = static_cast<int>(list.size()) + 1;; ++k) {
    const std::string id = "manual-" + std::to_string(k);
    if (std::none_of(list.begin(), list.end(), [&](const AppleTruth& t) { return t.id == id; })) {
      a->id = id;
      break;
    }
  }
  if (!doc_->addApple(*a)) return false;
  selectApple(static_cast<int>(doc_->truth().apples.size()) - 1);
  return true;
}

bool AppleWorkbench::acceptSelectedDetection() {
  if (!snapshot_ || selectedDetection_ < 0 || selectedDetection_ >= static_cast<int>(snapshot_->apples.size()))
    return false;
  const auto& d = snapshot_->apples[static_cast<std::size_t>(selectedDetection_)];
  AppleTruth t;
  t.centre = d.centre;
  t.diameter = d.diameter;
  t.centreKnown = true;
  t.visibility = AppleVisibility::Unknown;  // the reviewer did not say
  return doc_->acceptApple(t);
}

bool AppleWorkbench::rejectSelectedDetection() {
  if (!snapshot_ || selectedDetection_ < 0 || selectedDetection_ >= static_cast<int>(snapshot_->apples.size()))
    return false;
  return doc_->markFalsePositive("apple", snapshot_->apples[static_cast<std::size_t>(selectedDetection_)].centre);
}

bool AppleWorkbench::deleteSelectedApple() {
  if (selectedTruth_ < 0) return false;
  const int index = selectedTruth_;
  selectApple(-1);
  return doc_->deleteApple(index);
}

bool AppleWorkbench::growSelectedApple(double metres) {
  const auto& list = doc_->truth().apples;
  if (selectedTruth_ < 0 || selectedTruth_ >= static_cast<int>(list.size())) return false;
  // Never below a cherry-sized 5 mm: a zero diameter would not score.
  const double d = std::max(0.005, list[static_cast<std::size_t>(selectedTruth_)].diameter + metres);
  return doc_->setAppleDiameter(selectedTruth_, d);
}

}  // namespace orchard::gui
