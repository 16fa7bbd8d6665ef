#pragma once
// A time slider over the frames of a recording: when the current frame is a
// bag's message, the slider spans the stamps of that bag's frames of the same
// topic, moving it goes to the frame nearest in time, and the label tells the
// time from the first of them ("+12.300 s of 60.000 s, frame 124 of 600").
// Hidden for frames that are files.
#include <QWidget>
#include <cstdint>
#include <vector>

class QLabel;
class QSlider;

namespace orchard::gui {

class FrameList;

class BagTimeSlider : public QWidget {
  Q_OBJECT

 public:
  BagTimeSlider(FrameList* frames, QWidget* parent = nullptr);
  QSlider* slider() const { return slider_; }
  QString text() const;

 private:
  void rebuild();      // the frames of the current frame's bag and topic
  void follow();       // the slider follows the current frame
  void goTo(int ms);   // the frame nearest in time

  FrameList* frames_;
  QSlider* slider_;
  QLabel* label_;
  std::vector<std::pair<std::int64_t, int>> stamps_;  // (stamp ns, row), by stamp
  QString key_;  // bag#topic of stamps_
};

}  // namespace orchard::gui
