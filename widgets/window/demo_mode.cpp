#include "window/demo_mode.h"

#include <QDockWidget>
#include <QEvent>
#include <QFont>
#include <QLabel>
#include <QMainWindow>
#include <QMenuBar>
#include <QStatusBar>
#include <QTimer>

namespace orchard::gui {

namespace {
// Large enough to read from the back of a room on a projector at 1080p.
constexpr double kViewFontScale = 1.5;
constexpr int kBannerPointSize = 22;
// How long after leaving the window system may still be resizing the window.
constexpr int kSettleMs = 500;
}  // namespace

DemoMode::DemoMode(QMainWindow* window, QWidget* views, QLabel* banner)
    : QObject(window), window_(window), views_(views), banner_(banner), timer_(new QTimer(this)) {
  timer_->setInterval(8000);
  connect(timer_, &QTimer::timeout, this, &DemoMode::tick);
  QFont f = banner_->font();
  f.setPointSize(kBannerPointSize);
  f.setBold(true);
  banner_->setFont(f);
  banner_->setAlignment(Qt::AlignCenter);
  banner_->setWordWrap(true);
  banner_->setObjectName("demoBanner");
  banner_->hide();
}

void DemoMode::enter() {
  if (active_) return;
  active_ = true;
  state_ = window_->saveState();
  geometry_ = window_->saveGeometry();
  windowState_ = window_->windowState();
  menuBarShown_ = window_->menuBar()->isVisible();
  statusBarShown_ = window_->statusBar()->isVisible();
  for (QDockWidget* d : window_->findChildren<QDockWidget*>()) d->hide();
  window_->menuBar()->hide();
  window_->statusBar()->hide();
  QFont f = views_->font();
  f.setPointSizeF(f.pointSizeF() * kViewFontScale);
  views_->setFont(f);
  banner_->show();
  window_->showFullScreen();
  timer_->start();
  emit changed(true);
}

void DemoMode::leave() {
  if (!active_) return;
  active_ = false;
  timer_->stop();
  banner_->hide();
  views_->setFont(QFont());  // back to the inherited font
  views_->setAttribute(Qt::WA_SetFont, false);
  window_->menuBar()->setVisible(menuBarShown_);
  window_->statusBar()->setVisible(statusBarShown_);
  // The docks' sizes are laid out against the window's size, so they are put
  // back once the window has left full screen (the window system applies a
  // state change asynchronously), not in the full-screen geometry.
  window_->setWindowState(windowState_);
  window_->restoreGeometry(geometry_);
  window_->restoreState(state_);
  settling_ = true;
  window_->installEventFilter(this);
  QTimer::singleShot(kSettleMs, this, [this] {
    window_->removeEventFilter(this);
    settling_ = false;
    if (!active_) window_->restoreState(state_);
  });
  emit changed(false);
}

bool DemoMode::eventFilter(QObject* watched, QEvent* event) {
  // Every resize on the way back from full screen lays the docks out anew;
  // the saved state is applied after each, once the layout has seen it.
  if (settling_ && !active_ && watched == window_ && event->type() == QEvent::Resize)
    QTimer::singleShot(0, this, [this] {
      if (!active_) window_->restoreState(state_);
    });
  return QObject::eventFilter(watched, event);
}

void DemoMode::setTitle(const QString& paper, const QString& frame) {
  banner_->setText(frame.isEmpty() ? paper : QString("%1 — %2").arg(paper, frame));
}

void DemoMode::setInterval(int ms) { timer_->setInterval(ms); }

int DemoMode::interval() const { return timer_->interval(); }

}  // namespace orchard::gui
