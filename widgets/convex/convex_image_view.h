#pragma once
// The depth image of a convex-surface run (or its colour image, when the
// frame has one) with the pipeline's stages as layers that can be toggled:
// the mesh (the kept triangles' edges, faint), the rejected triangles tinted
// by reason (grazing red, over holes blue), the segments (each its colour), the fruit's
// exact outlines (yellow, from the label image) and the person's FruitMark
// boxes (by category). Stepping the region growing (setStep) replaces the
// finished segments by the replayed state: the segments grown so far, the
// refused triangles (magenta) and the event's triangle outlined.
//
// Mouse: hovering reports the pixel (the workbench shows the tooltip), a
// click picks it (the workbench selects the fruit there), keys 1/2/3 ask to
// set the selected fruit's category.
#include <QImage>
#include <QWidget>
#include <array>
#include <optional>

#include "annotation/convex_truth.h"
#include "common/view_legend.h"
#include "convex/convex_runner.h"
#include "convex/grow_trace_step.h"

namespace orchard::gui {

class ConvexImageView : public QWidget {
  Q_OBJECT

 public:
  enum Layer { Mesh, Rejected, Segments, Truth, Marks, LayerCount };

  explicit ConvexImageView(QWidget* parent = nullptr);

  void setSnapshot(ConvexSnapshotPtr snapshot);  // shows the finished growing
  // Replays the growing up to trace event `event` (-1: finished).
  void setStep(int event);
  int step() const { return step_.event; }
  const GrowTraceStep& stepState() const { return step_; }
  void setMarks(const orchard::FruitMarkList& marks);
  void setSelection(const std::optional<orchard::ImageBox>& box);
  void setLayerVisible(Layer layer, bool visible);
  bool layerVisible(Layer layer) const { return layers_[static_cast<std::size_t>(layer)]; }
  void setShowColor(bool on);               // the colour image under the layers (when the frame has one)
  void showHoverText(const QString& text);  // as the tooltip at the cursor

  // Widget position <-> image pixel.
  QPointF imageAt(QPointF widgetPos) const;
  QPointF widgetAt(QPointF imagePixel) const;
  // The composed picture (image and visible pixel layers) at image resolution.
  QImage composed() const { return composed_; }
  // What the view says about itself: the image (and the growing event shown),
  // the visible layers' colours, the scale of image pixels.
  ViewLegend legend() const;
  // The base picture alone (depth or colour), for comparisons.
  QImage base() const { return base_; }

 signals:
  void hovered(QPointF pixel);
  void picked(QPointF pixel);
  void categoryKey(int category);  // 1, 2, 3

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void compose();
  QRectF imageRect() const;

  ConvexSnapshotPtr snapshot_;
  GrowTraceStep step_;
  orchard::FruitMarkList marks_;
  std::optional<orchard::ImageBox> selection_;
  QImage base_, composed_;
  std::array<bool, LayerCount> layers_;
  bool color_ = false;
  QPoint lastGlobal_;
};

// A BGR or grey cv::Mat as a QImage (deep copy).
QImage bgrToQImage(const cv::Mat& mat);
// The depth as grey, near bright, far dark, no depth black (as the core's mesh picture).
QImage depthToQImage(const cv::Mat& z);

}  // namespace orchard::gui
