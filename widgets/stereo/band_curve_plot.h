#pragma once
// The column curves (Eq. 2) of one slice, one per kernel size, each
// normalised to [0, 1] on its slice as the valley test sees it, with the
// threshold alpha and the boxes the slice kept: why a valley was or was not
// taken.
#include <QWidget>

#include "stereo/stereo_runner.h"

namespace orchard::gui {

class BandCurvePlot : public QWidget {
  Q_OBJECT

 public:
  explicit BandCurvePlot(QWidget* parent = nullptr);
  void setSnapshot(StereoSnapshotPtr snapshot);
  void setBand(int side, int band);  // clamped to the slices there are
  int band() const { return band_; }
  int side() const { return side_; }
  int bandCount() const;

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  StereoSnapshotPtr snapshot_;
  int side_ = 0, band_ = 0;
};

}  // namespace orchard::gui
