#pragma once
// Linked selection: a detection picked in any of the polar view, the
// detection table or the 3D view is highlighted in the other two. Each view's
// highlight method does not re-emit, so a selection never bounces back.
#include <QObject>

namespace orchard::gui {

class CloudView;
class DetectionTable;
class PolarView;

class SelectionLink : public QObject {
  Q_OBJECT

 public:
  SelectionLink(PolarView* polar, DetectionTable* table, CloudView* cloud, QObject* parent = nullptr);
  int selected() const { return selected_; }

 signals:
  void selectionChanged(int detection);  // -1: none

 private:
  void select(int detection, QObject* source);

  PolarView* polar_;
  DetectionTable* table_;
  CloudView* cloud_;
  int selected_ = -1;
};

}  // namespace orchard::gui
