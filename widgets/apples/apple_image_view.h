#pragma once
// The apple pipeline's colour image with its results drawn in layers that can
// be toggled: the pixels kept by the distance filter (P_d, blue tint) and by
// the colour filter (P_r, magenta tint), the circular Hough circles of split
// clusters (yellow, dashed), the detected apples (the projected sphere at its
// pixel with its diameter: green, a red cross when a reviewer rejected it),
// the ground-truth apples (their image box when known, else the projected
// sphere; blue, the selected one yellow) and the rejection marks.
//
// Scene units are image pixels: pixel (u, v) (OpenCV's pixel-centre
// convention) covers [u, u+1) x [v, v+1), so items line up at any zoom.
//
// Gestures (the workbench turns them into annotation edits): a click on a
// ground-truth apple selects it (dragging moves nothing: apples are placed
// from the depth, not by hand), a click on a detection selects it, a drag
// elsewhere pans, the wheel zooms, a double-click asks for an apple there.
#include <QGraphicsView>
#include <QVector>
#include <array>
#include <optional>

#include "annotation/frame_truth.h"
#include "apples/apple_runner.h"
#include "common/view_legend.h"

class QGraphicsPixmapItem;

namespace orchard::gui {

class AppleImageView : public QGraphicsView {
  Q_OBJECT

 public:
  enum Layer { DistanceKept, ColourKept, HoughCircles, Detections, GroundTruth, Rejected, LayerCount };

  explicit AppleImageView(QWidget* parent = nullptr);

  void setSnapshot(AppleSnapshotPtr snapshot);  // keeps the zoom while the image size stays
  AppleSnapshotPtr snapshot() const { return snapshot_; }
  void setGroundTruth(const orchard::FrameTruth& truth);

  void setLayerVisible(Layer layer, bool visible);
  bool layerVisible(Layer layer) const { return layers_[static_cast<std::size_t>(layer)]; }
  // Items drawn in a layer (hidden ones included), for tests and the status.
  int itemCount(Layer layer) const { return static_cast<int>(layerItems_[static_cast<std::size_t>(layer)].size()); }
  int visibleItemCount(Layer layer) const;
  bool hasImage() const;

  // Selection, drawn highlighted; setting it emits nothing (linked views
  // cannot ping-pong). -1 clears.
  void setSelectedTruth(int index);
  int selectedTruth() const { return selectedTruth_; }
  void highlightDetection(int index);
  int highlightedDetection() const { return highlighted_; }
  bool detectionRejected(int index) const;  // drawn as rejected (a mark within 1 cm)

  // Scene position <-> image pixel (u, v).
  static QPointF sceneAt(double u, double v) { return {u + 0.5, v + 0.5}; }
  static QPointF pixelAt(QPointF scene) { return scene - QPointF(0.5, 0.5); }
  // The truth apple / detection under an image pixel (smallest first), -1: none.
  int truthAt(QPointF pixel, double tolerancePx = 3) const;
  int detectionAt(QPointF pixel, double tolerancePx = 3) const;

  // What the view says about itself: the image, the visible layers'
  // colours, the scale of image pixels at the current zoom.
  ViewLegend legend() const;

  void zoomBy(double factor);
  void setZoom(double scale);  // screen pixels per image pixel
  double zoom() const { return transform().m11(); }
  void fitImage();  // also: the image follows the view's size again

 signals:
  void truthSelected(int index);
  void detectionSelected(int index);
  void addRequested(double u, double v);  // double-click at image pixel (u, v)

 protected:
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void drawForeground(QPainter* painter, const QRectF& rect) override;

 private:
  struct Disc {  // what a drawn apple covers, for hit tests
    QPointF centre;
    double radius = 0;
    QRectF box;  // truth with a known box: that box
  };
  void rebuild();
  void addTints();
  void addCircles();
  void addDetections();
  void addTruth();
  void clearLayer(Layer layer);
  void restyle();
  void applyLayerVisibility();
  std::optional<Disc> projected(const Eigen::Vector3d& centre, double diameter) const;

  QGraphicsScene* scene_;
  QGraphicsPixmapItem* image_ = nullptr;
  QGraphicsItem* noImage_ = nullptr;
  AppleSnapshotPtr snapshot_;
  orchard::FrameTruth truth_;
  std::array<bool, LayerCount> layers_;
  std::array<QVector<QGraphicsItem*>, LayerCount> layerItems_;
  QVector<QGraphicsItem*> detectionItems_;  // per snapshot apple (null: not drawable)
  QVector<QGraphicsItem*> truthItems_;      // per truth apple (null: not drawable)
  QVector<Disc> detectionDiscs_, truthDiscs_;
  QVector<bool> rejected_;
  QSize imageSize_;
  int selectedTruth_ = -1;
  int highlighted_ = -1;
  bool userZoomed_ = false;  // until the user zooms, the image follows the view's size
};

}  // namespace orchard::gui
