#include "common/bag_time_slider.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <algorithm>

#include "common/frame_list.h"
#include "io/bag/bag_frames.h"

namespace orchard::gui {

namespace {
// "bag#topic" of a frame; empty for a file.
QString keyOf(const QString& path) {
  const auto r = orchard::bag::parseBagFrameRef(path.toStdString());
  return r ? QString::fromStdString(r->bag + "#" + r->first.topic) : QString();
}
}  // namespace

BagTimeSlider::BagTimeSlider(FrameList* frames, QWidget* parent) : QWidget(parent), frames_(frames) {
  setObjectName("bagTimeSlider");
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  slider_ = new QSlider(Qt::Horizontal, this);
  label_ = new QLabel(this);
  layout->addWidget(slider_, 1);
  layout->addWidget(label_);
  connect(slider_, &QSlider::valueChanged, this, &BagTimeSlider::goTo);
  connect(frames_, &FrameList::framesChanged, this, [this] { key_.clear(), follow(); });
  connect(frames_, &FrameList::currentRowChanged, this, [this] { follow(); });
  hide();
}

void BagTimeSlider::rebuild() {
  stamps_.clear();
  key_ = keyOf(frames_->currentPath());
  if (key_.isEmpty()) return;
  const QStringList paths = frames_->paths();
  for (int row = 0; row < paths.size(); ++row) {
    if (keyOf(paths[row]) != key_) continue;
    stamps_.emplace_back(orchard::bag::parseBagFrameRef(paths[row].toStdString())->first.stampNs, row);
  }
  std::sort(stamps_.begin(), stamps_.end());
  const QSignalBlocker block(slider_);
  slider_->setRange(0, static_cast<int>((stamps_.back().first - stamps_.front().first) / 1000000));
  slider_->setPageStep(std::max(1, slider_->maximum() / 20));
}

void BagTimeSlider::follow() {
  const QString key = keyOf(frames_->currentPath());
  if (key.isEmpty()) {
    hide();
    return;
  }
  if (key != key_) rebuild();
  show();
  const int row = frames_->currentRow();
  const auto it = std::find_if(stamps_.begin(), stamps_.end(), [row](const auto& s) { return s.second == row; });
  if (it == stamps_.end()) return;
  const QSignalBlocker block(slider_);
  slider_->setValue(static_cast<int>((it->first - stamps_.front().first) / 1000000));
  label_->setText(text());
}

void BagTimeSlider::goTo(int ms) {
  if (stamps_.empty()) return;
  const std::int64_t target = stamps_.front().first + static_cast<std::int64_t>(ms) * 1000000;
  const auto nearest = std::min_element(stamps_.begin(), stamps_.end(), [target](const auto& a, const auto& b) {
    return std::llabs(a.first - target) < std::llabs(b.first - target);
  });
  if (nearest->second != frames_->currentRow()) frames_->setCurrentRow(nearest->second);
  label_->setText(text());
}

QString BagTimeSlider::text() const {
  if (stamps_.empty()) return {};
  const int row = frames_->currentRow();
  const auto it = std::find_if(stamps_.begin(), stamps_.end(), [row](const auto& s) { return s.second == row; });
  if (it == stamps_.end()) return {};
  const double t = static_cast<double>(it->first - stamps_.front().first) * 1e-9;
  const double span = static_cast<double>(stamps_.back().first - stamps_.front().first) * 1e-9;
  return tr("+%1 s of %2 s, frame %3 of %4")
      .arg(t, 0, 'f', 3)
      .arg(span, 0, 'f', 3)
      .arg(it - stamps_.begin() + 1)
      .arg(stamps_.size());
}

}  // namespace orchard::gui
