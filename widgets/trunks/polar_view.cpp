#include "trunks/polar_view.h"
#include "common/view_pen.h"

#include <QGraphicsPathItem>
#include <QGraphicsPixmapItem>
#include <QGraphicsRectItem>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QPainter>
#include <QPainterPath>
#include <QKeyEvent>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "trunks/annotation_tool.h"
#include "trunks/polar_view_items.h"
#include "trunks/rejection_text.h"

namespace orchard::gui {
namespace {

using namespace polar_items;
using orchard::trunks::CoinStep;
using orchard::trunks::PolarGeometry;

QImage toQImage(const cv::Mat& m) {
  if (m.type() == CV_8UC1)
    return QImage(m.data, m.cols, m.rows, static_cast<int>(m.step), QImage::Format_Grayscale8).copy();
  return QImage(m.data, m.cols, m.rows, static_cast<int>(m.step), QImage::Format_BGR888).copy();
}

}  // namespace

PolarView::PolarView(QWidget* parent) : QGraphicsView(parent), scene_(new QGraphicsScene(this)) {
  layers_.fill(true);
  setScene(scene_);
  setDragMode(QGraphicsView::ScrollHandDrag);  // pan by dragging; a click still selects a square
  setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
  setBackgroundBrush(QColor(20, 20, 20));
  setRenderHint(QPainter::Antialiasing, false);  // pixels must stay crisp squares
  connect(scene_, &QGraphicsScene::selectionChanged, this, &PolarView::onSelectionChanged);
}

PolarView::~PolarView() { scene_->disconnect(this); }

int PolarView::levelCount() const { return snapshot_ ? static_cast<int>(snapshot_->polar.size()) : 0; }

const PolarGeometry* PolarView::geometry() const {
  if (!snapshot_ || snapshot_->polar.empty()) return nullptr;
  const int l = density_ ? levelCount() - 1 : std::clamp(level_, 0, levelCount() - 1);
  return &snapshot_->polar[static_cast<std::size_t>(l)].geometry;
}

void PolarView::setSnapshot(TrunkSnapshotPtr snapshot) {
  // M_D is stage 6's own output: shown, it is rebuilt with the candidates.
  if (snapshot_ && snapshot && !density_ && snapshot->sameOutputsUpTo(*snapshot_, "concavity")) {
    snapshot_ = std::move(snapshot);
    redrawCandidates();
    return;
  }
  const PolarGeometry* before = geometry();
  const int rows = before ? before->rows : -1, cols = before ? before->cols : -1;
  snapshot_ = std::move(snapshot);
  if (level_ >= levelCount()) level_ = std::max(0, levelCount() - 1);
  const PolarGeometry* after = geometry();
  // Same image size: keep the user's zoom and pan (dragging a threshold
  // slider should not jump the view).
  rebuild(!after || after->rows != rows || after->cols != cols);
}

void PolarView::setGroundTruth(const orchard::FrameTruth& truth) {
  truth_ = truth;
  refreshTruth();
}

void PolarView::clearGroundTruth() {
  truth_.reset();
  refreshTruth();
}

// Only the ground-truth items: an annotation drag redraws them on every mouse
// move, and the coins and image need not follow.
void PolarView::refreshTruth() {
  auto& items = layerItems_[GroundTruth];
  for (QGraphicsItem* item : items) {
    scene_->removeItem(item);
    delete item;
  }
  items.clear();
  if (geometry()) addTruth();
  applyLayerVisibility();
}

void PolarView::showLevel(int level) {
  level_ = std::clamp(level, 0, std::max(0, levelCount() - 1));
  density_ = false;
  visibleCoins_ = -1;
  rebuild(true);
}

void PolarView::showDensity() {
  density_ = true;
  rebuild(true);
}

// The candidate squares of a new snapshot whose images and coins are the
// shown ones. The I_1 finals (stage 5) stay; the selection is kept by index,
// as a rebuild keeps it.
void PolarView::redrawCandidates() {
  ++candidateRedraws_;
  quiet_ = true;  // removing the selected square must not report a deselection
  const int keep = highlighted_;
  auto& squares = layerItems_[Candidates];
  for (QGraphicsItem* item : squares) {
    scene_->removeItem(item);
    delete item;
  }
  squares.clear();
  detections_.clear();
  highlighted_ = -1;
  if (geometry()) addCandidates(/*coarse=*/false);
  for (QGraphicsItem* item : squares) item->setVisible(layers_[Candidates]);
  quiet_ = false;
  if (keep >= 0) highlightDetection(keep);
}

void PolarView::rebuild(bool refit) {
  ++rebuilds_;
  quiet_ = true;
  const int keep = highlighted_;
  scene_->clear();
  for (auto& items : layerItems_) items.clear();
  coins_.clear();
  detections_.clear();
  highlighted_ = -1;
  if (geometry()) {
    addImage();
    if (!density_) addCoins();
    addCandidates();
    addRangeLines();
    addTruth();
    applyLayerVisibility();
    setVisibleCoinCount(visibleCoins_);
  }
  quiet_ = false;
  // A new run can reorder detections; keep the highlight only on the same list size.
  if (keep >= 0) highlightDetection(keep);
  if (refit) fitImage();
}

void PolarView::addImage() {
  const auto& g = *geometry();
  cv::Mat img;
  if (density_) {
    // Log scale: a trunk's square holds thousands of points, grass a few.
    const cv::Mat& d = snapshot_->selection.density;
    if (d.empty()) return;
    cv::Mat logd, grey;
    cv::log(d + 1, logd);
    double mx = 1;
    cv::minMaxLoc(logd, nullptr, &mx);
    logd.convertTo(grey, CV_8U, 255.0 / std::max(mx, 1e-6));
    cv::applyColorMap(grey, img, cv::COLORMAP_INFERNO);
  } else {
    // Shape grey, hole-filled shape darker (as the core's overlay), empty dark.
    const auto& im = snapshot_->polar[static_cast<std::size_t>(level_)];
    img = cv::Mat(g.rows, g.cols, CV_8UC1, cv::Scalar(40));
    const cv::Mat occ = im.occupied != 0;
    img.setTo(110, occ);
    img.setTo(170, occ & (im.counts > 0));
  }
  auto* item = scene_->addPixmap(QPixmap::fromImage(toQImage(img)));
  item->setZValue(0);
  item->setTransformationMode(Qt::FastTransformation);
  scene_->setSceneRect(QRectF(-2, -2, g.cols + 4, g.rows + 4));
}

void PolarView::addCoins() {
  const auto l = static_cast<std::size_t>(level_);
  if (l >= snapshot_->concavity.size()) return;
  const auto& coins = snapshot_->concavity[l].coins;
  const auto& g = snapshot_->polar[l].geometry;
  for (std::size_t i = 0; i < coins.size(); ++i) {
    auto* item = new CoinItem(coins[i], layers_);
    item->setZValue(5);
    item->setToolTip(describeCoin(static_cast<int>(i), coins[i], g));
    scene_->addItem(item);
    coins_.push_back(item);
  }
}

void PolarView::addCandidates(bool coarse) {
  // Candidates belong to I_N (and M_D, at the same geometry).
  if (!density_ && level_ + 1 != levelCount()) return;
  const PolarGeometry& gn = *geometry();
  if (coarse && levelCount() > 1 && !snapshot_->concavity.empty()) {
    const PolarGeometry& g1 = snapshot_->polar.front().geometry;
    for (const CoinStep& s : snapshot_->concavity.front().finals) {
      // The I_1 pixel's range and bearing extent, in I_N pixels.
      const double r0 = gn.rowOfRange(g1.rangeNearEdge(s.row) + g1.mu - 1e-6);
      const double r1 = gn.rowOfRange(g1.rangeNearEdge(s.row) + 1e-6);
      const double c0 = gn.colOfBearing(g1.bearingMaxDeg - s.col * g1.thetaDeg - 1e-6);
      const double c1 = gn.colOfBearing(g1.bearingMaxDeg - (s.col + 1) * g1.thetaDeg + 1e-6);
      auto* item = scene_->addRect(QRectF(c0, r0, c1 - c0 + 1, r1 - r0 + 1), cosmeticPen(kYellow, 1));
      item->setZValue(2);
      layerItems_[CoarseCandidates].push_back(item);
    }
  }
  const auto& params = snapshot_->params;
  const int kO = params.specs().empty() ? trunks::SelectionParams{}.kO : trunks::SelectionParams::bindings().read(params).kO;
  const int half = kO / 2;
  const auto& dets = snapshot_->selection.detections;
  for (std::size_t i = 0; i < dets.size(); ++i) {
    const auto& d = dets[i];
    auto* item = new DetectionItem(static_cast<int>(i), QRectF(d.col - half, d.row - half, kO, kO),
                                   d.accepted ? kGreen : kRed);
    item->setToolTip(QStringLiteral("Detection %1 (%2)\nrange %3 m, bearing %4°, diameter %5 m\n"
                                    "S_O %6 (raw %7), %8 coins%9")
                         .arg(i)
                         .arg(d.accepted ? QStringLiteral("accepted") : QStringLiteral("rejected"))
                         .arg(d.range, 0, 'f', 2)
                         .arg(d.bearingDeg, 0, 'f', 1)
                         .arg(d.diameter, 0, 'f', 2)
                         .arg(d.score, 0, 'f', 0)
                         .arg(d.rawScore, 0, 'f', 0)
                         .arg(d.coins)
                         .arg(rejectionLine(d)));
    item->setZValue(3);  // under the coins, which ignore clicks, so a click lands here
    scene_->addItem(item);
    detections_.push_back(item);
    layerItems_[Candidates].push_back(item);
  }
}

void PolarView::addRangeLines() {
  const PolarGeometry& g = *geometry();
  for (double r : {5.0, 10.0}) {
    const int row = g.rowOfRange(r);
    if (row < 0 || row >= g.rows) continue;
    // rowOfRange(r) is the row whose near edge is r: its bottom edge in the image.
    auto* line = scene_->addLine(QLineF(0, row + 1, g.cols, row + 1), cosmeticPen(kRange, 1));
    line->setZValue(4);
    auto* label = scene_->addSimpleText(QStringLiteral("%1 m").arg(r));
    label->setBrush(kRange);
    label->setPos(1, row + 1);
    label->setFlag(QGraphicsItem::ItemIgnoresTransformations);  // readable at any zoom
    label->setZValue(4);
    layerItems_[RangeLines] << line << label;
  }
}

void PolarView::addTruth() {
  if (!truth_) return;
  const PolarGeometry& g = *geometry();
  const auto inside = [&g](QPointF p) { return p.y() >= 0 && p.y() < g.rows && p.x() >= 0 && p.x() < g.cols; };
  for (std::size_t i = 0; i < truth_->trunks.size(); ++i) {
    const auto& t = truth_->trunks[i];
    const QPointF c = sceneAt(t.x, t.y);
    if (!inside(c)) continue;
    const double r = std::hypot(t.x, t.y);
    // The trunk's true footprint (its angular width shrinks with range), not
    // less than a visible dot on coarse images.
    const double rx = std::max(1.5, t.diameter / 2 / std::max(r, 0.1) * 180 / M_PI / g.thetaDeg);
    const double ry = std::max(1.5, t.diameter / 2 / g.mu);
    const bool selected = static_cast<int>(i) == selectedTruth_;
    auto* item = scene_->addEllipse(QRectF(c.x() - rx, c.y() - ry, 2 * rx, 2 * ry),
                                    cosmeticPen(selected ? QColor(255, 240, 60) : t.visible ? kTruth : kTruthHidden,
                                             selected ? 3.5 : 2));
    item->setToolTip(QStringLiteral("Ground truth %5: x %1 m, y %2 m, diameter %3 m%4")
                         .arg(t.x, 0, 'f', 2)
                         .arg(t.y, 0, 'f', 2)
                         .arg(t.diameter, 0, 'f', 2)
                         .arg(t.visible ? QString() : QStringLiteral(" (not visible)"))
                         .arg(i + 1));
    item->setZValue(6);
    item->setAcceptedMouseButtons(Qt::NoButton);
    layerItems_[GroundTruth].push_back(item);
  }
  // Detections a reviewer marked as false positives: a red cross.
  for (const auto& mark : truth_->rejected) {
    const QPointF c = sceneAt(mark.position.x(), mark.position.y());
    if (!inside(c)) continue;
    auto* path = new QGraphicsPathItem;
    QPainterPath cross;
    cross.moveTo(c + QPointF(-2, -2));
    cross.lineTo(c + QPointF(2, 2));
    cross.moveTo(c + QPointF(-2, 2));
    cross.lineTo(c + QPointF(2, -2));
    path->setPath(cross);
    path->setPen(cosmeticPen(kRange, 2));
    path->setToolTip(QStringLiteral("Marked false positive"));
    path->setZValue(6);
    path->setAcceptedMouseButtons(Qt::NoButton);
    scene_->addItem(path);
    layerItems_[GroundTruth].push_back(path);
  }
}

QPointF PolarView::sceneAt(double x, double y) const {
  const PolarGeometry* g = geometry();
  if (!g) return {-1, -1};
  const double r = std::hypot(x, y), b = std::atan2(y, x) * 180 / M_PI;
  return {(g->bearingMaxDeg - b) / g->thetaDeg, g->rows - r / g->mu};
}

QPointF PolarView::groundAt(QPointF p) const {
  const PolarGeometry* g = geometry();
  if (!g) return {};
  const double r = (g->rows - p.y()) * g->mu, b = (g->bearingMaxDeg - p.x() * g->thetaDeg) * M_PI / 180;
  return {r * std::cos(b), r * std::sin(b)};
}

double PolarView::toleranceAt(QPoint viewPos) const {
  constexpr int kPx = 8;
  const QPointF a = groundAt(mapToScene(viewPos));
  const QPointF bx = groundAt(mapToScene(viewPos + QPoint(kPx, 0)));
  const QPointF by = groundAt(mapToScene(viewPos + QPoint(0, kPx)));
  // At least a trunk's size: on a zoomed-in view a few pixels are centimetres.
  return std::max({0.25, std::hypot(bx.x() - a.x(), bx.y() - a.y()), std::hypot(by.x() - a.x(), by.y() - a.y())});
}

void PolarView::setAnnotationTool(AnnotationTool* tool) {
  if (!tool) return;
  tool->attach(viewport(), {[this](QPoint p) { return groundAt(mapToScene(p)); },
                            [this](QPoint p) { return geometry() ? toleranceAt(p) : 0.0; }});
}

void PolarView::setSelectedTruth(int index) {
  if (index == selectedTruth_) return;
  selectedTruth_ = index;
  refreshTruth();
}

void PolarView::centreOnGround(double x, double y) {
  if (!geometry()) return;
  centerOn(sceneAt(x, y));
}

void PolarView::setLayerVisible(Layer layer, bool visible) {
  layers_[static_cast<std::size_t>(layer)] = visible;
  applyLayerVisibility();
}

void PolarView::applyLayerVisibility() {
  for (int l = 0; l < LayerCount; ++l)
    for (QGraphicsItem* item : layerItems_[static_cast<std::size_t>(l)])
      item->setVisible(layers_[static_cast<std::size_t>(l)]);
  for (QGraphicsItem* c : coins_) c->update();  // coin items read the event layers when painting
}

void PolarView::setVisibleCoinCount(int n) {
  visibleCoins_ = n < 0 || n >= coinCount() ? -1 : n;
  const int shown = visibleCoinCount();
  for (int i = 0; i < coins_.size(); ++i) coins_[i]->setVisible(i < shown);
  emit visibleCoinCountChanged(shown);
}

int PolarView::visibleCoinCount() const { return visibleCoins_ < 0 ? coinCount() : visibleCoins_; }

int PolarView::coinCount() const { return static_cast<int>(coins_.size()); }

int PolarView::coinPathCount() const {
  return static_cast<int>(std::count_if(coins_.begin(), coins_.end(), [](QGraphicsItem* c) { return c->isVisible(); }));
}

QString PolarView::coinToolTip(int coin) const {
  return coin >= 0 && coin < coins_.size() ? coins_[coin]->toolTip() : QString();
}

QPointF PolarView::detectionCentre(int index) const {
  if (index < 0 || index >= detections_.size()) return {};
  return detections_[index]->sceneBoundingRect().center();
}

void PolarView::highlightDetection(int index) {
  quiet_ = true;
  scene_->clearSelection();
  // The selection is kept even where its square is not drawn (I_1 .. I_{N-1}
  // show no candidates), so switching to I_N shows it.
  const int known = snapshot_ ? static_cast<int>(snapshot_->selection.detections.size()) : 0;
  highlighted_ = index >= 0 && index < known ? index : -1;
  if (highlighted_ >= 0 && highlighted_ < detections_.size()) {
    detections_[highlighted_]->setSelected(true);
    ensureVisible(detections_[highlighted_], 20, 20);
  }
  quiet_ = false;
}

void PolarView::onSelectionChanged() {
  if (quiet_) return;
  int index = -1;
  for (QGraphicsItem* item : scene_->selectedItems())
    if (auto* d = dynamic_cast<DetectionItem*>(item)) index = d->index();
  if (index == highlighted_) return;
  highlighted_ = index;
  emit detectionSelected(index);
}

void PolarView::zoomBy(double factor) {
  // Bounded so the image neither vanishes nor becomes one pixel.
  const double current = transform().m11();
  const double next = std::clamp(current * factor, 0.05, 200.0);
  scale(next / current, next / current);
}

void PolarView::fitImage() {
  if (const PolarGeometry* g = geometry()) fitInView(QRectF(0, 0, g->cols, g->rows), Qt::KeepAspectRatio);
}

void PolarView::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_Space) emit pauseKey();
  else if (event->key() == Qt::Key_Escape) emit stopKey();
  else return QGraphicsView::keyPressEvent(event);
  event->accept();
}

void PolarView::wheelEvent(QWheelEvent* event) {
  zoomBy(std::pow(1.0015, event->angleDelta().y()));
  event->accept();
}

}  // namespace orchard::gui
