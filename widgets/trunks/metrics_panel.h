#pragma once
// Live scores while tuning: precision, recall, counts and position error per
// range band, for the current frame and for the whole dataset, each next to
// the value of the previous parameter set with a better/worse mark (▲ green,
// ▼ red, = unchanged). Below, the current frame's missed trunks and false
// positives; clicking one asks to jump to it.
//
// "Previous" is what was shown before the last parametersChanged(): the
// caller calls it when a parameter changes, not when an annotation does, so
// fixing the ground truth never moves the baseline the tuning is judged by.
// The panel only lays out evaluations the core computed.
#include <QString>
#include <QWidget>
#include <array>
#include <optional>
#include <vector>

#include "annotation/frame_truth.h"
#include "trunks/trunk_eval.h"

class QLabel;
class QListWidget;
class QListWidgetItem;
class QTableWidget;

namespace orchard::gui {

class MetricsPanel : public QWidget {
  Q_OBJECT

 public:
  enum class Section { Frame = 0, Dataset = 1 };
  // Table columns; rows are the bands ("0-5 m", ..., "Total").
  enum class Column { Precision = 0, Recall, Truths, Detections, PositionError };
  enum class Trend { None, Better, Worse, Same };  // None: no previous value, or undefined

  explicit MetricsPanel(QWidget* parent = nullptr);

  // nullopt: no ground truth for this frame / no annotated frame.
  void setFrameEvaluation(std::optional<orchard::TrunkEvaluation> evaluation);
  void setDatasetEvaluation(std::optional<orchard::TrunkEvaluation> evaluation, int annotatedFrames,
                            int frames);
  // The current frame's errors: `evaluation` must come from evaluateTrunks on
  // these detections and this truth (its indices point into them).
  void setFrameErrors(const orchard::TrunkEvaluation& evaluation,
                      const std::vector<orchard::DetectedTrunk>& detections,
                      const orchard::FrameTruth& truth);
  void clearFrameErrors();

  // The shown values become the baseline the next ones are compared with.
  void parametersChanged();
  // Another frame is shown: its previous values belong to the old frame.
  void resetFrameBaseline();

  // For tests (and tooltips): band rows as in the evaluation, Total last.
  int bandCount(Section section) const;
  QString bandName(Section section, int band) const;
  QString cellText(Section section, int band, Column column) const;
  Trend trend(Section section, int band, Column column) const;
  QString summaryText(Section section) const;
  int errorCount() const;
  QString errorText(int row) const;
  QListWidget* errorList() const { return errors_; }
  QTableWidget* table(Section section) const { return parts_[index(section)].table; }

 signals:
  // Ground-frame metres; `index` into the truth's trunks (missed) or the
  // detections (false positive) given to setFrameErrors.
  void jumpTo(double x, double y, bool missed, int index);

 private:
  struct Part {
    QLabel* title = nullptr;
    QTableWidget* table = nullptr;
    std::optional<orchard::TrunkEvaluation> current, previous;
    QString summary;
  };
  static int index(Section s) { return static_cast<int>(s); }
  void render(Part& part);
  void onErrorClicked(QListWidgetItem* item);

  std::array<Part, 2> parts_;
  QListWidget* errors_ = nullptr;
  QLabel* errorsTitle_ = nullptr;
};

}  // namespace orchard::gui
