#include "trunks/coin_player.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QStyle>
#include <QToolButton>
#include <algorithm>

#include "trunks/polar_view.h"

namespace orchard::gui {

namespace {
constexpr int kTickMs = 30;  // ~33 redraws per second, whatever the speed
const double kSpeeds[] = {0.25, 0.5, 1, 2, 4, 8};
}  // namespace

CoinPlayer::CoinPlayer(PolarView* view, QWidget* parent) : QWidget(parent), view_(view) {
  setObjectName("coinPlayer");
  const auto button = [this](QStyle::StandardPixmap icon, const QString& tip) {
    auto* b = new QToolButton(this);
    b->setIcon(style()->standardIcon(icon));
    b->setToolTip(tip);
    b->setAutoRaise(true);
    return b;
  };
  playButton_ = button(QStyle::SP_MediaPlay, tr("Play the coin dropping (A); Space pauses"));
  stepButton_ = button(QStyle::SP_MediaSeekForward, tr("One coin more (.)"));
  stopButton_ = button(QStyle::SP_MediaStop, tr("Stop and show every coin (Esc in the polar view)"));
  speedBox_ = new QComboBox(this);
  for (double s : kSpeeds) speedBox_->addItem(QString("%1×").arg(s), s);
  speedBox_->setCurrentIndex(2);
  speedBox_->setToolTip(tr("Speed: 1× plays a whole level in %1 s").arg(kLevelSeconds));
  position_ = new QLabel(this);
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(4, 0, 4, 0);
  row->addWidget(new QLabel(tr("Coins:"), this));
  for (QWidget* w : {static_cast<QWidget*>(playButton_), static_cast<QWidget*>(stepButton_),
                     static_cast<QWidget*>(stopButton_), static_cast<QWidget*>(speedBox_)})
    row->addWidget(w);
  row->addWidget(position_, 1);

  timer_.setInterval(kTickMs);
  connect(&timer_, &QTimer::timeout, this, &CoinPlayer::tick);
  connect(playButton_, &QToolButton::clicked, this, [this] {
    if (playing()) pause();
    else if (paused_) resume();
    else play();
  });
  connect(stepButton_, &QToolButton::clicked, this, &CoinPlayer::step);
  connect(stopButton_, &QToolButton::clicked, this, &CoinPlayer::stop);
  connect(speedBox_, &QComboBox::currentIndexChanged, this,
          [this](int i) { speed_ = speedBox_->itemData(i).toDouble(); });
  connect(view_, &PolarView::visibleCoinCountChanged, this, &CoinPlayer::refresh);
  connect(view_, &PolarView::pauseKey, this, &CoinPlayer::togglePause);
  connect(view_, &PolarView::stopKey, this, &CoinPlayer::stop);
  refresh();
}

double CoinPlayer::levelMs() const { return kLevelSeconds * 1000 / speed_; }

void CoinPlayer::play() {
  if (view_->coinCount() == 0) return;
  paused_ = false;
  due_ = 0;
  view_->setVisibleCoinCount(0);
  timer_.start();
  refresh();
}

void CoinPlayer::pause() {
  if (!playing()) return;
  timer_.stop();
  paused_ = true;
  refresh();
}

void CoinPlayer::resume() {
  if (!paused_) return;
  paused_ = false;
  timer_.start();
  refresh();
}

void CoinPlayer::togglePause() {
  if (playing()) pause();
  else if (paused_) resume();
  else play();
}

void CoinPlayer::step() {
  timer_.stop();
  paused_ = view_->coinCount() > 0;
  const int shown = view_->visibleCoinCount();
  view_->setVisibleCoinCount(shown >= view_->coinCount() ? 1 : shown + 1);
  refresh();
}

void CoinPlayer::stop() {
  timer_.stop();
  paused_ = false;
  view_->setVisibleCoinCount(-1);
  refresh();
}

void CoinPlayer::setSpeed(double factor) {
  const auto* best = std::min_element(std::begin(kSpeeds), std::end(kSpeeds),
                                      [factor](double a, double b) { return std::abs(a - factor) < std::abs(b - factor); });
  speedBox_->setCurrentIndex(static_cast<int>(best - std::begin(kSpeeds)));
  speed_ = factor;
}

void CoinPlayer::tick() {
  const int total = view_->coinCount();
  if (total == 0) return stop();
  due_ += total * kTickMs / levelMs();
  const int add = static_cast<int>(due_);
  due_ -= add;
  const int next = std::min(total, view_->visibleCoinCount() + add);
  if (next >= total) {
    timer_.stop();
    view_->setVisibleCoinCount(-1);
  } else if (add > 0) {
    view_->setVisibleCoinCount(next);
  }
  refresh();
}

void CoinPlayer::refresh() {
  playButton_->setIcon(style()->standardIcon(playing() ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
  const int total = view_->coinCount();
  position_->setText(total == 0 ? tr("none on this level")
                                : tr("%1 of %2%3")
                                      .arg(view_->visibleCoinCount())
                                      .arg(total)
                                      .arg(playing() ? tr("  (playing)") : paused_ ? tr("  (paused)") : QString()));
  emit stateChanged();
}

}  // namespace orchard::gui
