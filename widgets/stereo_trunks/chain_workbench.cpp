#include "stereo_trunks/chain_workbench.h"

#include <QCheckBox>
#include <QEvent>
#include <QLabel>
#include <QMenu>
#include <QPainter>
#include <QSplitter>
#include <QTabWidget>
#include <QUndoView>
#include <QVBoxLayout>
#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "common/annotation_document.h"
#include "common/param_model.h"
#include "common/workbench_actions.h"
#include "registry/pipelines.h"
#include "stereo/disparity_view.h"
#include "stereo/stereo_image_view.h"
#include "stereo_trunks/stereo_trunks_interface.h"
#include "synth/stereo_orchard.h"
#include "trunks/polar_view.h"
#include "trunks/trunk_batch.h"

namespace orchard::gui {

// The pair's left (reference) image, scaled to fit, with the trunk mask's
// outline when the frame has one.
class PairImageView : public QWidget {
 public:
  void setImage(const cv::Mat& bgr, const cv::Mat& mask) {
    image_ = toQImage(bgr);
    if (!mask.empty()) {
      QPainter p(&image_);
      p.setPen(QPen(QColor(0, 120, 255), 2));
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      for (const auto& c : contours) {
        QPolygon poly;
        for (const cv::Point& q : c) poly << QPoint(q.x, q.y);
        p.drawPolygon(poly);
      }
    }
    update();
  }
  QSize sizeHint() const override { return {480, 270}; }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    p.fillRect(rect(), palette().window());
    if (image_.isNull()) {
      p.drawText(rect(), Qt::AlignCenter, tr("No stereo pair"));
      return;
    }
    const QSize s = image_.size().scaled(size(), Qt::KeepAspectRatio);
    p.drawImage(QRect(QPoint((width() - s.width()) / 2, (height() - s.height()) / 2), s), image_);
  }

 private:
  QImage image_;
};

ChainWorkbench::ChainWorkbench() : AnnotatedWorkbench(orchard::pipelineById("stereo-trunks")) {
  image_ = new PairImageView;
  auto* dispPage = new QWidget;
  auto* dispLayout = new QVBoxLayout(dispPage);
  dispLayout->setContentsMargins(0, 0, 0, 0);
  errorMap_ = new QCheckBox(tr("Error against the true disparity"));
  disparity_ = new DisparityView;
  dispLayout->addWidget(errorMap_);
  dispLayout->addWidget(disparity_, 1);
  connect(errorMap_, &QCheckBox::toggled, disparity_, &DisparityView::setShowError);
  polar_ = new PolarView;

  auto* pair = new QSplitter(Qt::Horizontal);
  pair->addWidget(image_);
  pair->addWidget(dispPage);
  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(pair);
  split->addWidget(polar_);
  split->setSizes({400, 400});
  status_ = new QLabel;
  status_->setWordWrap(true);
  views_ = new QWidget;
  auto* layout = new QVBoxLayout(views_);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(split, 1);
  layout->addWidget(status_);
  views_->installEventFilter(this);

  details_ = new QTabWidget;
  wireScoring(details_, 0);  // Metrics and Sweep, through the chain's interface
  auto* history = new QUndoView(&undo_);
  history->setEmptyLabel(tr("<opened>"));
  details_->addTab(history, tr("History"));

  connect(doc_, &AnnotationDocument::changed, this, &ChainWorkbench::showTruth);
  connect(model_, &ParamModel::changed, this, [this] { runner_.requestRun(model_->params()); });
  connect(&runner_, &ChainRunner::finished, this, &ChainWorkbench::showRun);
  connect(&runner_, &ChainRunner::failed, this, &ChainWorkbench::failed);
}

ChainWorkbench::~ChainWorkbench() {
  if (!views_->parent()) delete views_;
  if (!details_->parent()) delete details_;
}

QWidget* ChainWorkbench::imageView() const { return image_; }
QWidget* ChainWorkbench::detailView() { return details_; }

bool ChainWorkbench::eventFilter(QObject* watched, QEvent* event) {
  // Its own rendered pair the first time it is shown empty.
  if (watched == views_ && event->type() == QEvent::Show && !haveFrame_)
    QTimer::singleShot(0, this, [this] {
      if (!haveFrame_) setFrame(demoFrame());
    });
  return PipelineWorkbench::eventFilter(watched, event);
}

LoadedFrame ChainWorkbench::demoFrame() {
  // A half-size ZED pair (renders in about a second), held in memory.
  OrchardSceneOptions o;
  o.seed = 1;
  o.camera.width = 640;
  o.camera.height = 360;
  const StereoOrchardFrame s = renderStereoOrchard(o, StereoRig::zed());
  auto in = std::make_shared<orchard::stereo::StereoInput>();
  in->name = "rendered stereo orchard (plum-winter, seed 1)";
  in->files.left = in->name;
  in->left = in->leftRaw = s.left;
  in->right = in->rightRaw = s.right;
  orchard::stereo::StereoCalibration c;
  c.source = in->name;
  c.focal = s.focal, c.cx = s.cx, c.cy = s.cy, c.baseline = s.rectBaseline;
  in->calibration = c;
  in->truth.disparity[0] = s.disparity;
  in->truth.mask[0] = s.trunkMask;
  in->truth.denseDisparity = true;
  LoadedFrame f;
  f.path = tr("built-in rendered stereo orchard (640×360, seed 1)");
  f.input = std::shared_ptr<const orchard::stereo::StereoInput>(in);
  f.truth = s.scene.truth;
  return f;
}

