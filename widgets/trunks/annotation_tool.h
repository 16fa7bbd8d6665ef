#pragma once
// The trunk annotation gestures every trunk view shares (polar, top-down,
// 3D), in ground-frame metres: a view converts its own coordinates (polar
// pixels, top-down metres, a 3D pick) and calls these, so "press on a trunk
// and drag moves it", "double-click adds one", Delete, +/- and the
// accept/reject keys behave the same everywhere.
// All edits go through the AnnotationDocument (undoable, autosaved).
#include <QHash>
#include <QObject>
#include <QPointF>
#include <functional>
#include <vector>

#include "trunks/trunk_types.h"

namespace orchard::gui {

class AnnotationDocument;

// How a view maps its viewport pixels to the ground frame, and how many
// metres a few pixels span there (the grab tolerance).
struct GroundMapping {
  std::function<QPointF(QPoint)> ground;
  std::function<double(QPoint)> tolerance;
};

class AnnotationTool : public QObject {
  Q_OBJECT

 public:
  explicit AnnotationTool(AnnotationDocument* document, QObject* parent = nullptr);
  AnnotationDocument* document() const { return doc_; }

  // Gives a view the gestures below: its viewport's mouse events go through
  // the tool first (press on a trunk + drag moves it, double-click adds or
  // accepts); what the tool does not take (panning, selecting) reaches the view.
  void attach(QWidget* viewport, GroundMapping mapping);

  // The current run's detections (for accept / reject and double-click).
  void setDetections(const std::vector<orchard::trunks::TrunkDetection>& detections);
  const std::vector<orchard::trunks::TrunkDetection>& detections() const { return detections_; }

  // Press: on a ground-truth trunk (within `tolerance` m) selects it and
  // starts a drag -- true means the view must not pan. Elsewhere: false.
  bool press(double x, double y, double tolerance);
  void drag(double x, double y);  // moves the grabbed trunk (one undo step per drag)
  void release();
  bool dragging() const { return dragging_; }
  // Double-click: on a detection accepts it as ground truth, on a trunk
  // selects it, elsewhere adds a trunk of defaultDiameter().
  void doubleClick(double x, double y, double tolerance);
  void addAt(double x, double y);  // a trunk here (3D view: Shift+click)

  int selectedTruth() const { return selected_; }
  void selectTruth(int index);  // -1: none
  void deleteSelected();
  void growSelected(double delta);  // metres; the new size also becomes the default
  void toggleSelectedVisible();
  // Accept / reject a detection of the current run (index into detections()).
  bool acceptDetection(int index);
  bool rejectDetection(int index);

  double defaultDiameter() const { return defaultDiameter_; }
  void setDefaultDiameter(double metres);

 signals:
  void selectionChanged(int truthIndex);

 private:
  int detectionAt(double x, double y, double tolerance) const;
  bool eventFilter(QObject* watched, QEvent* event) override;
  QHash<QObject*, GroundMapping> views_;

  AnnotationDocument* doc_;
  std::vector<orchard::trunks::TrunkDetection> detections_;
  int selected_ = -1;
  bool dragging_ = false;
  double defaultDiameter_ = 0.2;
};

}  // namespace orchard::gui
