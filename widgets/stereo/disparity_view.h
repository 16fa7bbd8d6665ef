#pragma once
// A disparity map in colour (0 .. the disparities searched, JET; no
// disparity: black) with its colour bar and the value under the cursor, or
// its error against the ground truth (|D - T|, 0 .. 5 px; pixels over delta
// marked): how the chosen matcher does, live.
#include <QImage>
#include <QWidget>
#include <opencv2/core.hpp>

namespace orchard::gui {

class DisparityView : public QWidget {
  Q_OBJECT

 public:
  explicit DisparityView(QWidget* parent = nullptr);
  // range: the largest disparity the colours span; truth may be empty.
  void setDisparity(const cv::Mat& disparity, int range, const cv::Mat& truth, const QString& title);
  void setShowError(bool on);
  bool showError() const { return error_; }
  double valueAt(QPointF imagePixel) const;  // NaN: none
  QImage picture() const { return picture_; }

 signals:
  void hovered(QPointF imagePixel);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;

 private:
  void rebuild();
  QRectF imageRect() const;

  cv::Mat disparity_, truth_;
  int range_ = 64;
  QString title_;
  bool error_ = false;
  QImage picture_;
  QPointF cursor_{-1, -1};
};

}  // namespace orchard::gui
