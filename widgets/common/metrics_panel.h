#pragma once
// Live scores while tuning, for any pipeline: its figures (the MetricList its
// evaluation gives: precision and recall per range band, TPR per visibility
// group...) for the current frame and for the whole dataset, each next to the
// value of the previous parameter set with a better/worse mark (▲ green,
// ▼ red, = unchanged). Rows are the figures' groups, columns their keys.
// Below, the current frame's errors (misses, false positives); clicking one
// asks to jump to it.
//
// "Previous" is what was shown before the last parametersChanged(): the
// caller calls it when a parameter changes, not when an annotation does, so
// fixing the ground truth never moves the baseline the tuning is judged by.
// The panel only lays out figures the core computed.
#include <QString>
#include <QWidget>
#include <array>
#include <optional>
#include <vector>

#include "framework/pipeline_interface.h"

class QLabel;
class QListWidget;
class QListWidgetItem;
class QTableWidget;

namespace orchard::gui {

class MetricsPanel : public QWidget {
  Q_OBJECT

 public:
  enum class Section { Frame = 0, Dataset = 1 };
  enum class Trend { None, Better, Worse, Same };  // None: no previous value, or undefined

  // One error of the current frame, where the views can show it.
  struct ErrorItem {
    QString what;      // "missed trunk", "false positive"
    double x = 0, y = 0;  // the pipeline's view coordinates (trunks: ground frame, m)
    bool missed = false;  // a truth not found (else a false detection)
    int index = -1;       // into the truth's objects (missed) or the detections
    double order = 0;     // listed by increasing order (e.g. range)
  };

  explicit MetricsPanel(QWidget* parent = nullptr);

  // nullopt: no ground truth for this frame / no annotated frame.
  void setFrameMetrics(std::optional<orchard::MetricList> metrics);
  void setDatasetMetrics(std::optional<orchard::MetricList> metrics, int annotatedFrames, int frames);
  void setFrameErrors(std::vector<ErrorItem> errors);
  void clearFrameErrors();

  // The shown values become the baseline the next ones are compared with.
  void parametersChanged();
  // Another frame is shown: its previous values belong to the old frame.
  void resetFrameBaseline();

  // For tests (and tooltips): rows are the groups in the metrics' order.
  int rowCount(Section section) const;
  QString rowName(Section section, int row) const;
  int columnOf(Section section, const QString& key) const;  // -1: no such column
  QString cellText(Section section, int row, const QString& key) const;
  Trend trend(Section section, int row, const QString& key) const;
  QString summaryText(Section section) const;
  int errorCount() const;
  QString errorText(int row) const;
  QListWidget* errorList() const { return errors_; }
  QTableWidget* table(Section section) const { return parts_[index(section)].table; }

 signals:
  void jumpTo(const orchard::gui::MetricsPanel::ErrorItem& error);

 private:
  struct Part {
    QLabel* title = nullptr;
    QTableWidget* table = nullptr;
    std::optional<orchard::MetricList> current, previous;
    std::optional<orchard::MetricList> layout;  // the last figures shown: rows and columns stay without any
    std::vector<std::string> keys;  // the columns
    QString summary;
  };
  static int index(Section s) { return static_cast<int>(s); }
  void render(Part& part);
  void onErrorClicked(QListWidgetItem* item);

  std::array<Part, 2> parts_;
  std::vector<ErrorItem> errorItems_;
  QListWidget* errors_ = nullptr;
  QLabel* errorsTitle_ = nullptr;
};

}  // namespace orchard::gui
