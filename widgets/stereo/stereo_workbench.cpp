#include "stereo/stereo_workbench.h"

#include <QCheckBox>
#include <QComboBox>
#include <QEvent>
#include <QHBoxLayout>
#include <QLabel>
#include <QSpinBox>
#include <QSplitter>
#include <QTabWidget>
#include <QTextBrowser>
#include <QUndoView>
#include <QVBoxLayout>
#include <cmath>

#include "common/annotation_document.h"
#include "common/cloud_view.h"
#include "common/dataset_scorer.h"
#include "common/param_model.h"
#include "common/workbench_actions.h"
#include "registry/pipelines.h"
#include "stereo/band_curve_plot.h"
#include "stereo/disparity_view.h"
#include "stereo/stereo_eval.h"
#include "stereo/stereo_image_view.h"
#include "stereo/stereo_interface.h"
#include "stereo/stereo_scenes.h"

namespace orchard::gui {

namespace st = orchard::stereo;

StereoWorkbench::StereoWorkbench() : AnnotatedWorkbench(orchard::pipelineById("stereo")) {
  auto* pair = new QSplitter(Qt::Horizontal);
  for (int side = 0; side < 2; ++side) {
    images_[side] = new StereoImageView(side);
    pair->addWidget(images_[side]);
    connect(images_[side], &StereoImageView::hovered, this, &StereoWorkbench::hover);
    connect(images_[side], &StereoImageView::strokeFinished, this, &StereoWorkbench::brushStroke);
    connect(images_[side], &StereoImageView::polygonFinished, this, &StereoWorkbench::fillPolygon);
    connect(images_[side], &StereoImageView::fillRequested, this, &StereoWorkbench::floodFill);
    connect(images_[side], &StereoImageView::brushRadiusChanged, this, [this](int px) {
      for (StereoImageView* v : images_) v->setBrushRadius(px);
    });
  }

  // Disparity: the map (or its error), which direction, and why MRPG is absent.
  auto* dispPage = new QWidget;
  auto* dispLayout = new QVBoxLayout(dispPage);
  auto* dispBar = new QHBoxLayout;
  direction_ = new QComboBox;
  direction_->addItems({tr("Left reference  I_s(1) -> I_s(2)"), tr("Right reference  I_s(1) <- I_s(2)")});
  errorMap_ = new QCheckBox(tr("Error against ground truth"));
  auto* mrpg = new QLabel(tr("MRPG (Table III) is not offered: no public description is complete enough to "
                             "implement it."));
  mrpg->setWordWrap(true);
  dispBar->addWidget(direction_);
  dispBar->addWidget(errorMap_);
  dispBar->addWidget(mrpg, 1);
  disparity_ = new DisparityView;
  dispLayout->addLayout(dispBar);
  dispLayout->addWidget(disparity_, 1);
  connect(direction_, &QComboBox::currentIndexChanged, this, [this] { showDisparity(); });
  connect(errorMap_, &QCheckBox::toggled, disparity_, &DisparityView::setShowError);
  connect(disparity_, &DisparityView::hovered, this, [this](QPointF p) { hover(direction_->currentIndex(), p); });

  auto* curvePage = new QWidget;
  auto* curveLayout = new QVBoxLayout(curvePage);
  auto* curveBar = new QHBoxLayout;
  band_ = new QSpinBox;
  band_->setPrefix(tr("Slice "));
  auto* curveSide = new QComboBox;
  curveSide->addItems({tr("Left image"), tr("Right image")});
  curveBar->addWidget(band_);
  curveBar->addWidget(curveSide);
  curveBar->addStretch();
  curves_ = new BandCurvePlot;
  curveLayout->addLayout(curveBar);
  curveLayout->addWidget(curves_, 1);
  connect(band_, &QSpinBox::valueChanged, this, [this, curveSide](int b) { curves_->setBand(curveSide->currentIndex(), b); });
  connect(curveSide, &QComboBox::currentIndexChanged, this, [this](int s) { curves_->setBand(s, band_->value()); });

  cloud_ = new CloudView;
  lower_ = new QTabWidget;
  lower_->addTab(dispPage, tr("Disparity"));
  lower_->addTab(curvePage, tr("Slice curves"));
  lower_->addTab(cloud_, tr("3D (with a calibration)"));

  status_ = new QLabel;
  auto* top = new QWidget;
  auto* topLayout = new QVBoxLayout(top);
  topLayout->setContentsMargins(0, 0, 0, 0);
  topLayout->addWidget(pair, 1);
  topLayout->addWidget(status_);
  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(top);
  split->addWidget(lower_);
  split->setSizes({600, 400});
  views_ = split;
  views_->installEventFilter(this);

  tables_ = new QTextBrowser;
  tables_->setOpenLinks(false);
  details_ = new QTabWidget;
  wireScoring(details_, 0);  // Metrics (▲/▼ against the previous parameters) and Sweep
  details_->addTab(tables_, tr("Tables I-IV"));
  auto* history = new QUndoView(&undo_);
  history->setEmptyLabel(tr("<opened>"));
  details_->addTab(history, tr("History"));

  blink_.setInterval(600);
  connect(&blink_, &QTimer::timeout, this, [this] {
    blinkSide_ = 1 - blinkSide_;
    // The left view shows the two images in turn: the shift between them is the disparity.
    images_[0]->setSnapshot(nullptr);
    auto swapped = snapshot_ ? std::make_shared<StereoSnapshot>(*snapshot_) : nullptr;
    if (swapped && blinkSide_ == 1) {
      auto in = std::make_shared<st::StereoInput>(*swapped->input);
      std::swap(in->left, in->right);
      std::swap(swapped->seg[0], swapped->seg[1]);
      swapped->input = in;
    }
    images_[0]->setSnapshot(swapped);
    images_[0]->setTruthMask(truthMask(blinkSide_));
  });

  connect(doc_, &AnnotationDocument::changed, this, &StereoWorkbench::showTruth);
  connect(model_, &ParamModel::changed, this, [this] { runner_.requestRun(model_->params()); });
  connect(&runner_, &StereoRunner::finished, this, &StereoWorkbench::showRun);
  connect(&runner_, &StereoRunner::failed, this, &StereoWorkbench::failed);
}

StereoWorkbench::~StereoWorkbench() {
  if (!views_->parent()) delete views_;
  if (!details_->parent()) delete details_;
}

QWidget* StereoWorkbench::detailView() { return details_; }

bool StereoWorkbench::eventFilter(QObject* watched, QEvent* event) {
  // Like the apple workbench: its own demo pair the first time it is shown empty.
  if (watched == views_ && event->type() == QEvent::Show && !haveFrame_)
    QTimer::singleShot(0, this, [this] {
      if (!haveFrame_) setFrame(demoFrame());
    });
  return PipelineWorkbench::eventFilter(watched, event);
}

LoadedFrame StereoWorkbench::demoFrame() {
  st::StereoTrunkOptions o;
  o.seed = 1;
  const st::SyntheticStereo s = st::renderStereoTrunk(o);
  auto in = std::make_shared<st::StereoInput>();
  in->name = "synthetic stereo trunk (seed 1)";
  in->files.left = in->name;
  in->left = in->leftRaw = s.left;
  in->right = in->rightRaw = s.right;
  for (int side = 0; side < 2; ++side) {
    in->truth.cutout[side] = s.cutout[side];
    in->truth.disparity[side] = s.disparity[side];
  }
  LoadedFrame f;
  f.path = tr("built-in synthetic stereo trunk (seed 1, disparity 24 px)");
  f.input = std::shared_ptr<const st::StereoInput>(in);
  orchard::FrameTruth t;
  t.source = "synthetic stereo trunk, seed 1";
  t.stereo.left = s.mask[0];
  t.stereo.right = s.mask[1];
  t.stereo.leftDisparity = t.stereo.rightDisparity = o.disparity;
  f.truth = t;
  return f;
}

void StereoWorkbench::setFrame(const LoadedFrame& f) {
  haveFrame_ = true;
  metricsPanel()->resetFrameBaseline();
  openAnnotations(f);  // commits the previous frame
  const auto* in = std::any_cast<std::shared_ptr<const st::StereoInput>>(&f.input);
  if (!in || !*in) {
    emit failed(tr("%1: not a stereo pair (no partner image by the naming rules)").arg(f.path));
    return;
  }
  input_ = *in;
  runner_.setInput(input_);
  runner_.runNow(model_->params());
}

void StereoWorkbench::showRun(StereoSnapshotPtr s) {
  snapshot_ = s;
  for (StereoImageView* v : images_) v->setSnapshot(s);
  curves_->setSnapshot(s);
  band_->setRange(0, std::max(0, curves_->bandCount() - 1));
  showTruth();
  showDisparity();
  showCloud();
  QStringList parts;
  for (const auto& st : s->report.stages)
    parts << QString("%1 %2 ms%3").arg(QString::fromStdString(st.id)).arg(st.ms, 0, 'f', 1).arg(st.reused ? "*" : "");
  emit runFinished(tr("%1 | total %2 ms | trunk %3 / %4 px | %5, %6 disparities  (* cached)")
                       .arg(parts.join("  "))
                       .arg(s->report.totalMs(), 0, 'f', 1)
                       .arg(cv::countNonZero(s->seg[0].mask))
                       .arg(cv::countNonZero(s->seg[1].mask))
                       .arg(QString::fromStdString(s->matcher))
                       .arg(s->numDisparities));
}

cv::Mat StereoWorkbench::truthMask(int side) const {
  const auto& t = doc_->truth().stereo;
  return side == 0 ? t.left : t.right;
}

void StereoWorkbench::showTruth() {
  if (!blink_.isActive())
    for (int side = 0; side < 2; ++side) images_[side]->setTruthMask(truthMask(side));
  showDisparity();
  showTables();
  scoreFrame();
}

st::StereoTruthImages StereoWorkbench::truthImages() const {
  st::StereoTruthImages t = input_ ? input_->truth : st::StereoTruthImages{};
  // The annotation's masks replace the files'; a frame opened from files
  // without annotation keeps theirs.
  st::applyAnnotation(t, doc_->truth());
  return t;
}

void StereoWorkbench::showDisparity() {
  const int side = direction_->currentIndex();
  if (!snapshot_) {
    disparity_->setDisparity({}, 1, {}, {});
    return;
  }
  const st::StereoTruthImages t = truthImages();
  disparity_->setDisparity(snapshot_->disparity[side], snapshot_->numDisparities, t.disparity[side],
                           tr("%1, %2 reference").arg(QString::fromStdString(snapshot_->matcher)).arg(side == 0 ? tr("left") : tr("right")));
}

void StereoWorkbench::showCloud() {
  if (!snapshot_ || snapshot_->cloud.countFinite() == 0) {
    cloud_->clear();
    return;
  }
  cloud_->setCloud(snapshot_->cloud);  // body frame (x forward, z up), as the trunk pipeline's view expects
  cloud_->setColorMode(CloudView::ColorMode::Rgb);
}

std::optional<orchard::Evaluation> StereoWorkbench::evaluateOpenFrame() const {
  if (!snapshot_) return std::nullopt;
  const st::StereoTruthImages t = truthImages();
  if (!t.any()) return std::nullopt;
  // The evaluation reads a frame: the snapshot's outputs, shallow copies.
  st::StereoFrame f;
  f.input = snapshot_->input;
  for (int side = 0; side < 2; ++side) {
    f.seg[side].mask = snapshot_->seg[side].mask;
    f.disparity[side] = snapshot_->disparity[side];
  }
  f.matcher = snapshot_->matcher;
  st::StereoEvaluation e = st::evaluateStereo(f, t);
  if (e.images.empty()) return std::nullopt;
  return orchard::Evaluation(std::move(e));
}

void StereoWorkbench::showTables() {
  QString text;
  if (const auto e = evaluateOpenFrame())
    text = QString::fromStdString(pipeline().evaluationMarkdown(*e, tr("This pair").toStdString()));
  else
    text = tr("This pair has no ground truth yet: draw the trunk's mask (Annotate > Brush, Polygon, Fill) or "
              "accept the segmentation (A).");
  if (!datasetText_.isEmpty()) text += "\n\n" + datasetText_;
  tables_->setMarkdown(text);
}

void StereoWorkbench::datasetScored(const DatasetScore& score) {
  datasetText_.clear();
  if (score.total && score.perFrame.size() >= 2)
    datasetText_ = QString::fromStdString(pipeline().evaluationMarkdown(
        *score.total, tr("Whole set (%1 of %2 pairs annotated)").arg(score.annotatedFrames).arg(score.perFrame.size()).toStdString()));
  showTables();
}

void StereoWorkbench::hover(int side, QPointF pixel) {
  if (!snapshot_ || pixel.x() < 0) return;
  // Rectified pairs: the epipolar line of a pixel is its row in the other image.
  for (StereoImageView* v : images_) v->setEpipolarRow(std::floor(pixel.y()));
  const int x = static_cast<int>(std::floor(pixel.x())), y = static_cast<int>(std::floor(pixel.y()));
  const cv::Mat& d = snapshot_->disparity[side];
  QString text = tr("%1 image (%2, %3)").arg(side == 0 ? tr("Left") : tr("Right")).arg(x).arg(y);
  if (!d.empty() && x >= 0 && y >= 0 && x < d.cols && y < d.rows) {
    const float v = d.at<float>(y, x);
    if (std::isfinite(v))
      text += tr(": disparity %1 px, matches (%2, %3) in the %4 image")
                  .arg(v, 0, 'f', 2)
                  .arg(side == 0 ? x - v : x + v, 0, 'f', 1)
                  .arg(y)
                  .arg(side == 0 ? tr("right") : tr("left"));
  }
  if (snapshot_->input->calibration) text += tr("  (rectified: %1)").arg(snapshot_->input->rectified ? tr("here") : tr("already"));
  status_->setText(text);
}

void StereoWorkbench::addFigures(orchard::MetricsExport& m, const QString& path) {
  addFigure(m, path, tr("Left image: the segmentation's layers and the truth outline (blue)"), "_left.png",
            images_[0]->grab().toImage());
  addFigure(m, path, tr("Right image"), "_right.png", images_[1]->grab().toImage());
  addFigure(m, path, tr("Disparity of the chosen matcher"), "_disparity.png", disparity_->grab().toImage());
}

}  // namespace orchard::gui
