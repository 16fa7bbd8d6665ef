#pragma once
// Plays the coin dropping of the polar view's shown level like a video:
// play / pause (Space), one coin forward, stop (Esc: all coins shown
// again), and a speed. Speeds are relative to a whole level in eight
// seconds — a level holds from a few dozen to a thousand coins, so a fixed
// time per coin is either a blink or half a minute (the old 40 ms per coin
// took 30 s on the demo scene). Demo mode plays at 1x, so a level finishes
// well within its eight-second frame.
#include <QWidget>
#include <QTimer>

class QComboBox;
class QLabel;
class QToolButton;

namespace orchard::gui {

class PolarView;

class CoinPlayer : public QWidget {
  Q_OBJECT

 public:
  static constexpr double kLevelSeconds = 8;  // a whole level at 1x

  explicit CoinPlayer(PolarView* view, QWidget* parent = nullptr);

  void play();        // from the first coin
  void pause();
  void resume();      // from where it paused
  void togglePause();  // Space
  void step();        // one coin more (stops playing); after the last, the first
  void stop();        // all coins, as before playing
  bool playing() const { return timer_.isActive(); }
  bool paused() const { return paused_; }
  void setSpeed(double factor);  // 0.25x ... 8x of kLevelSeconds per level
  double speed() const { return speed_; }
  // Milliseconds the whole shown level takes at the current speed.
  double levelMs() const;

 signals:
  void stateChanged();

 private:
  void tick();
  void refresh();

  PolarView* view_;
  QTimer timer_;
  double speed_ = 1;
  double due_ = 0;  // coins owed to the clock (fractions carry over)
  bool paused_ = false;
  QToolButton* playButton_;
  QToolButton* stepButton_;
  QToolButton* stopButton_;
  QComboBox* speedBox_;
  QLabel* position_;
};

}  // namespace orchard::gui
