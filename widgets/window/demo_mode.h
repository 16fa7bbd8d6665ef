#pragma once
// Demo mode, for an audience: the window goes full screen with only the
// pipeline's views and a title naming the paper and the frame in large type;
// every dock (parameters, frames, tables, messages) and the menu bar are
// hidden, and a timer advances through the frames. Leaving restores the
// window exactly as it was: its dock and splitter state, geometry and window
// state are saved on entry and put back on exit.
#include <QByteArray>
#include <QObject>
#include <QString>

class QLabel;
class QMainWindow;
class QTimer;
class QWidget;

namespace orchard::gui {

class DemoMode : public QObject {
  Q_OBJECT

 public:
  // views: the widget whose font is enlarged (the central views); banner: the
  // title label above them, hidden outside demo mode.
  DemoMode(QMainWindow* window, QWidget* views, QLabel* banner);
  bool active() const { return active_; }
  void enter();
  void leave();
  void setTitle(const QString& paper, const QString& frame);
  void setInterval(int ms);
  int interval() const;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 signals:
  void tick();  // time to show the next frame
  void changed(bool active);

 private:
  QMainWindow* window_;
  QWidget* views_;
  QLabel* banner_;
  QTimer* timer_;
  bool active_ = false;
  QByteArray state_, geometry_;
  Qt::WindowStates windowState_;
  bool menuBarShown_ = true, statusBarShown_ = true;
  bool settling_ = false;  // just left: the window may still be resizing
};

}  // namespace orchard::gui
