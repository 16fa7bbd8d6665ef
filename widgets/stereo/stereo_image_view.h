#pragma once
// One image of a stereo pair with the segmentation's stages as layers that
// can be toggled: the slices, the valleys of every kernel size (thin) and the
// boxes kept by the NMS (thick), the bright points removed (yellow), the MAD
// rejects (magenta), the sky test's discards (cyan), the cut of the vertical
// continuity test (orange) with its border row, the final mask (green tint)
// and the ground-truth mask's outline (blue). The epipolar line under the
// cursor of either image is drawn in both (rectified pairs: the same row).
//
// Annotation tools turn gestures into requests the workbench makes undoable
// edits of: the brush and the eraser (a drag; the wheel sets the size), the
// polygon (clicks, double-click closes; right button erases), flood fill (a
// click takes the segmentation's region there). With no tool, a click picks
// the pixel (the workbench reads its disparity).
#include <QImage>
#include <QPolygon>
#include <QWidget>
#include <array>

#include "common/view_legend.h"
#include "stereo/stereo_runner.h"

namespace orchard::gui {

class StereoImageView : public QWidget {
  Q_OBJECT

 public:
  enum Layer { Slices, Valleys, Boxes, BrightRemoved, MadRejected, Sky, ContinuityCut, Mask, Truth, LayerCount };
  enum class Tool { Inspect, Brush, Eraser, Polygon, Fill };

  StereoImageView(int side, QWidget* parent = nullptr);  // 0 = left, 1 = right
  int side() const { return side_; }

  void setSnapshot(StereoSnapshotPtr snapshot);
  void setTruthMask(const cv::Mat& mask);  // CV_8U or empty
  void setLayerVisible(Layer layer, bool visible);
  bool layerVisible(Layer layer) const { return layers_[static_cast<std::size_t>(layer)]; }
  void setShowSegmented(bool on);  // I_s instead of the image
  // The image as read, before rectification (a pair with a calibration):
  // the stages' layers are in rectified pixels, so they are not drawn then.
  void setShowRaw(bool on);
  bool showRaw() const { return raw_; }
  void setEpipolarRow(double row);  // image row; NaN hides it
  void setTool(Tool tool);
  Tool tool() const { return tool_; }
  void setBrushRadius(int px);
  int brushRadius() const { return brushRadius_; }
  bool hasImage() const { return !base_.isNull(); }

  // Widget position <-> image pixel.
  QPointF imageAt(QPointF widgetPos) const;
  QPointF widgetAt(QPointF imagePixel) const;
  // The composed picture (image and visible layers) at image resolution.
  QImage composed() const { return composed_; }
  // What the view says about itself: the image shown, the visible layers'
  // colours, the scale (image pixels at the current size).
  ViewLegend legend() const;
  static QColor layerColour(Layer layer);

 signals:
  void hovered(int side, QPointF pixel);     // image pixel under the cursor
  void picked(int side, QPointF pixel);      // Inspect: a click
  void strokeFinished(int side, QVector<QPoint> path, int radius, bool erase);
  void polygonFinished(int side, QPolygon polygon, bool erase);
  void fillRequested(int side, QPoint seed);
  void brushRadiusChanged(int px);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  void compose();
  QRectF imageRect() const;  // where the image is drawn (fitted, aspect kept)

  int side_;
  StereoSnapshotPtr snapshot_;
  cv::Mat truth_;
  QImage base_, composed_;
  std::array<bool, LayerCount> layers_;
  bool segmented_ = false;
  bool raw_ = false;
  double epipolarRow_ = std::numeric_limits<double>::quiet_NaN();
  Tool tool_ = Tool::Inspect;
  int brushRadius_ = 6;
  QVector<QPoint> stroke_;  // the brush path being drawn
  bool strokeErase_ = false;
  QPolygon polygon_;        // the polygon being drawn
  QPointF cursor_{-1, -1};  // image pixel under the mouse
};

// A BGR or grey cv::Mat as a QImage (deep copy).
QImage toQImage(const cv::Mat& mat);

}  // namespace orchard::gui
