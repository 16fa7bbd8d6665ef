#pragma once
// What a row of a detection table is once the frame is scored: a candidate
// the pipeline rejected or accepted and, against the frame's ground truth, a
// match, a false positive, a "don't care" (matched to a truth marked not
// visible, in neither count) or a ground-truth object nothing found. The same
// words and colours in every pipeline's table, and one filter over them, so
// a researcher can list only the errors of a frame.
#include <QColor>
#include <QComboBox>
#include <QString>
#include <optional>

class QTableWidget;
class QTableWidgetItem;

namespace orchard::gui {

enum class DetectionStatus { Rejected, Accepted, Matched, FalsePositive, DontCare, MissedTruth };

QString statusText(DetectionStatus status);
QString statusHelp(DetectionStatus status);  // the tooltip: what it means
QColor statusColour(DetectionStatus status);
// A table cell showing the status; the status itself is kept in Qt::UserRole.
QTableWidgetItem* statusItem(DetectionStatus status);
// The status a cell made by statusItem holds; nullopt for any other cell.
std::optional<DetectionStatus> statusOf(const QTableWidget& table, int row, int column);

// Which rows of a table to show, by their status cell. The entries carry
// their counts ("False positives (2)"); apply() after the table is refilled.
class StatusFilter : public QComboBox {
  Q_OBJECT

 public:
  enum Show { All, Kept, RejectedOnly, MatchedOnly, FalsePositives, Missed, Errors, ShowCount };

  StatusFilter(QTableWidget* table, int statusColumn, QWidget* parent = nullptr);
  void setShow(Show show);
  Show show() const { return static_cast<Show>(currentIndex()); }
  static bool shows(Show show, DetectionStatus status);
  void apply();  // hides the rows the choice leaves out, recounts the entries
  int shownRows() const;

 private:
  QTableWidget* table_;
  int column_;
};

// The page a tab holds: the filter's one-line bar above the table.
QWidget* tableWithFilter(QTableWidget* table, StatusFilter* filter);

}  // namespace orchard::gui
