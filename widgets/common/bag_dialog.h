#pragma once
// Opening a robot recording: the bag's topics (type, messages, time span),
// the topic whose messages are the frames, an optional partner topic (depth
// for RGB-D, right for stereo) paired by stamp, every N-th message and a time
// window -- the choices the CLI takes as --topic, --depth-topic/--right-topic,
// --every, --from/--to, through the same core selection (io/bag/bag_frames.h).
#include <QDialog>
#include <QStringList>
#include <memory>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace orchard::bag {
struct BagSummary;
}

namespace orchard::gui {

class BagDialog : public QDialog {
  Q_OBJECT

 public:
  // Throws orchard::Error naming the bag when it cannot be opened.
  explicit BagDialog(const QString& bagPath, QWidget* parent = nullptr);
  ~BagDialog() override;

  // The frames the choices give (references, in stamp order); updated as
  // the choices change. Empty when none (the OK button is off).
  QStringList frames() const { return frames_; }
  QString summary() const;  // "120 frames; 3 messages without a partner dropped"

  // The choices, for tests and for a second bag of the same layout.
  void setTopic(const QString& topic);
  void setPairTopic(const QString& topic);  // "" for none
  void setEvery(int n);
  void setWindow(double fromS, double toS);  // seconds from the topic's first message; < 0: open

 private:
  void fillTopics();
  void update();

  QString bag_;
  std::unique_ptr<orchard::bag::BagSummary> summary_;
  QTableWidget* topics_ = nullptr;
  QComboBox* topic_ = nullptr;
  QComboBox* pair_ = nullptr;
  QSpinBox* every_ = nullptr;
  QDoubleSpinBox* from_ = nullptr;
  QDoubleSpinBox* to_ = nullptr;
  QLabel* result_ = nullptr;
  QPushButton* openButton_ = nullptr;
  QStringList frames_;
  std::size_t unmatched_ = 0;
  QString damage_;
};

}  // namespace orchard::gui
