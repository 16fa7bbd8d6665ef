#pragma once
// A scan seen from above in its own coordinates (x right, y up, metres):
// the highest point per cell coloured by height, the scan's tree map, and a
// virtual sensor's place and field of view. A click places the sensor, a
// drag from there aims it; the wheel zooms. Where "view it as a sensor"
// picks its pose.
#include <QGraphicsView>
#include <memory>
#include <optional>

#include "annotation/frame_truth.h"
#include "framework/cloud.h"

namespace orchard::gui {

class PoseMapView : public QGraphicsView {
  Q_OBJECT

 public:
  explicit PoseMapView(QWidget* parent = nullptr);

  void setScan(std::shared_ptr<const orchard::PointCloud> scan, const std::optional<orchard::FrameTruth>& treeMap);
  // The sensor drawn: position, heading (deg, counter-clockwise from +x),
  // horizontal field of view and range.
  void setSensor(double x, double y, double yawDeg, double hfovDeg, double range);
  QRectF scanBounds() const { return bounds_; }  // world x, y
  double cellSize() const { return cell_; }

  static QPointF sceneAt(double x, double y) { return {x, -y}; }
  static QPointF worldAt(QPointF scene) { return {scene.x(), -scene.y()}; }

 signals:
  void poseEdited(double x, double y, double yawDeg);  // by the mouse

 protected:
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void drawForeground(QPainter* painter, const QRectF& rect) override;

 private:
  void drawSensor();

  QGraphicsScene* scene_;
  QList<QGraphicsItem*> sensorItems_;
  QRectF bounds_;
  double cell_ = 0.05;
  bool hasTreeMap_ = false;
  bool userZoomed_ = false;
  bool dragging_ = false;
  double x_ = 0, y_ = 0, yawDeg_ = 0, hfovDeg_ = 90, range_ = 20;
};

}  // namespace orchard::gui
