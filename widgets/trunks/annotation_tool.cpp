#include "trunks/annotation_tool.h"

#include <QMouseEvent>
#include <QWidget>
#include <algorithm>
#include <cmath>

#include "common/annotation_document.h"

namespace orchard::gui {

AnnotationTool::AnnotationTool(AnnotationDocument* document, QObject* parent) : QObject(parent), doc_(document) {
  // An edit elsewhere (undo, another view) can remove the selected trunk.
  connect(doc_, &AnnotationDocument::changed, this, [this] {
    if (selected_ >= static_cast<int>(doc_->truth().trunks.size())) selectTruth(-1);
  });
}

void AnnotationTool::attach(QWidget* viewport, GroundMapping mapping) {
  views_.insert(viewport, std::move(mapping));
  viewport->installEventFilter(this);
  connect(viewport, &QObject::destroyed, this, [this, viewport] { views_.remove(viewport); });
}

bool AnnotationTool::eventFilter(QObject* watched, QEvent* event) {
  const auto it = views_.constFind(watched);
  if (it == views_.constEnd()) return false;
  const auto type = event->type();
  if (type != QEvent::MouseButtonPress && type != QEvent::MouseMove && type != QEvent::MouseButtonRelease &&
      type != QEvent::MouseButtonDblClick)
    return false;
  auto* e = static_cast<QMouseEvent*>(event);
  const QPoint pos = e->position().toPoint();
  const QPointF g = it->ground(pos);
  switch (type) {
    case QEvent::MouseButtonPress:
      return e->button() == Qt::LeftButton && press(g.x(), g.y(), it->tolerance(pos));
    case QEvent::MouseMove:
      if (!dragging_) return false;
      drag(g.x(), g.y());
      return true;
    case QEvent::MouseButtonRelease:
      if (!dragging_) return false;
      release();
      return true;
    default:  // double-click
      if (e->button() != Qt::LeftButton) return false;
      doubleClick(g.x(), g.y(), it->tolerance(pos));
      return true;
  }
}

void AnnotationTool::setDetections(const std::vector<orchard::trunks::TrunkDetection>& detections) {
  detections_ = detections;
}

bool AnnotationTool::press(double x, double y, double tolerance) {
  const int hit = doc_->trunkAt(x, y, tolerance);
  if (hit < 0) return false;
  selectTruth(hit);
  dragging_ = !doc_->readOnly();
  return true;
}

void AnnotationTool::drag(double x, double y) {
  if (dragging_ && selected_ >= 0) doc_->moveTrunk(selected_, x, y);
}

void AnnotationTool::release() { dragging_ = false; }

int AnnotationTool::detectionAt(double x, double y, double tolerance) const {
  int best = -1;
  double bestD = tolerance;
  for (std::size_t i = 0; i < detections_.size(); ++i) {
    const double d = std::hypot(detections_[i].x - x, detections_[i].y - y);
    if (d <= bestD) bestD = d, best = static_cast<int>(i);
  }
  return best;
}

void AnnotationTool::doubleClick(double x, double y, double tolerance) {
  const int trunk = doc_->trunkAt(x, y, tolerance);
  if (trunk >= 0) {
    selectTruth(trunk);
    return;
  }
  const int det = detectionAt(x, y, tolerance);
  if (det >= 0) acceptDetection(det);
  else addAt(x, y);
}

void AnnotationTool::addAt(double x, double y) {
  if (doc_->addTrunk(x, y, defaultDiameter_)) selectTruth(static_cast<int>(doc_->truth().trunks.size()) - 1);
}

void AnnotationTool::selectTruth(int index) {
  if (index < -1 || index >= static_cast<int>(doc_->truth().trunks.size())) index = -1;
  if (index == selected_) return;
  selected_ = index;
  emit selectionChanged(index);
}

void AnnotationTool::deleteSelected() {
  if (selected_ < 0) return;
  const int index = selected_;
  selectTruth(-1);
  doc_->deleteTrunk(index);
}

void AnnotationTool::growSelected(double delta) {
  if (selected_ < 0) return;
  const double d = std::clamp(doc_->truth().trunks[static_cast<std::size_t>(selected_)].diameter + delta, 0.01, 3.0);
  if (doc_->setTrunkDiameter(selected_, d)) defaultDiameter_ = d;
}

void AnnotationTool::toggleSelectedVisible() {
  if (selected_ < 0) return;
  doc_->setTrunkVisible(selected_, !doc_->truth().trunks[static_cast<std::size_t>(selected_)].visible);
}

bool AnnotationTool::acceptDetection(int index) {
  if (index < 0 || index >= static_cast<int>(detections_.size())) return false;
  const auto& d = detections_[static_cast<std::size_t>(index)];
  // The estimated diameter where the pipeline has one; else the default.
  const double diameter = d.diameter > 0 ? d.diameter : defaultDiameter_;
  if (!doc_->acceptDetection(d.x, d.y, diameter)) return false;
  selectTruth(static_cast<int>(doc_->truth().trunks.size()) - 1);
  return true;
}

bool AnnotationTool::rejectDetection(int index) {
  if (index < 0 || index >= static_cast<int>(detections_.size())) return false;
  const auto& d = detections_[static_cast<std::size_t>(index)];
  return doc_->markFalsePositive(d.x, d.y);
}

void AnnotationTool::setDefaultDiameter(double metres) { defaultDiameter_ = std::clamp(metres, 0.01, 3.0); }

}  // namespace orchard::gui