void ChainWorkbench::setFrame(const LoadedFrame& f) {
  haveFrame_ = true;
  metricsPanel()->resetFrameBaseline();
  openAnnotations(f);  // commits the previous frame
  const auto* in = std::any_cast<std::shared_ptr<const orchard::stereo::StereoInput>>(&f.input);
  if (!in || !*in) {
    emit failed(tr("%1: not a stereo pair (no partner image by the naming rules)").arg(f.path));
    return;
  }
  snapshot_.reset();
  image_->setImage((*in)->left, (*in)->truth.mask[0]);
  runner_.setInput(*in);
  runner_.runNow(model_->params());
}

void ChainWorkbench::showRun(ChainSnapshotPtr s) {
  snapshot_ = s;
  polar_->setSnapshot(s->trunks);
  showTruth();
  showDisparity();
  int trees = 0;
  for (const auto& d : s->trunks->selection.detections) trees += d.accepted;
  QStringList parts;
  for (const auto& st : s->report.stages)
    parts << QString("%1 %2 ms%3").arg(QString::fromStdString(st.id)).arg(st.ms, 0, 'f', 1).arg(st.reused ? "*" : "");
  const QString line = tr("%1 | total %2 ms | %3, %4 points | %5 trees  (* cached)")
                           .arg(parts.join("  "))
                           .arg(s->report.totalMs(), 0, 'f', 1)
                           .arg(QString::fromStdString(s->matcher))
                           .arg(s->trunks->cloud ? s->trunks->cloud->countFinite() : 0)
                           .arg(trees);
  status_->setText(line);
  emit runFinished(line);
}

void ChainWorkbench::showTruth() {
  const orchard::FrameTruth& t = doc_->truth();
  if (t.trunks.empty()) polar_->clearGroundTruth();
  else polar_->setGroundTruth(t);
  scoreFrame();
}

void ChainWorkbench::showDisparity() {
  if (!snapshot_) {
    disparity_->setDisparity({}, 1, {}, {});
    return;
  }
  disparity_->setDisparity(snapshot_->disparity, snapshot_->numDisparities, snapshot_->input->truth.disparity[0],
                           tr("%1, whole left image").arg(QString::fromStdString(snapshot_->matcher)));
}

std::optional<orchard::Evaluation> ChainWorkbench::evaluateOpenFrame() const {
  if (!snapshot_ || doc_->truth().trunks.empty()) return std::nullopt;
  return orchard::stereo_trunks::evaluateChain(orchard::trunks::acceptedTrunks(snapshot_->trunks->selection.detections),
                                               doc_->truth(), pipeline().defaultMatchRadius(), snapshot_->disparity,
                                               snapshot_->input->truth.disparity[0], snapshot_->matcher);
}

void ChainWorkbench::populateViewMenu(QMenu* menu) {
  QAction* error = menu->addAction(tr("Disparity &error map"));
  error->setCheckable(true);
  connect(error, &QAction::toggled, errorMap_, &QCheckBox::setChecked);
  connect(errorMap_, &QCheckBox::toggled, error, &QAction::setChecked);
}

void ChainWorkbench::populateAnnotateMenu(QMenu* menu) {
  addSaveAndHelp(menu, tr("The trunks' truth is the sidecar's: annotate it in the trunk workbench on the pair's "
                          "cloud (stereo run --full --points-out)."));
}

// Demo mode walks through the matchers: the same pair, a new disparity and
// the trunks that follow from it. Each tick goes to the tour's next matcher
// after the one shown, so no tick repeats it (GF, the default, is on the tour).
void ChainWorkbench::setDemoMode(bool) {}

void ChainWorkbench::demoTick() {
  static const std::vector<std::string> tour{"bm", "sgbm", "gf"};
  const auto& ids = model_->params().spec("matcher").choices;
  const auto shown = std::find(tour.begin(), tour.end(), model_->params().choice("matcher"));
  const std::string& next = shown == tour.end() || shown + 1 == tour.end() ? tour.front() : *(shown + 1);
  const auto it = std::find(ids.begin(), ids.end(), next);
  if (it != ids.end()) model_->set("matcher", static_cast<double>(it - ids.begin()));
}

nlohmann::json ChainWorkbench::viewState() const { return {{"error_map", errorMap_->isChecked()}}; }

void ChainWorkbench::restoreViewState(const nlohmann::json& s) {
  if (s.is_object() && s.contains("error_map") && s["error_map"].is_boolean()) errorMap_->setChecked(s["error_map"].get<bool>());
}

void ChainWorkbench::addFigures(orchard::MetricsExport& m, const QString& path) {
  addFigure(m, path, tr("Left image with the trunk mask's outline"), "_left.png", image_->grab().toImage());
  addFigure(m, path, tr("Disparity of the chosen matcher"), "_disparity.png", disparity_->grab().toImage());
  addFigure(m, path, tr("Polar image of the cloud made from it, coins and detections"), "_polar.png",
            polar_->grab().toImage());
}

}  // namespace orchard::gui
