#pragma once
// The ground seen from above, in metres: the frame's points coloured by height
// above the ground plane, the detections as circles of their estimated
// diameter, the ground truth and the rejection marks. The view where trunk
// positions and diameters are annotated most precisely (true scale, no polar
// distortion); it shares the annotation gestures of the polar view.
//
// Scene coordinates: scene x = -y (left is left), scene y = -x (ahead is up).
#include <QGraphicsView>
#include <QPixmap>
#include <Eigen/Core>
#include <memory>
#include <optional>

#include "annotation/frame_truth.h"
#include "trunks/pipeline_runner.h"

namespace orchard::gui {

class AnnotationTool;

class TopDownView : public QGraphicsView {
  Q_OBJECT

 public:
  explicit TopDownView(QWidget* parent = nullptr);
  // What a new frame shows (scene units: the view's ground metres): the
  // up to 15 m ahead of the sensor, 12 m to each side.
  static QRectF homeRect() { return QRectF(-12, -15, 24, 16); }

  void setSnapshot(TrunkSnapshotPtr snapshot);
  void setGroundTruth(const orchard::FrameTruth& truth);
  void setAnnotationTool(AnnotationTool* tool);
  void setSelectedTruth(int index);
  void highlightDetection(int index);
  void centreOnGround(double x, double y);

  static QPointF sceneAt(double x, double y) { return {-y, -x}; }
  static QPointF groundAt(QPointF scene) { return {-scene.y(), -scene.x()}; }
  int truthItemCount() const { return truthItems_; }  // drawn trunks + marks, for tests
  bool hasImage() const { return hasImage_; }
  int pointImagesMade() const { return pointImagesMade_; }  // each bins every point of the cloud

 protected:
  void wheelEvent(QWheelEvent* event) override;
  // Title, legend and a metre scale bar over the view.
  void drawForeground(QPainter* painter, const QRectF& rect) override;

 private:
  void rebuild();
  void addPoints();
  QPixmap pointImage() const;  // highest point per 5 cm cell, as heights
  void addDetections();
  void addTruth();
  double toleranceAt(QPoint viewPos) const;

  QGraphicsScene* scene_;
  TrunkSnapshotPtr snapshot_;
  // The last point image and what it was made from.
  QPixmap pointImage_;
  std::shared_ptr<const orchard::PointCloud> imageCloud_;
  Eigen::Matrix4f imageFrom_ = Eigen::Matrix4f::Zero();
  int pointImagesMade_ = 0;
  std::optional<orchard::FrameTruth> truth_;
  int selectedTruth_ = -1;
  int highlighted_ = -1;
  int truthItems_ = 0;
  bool hasImage_ = false;
  bool fitted_ = false;
};

}  // namespace orchard::gui
