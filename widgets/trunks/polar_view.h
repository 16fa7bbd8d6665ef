#pragma once
// The trunk pipeline's 2D intermediate results: any polar image I_1..I_N or
// the density map M_D, with the paper's Fig. 5 colour code drawn as vector
// items in layers that can be toggled: coin starts green, drops white,
// entrances purple, exploration cyan, ejected orange, stuck (finals) red; on
// I_N and M_D the K_O x K_O candidate squares (from I_1 yellow, accepted
// green, rejected red); the 5 m and 10 m range lines; ground-truth trunks.
//
// Scene units are pixels of the shown image (pixel (row, col) covers
// [col, col+1) x [row, row+1)), so items line up with the image at any zoom.
#include <QColor>
#include <QGraphicsView>
#include <QVector>
#include <array>
#include <optional>

#include "annotation/frame_truth.h"
#include "common/view_legend.h"
#include "trunks/pipeline_runner.h"

class QGraphicsPixmapItem;

namespace orchard::gui {

class AnnotationTool;

class PolarView : public QGraphicsView {
  Q_OBJECT

 public:
  enum Layer {
    CoinStart,
    CoinDrop,
    CoinEntrance,
    CoinExplore,
    CoinEjected,
    CoinStuck,
    CoarseCandidates,  // I_1's finals mapped onto I_N (yellow)
    Candidates,        // K_O squares: accepted green, rejected red
    RangeLines,        // 5 m and 10 m
    GroundTruth,
    LayerCount
  };

  explicit PolarView(QWidget* parent = nullptr);
  // Disconnects the scene first: it is a child, deleted by ~QObject after
  // PolarView's members are gone, and removing a selected item emits
  // selectionChanged into onSelectionChanged (UBSan: a call on an object that
  // is no longer a PolarView).
  ~PolarView() override;
  static inline const QColor kTruthColour{0, 120, 255};  // ground-truth rings (hidden trunks darker)
  static inline const QColor kRangeLineColour{255, 60, 60};
  // What the overlay says: the image shown, the colours of the layers that
  // are on, the scale at the current zoom (empty before a snapshot).
  ViewLegend legend() const;

  // Keeps the shown level and zoom where possible. A snapshot whose stages
  // 1-5 are the shown one's (a stage 6 parameter changed: T_O, K_O, ...)
  // redraws the candidate squares only; the image, the coins, the range
  // lines and the truth stay.
  void setSnapshot(TrunkSnapshotPtr snapshot);
  // What the snapshots cost the scene: whole rebuilds, and redraws of the
  // candidate layer alone.
  int rebuilds() const { return rebuilds_; }
  int candidateRedraws() const { return candidateRedraws_; }
  TrunkSnapshotPtr snapshot() const { return snapshot_; }
  void setGroundTruth(const orchard::FrameTruth& truth);
  void clearGroundTruth();

  void showLevel(int level);  // 0-based: 0 is I_1
  void showDensity();         // M_D, at I_N's geometry
  int level() const { return level_; }
  bool showingDensity() const { return density_; }
  int levelCount() const;

  void setLayerVisible(Layer layer, bool visible);
  bool layerVisible(Layer layer) const { return layers_[static_cast<std::size_t>(layer)]; }

  // Coins of the shown level are drawn in the order the core ran them; only
  // the first n are shown (n < 0: all), to step through or animate them.
  void setVisibleCoinCount(int n);
  int visibleCoinCount() const;
  int coinCount() const;  // coins the core produced for the shown level (CoinPlayer plays them)

  int coinPathCount() const;  // coin path items currently drawn
  QString coinToolTip(int coin) const;
  int detectionCount() const { return static_cast<int>(detections_.size()); }
  QPointF detectionCentre(int index) const;  // scene coordinates

  // Linked selection: selects and shows a detection without emitting
  // detectionSelected (so two linked views cannot ping-pong); -1 clears.
  void highlightDetection(int index);
  int highlightedDetection() const { return highlighted_; }

  void zoomBy(double factor);
  void fitImage();

  // Annotation: press-and-drag on a ground-truth trunk moves it, double-click
  // adds one (or accepts the detection under the cursor). Without: view only.
  void setAnnotationTool(AnnotationTool* tool);
  void setSelectedTruth(int index);  // drawn highlighted
  // Shown image pixels <-> ground frame (x forward, y left, m).
  QPointF groundAt(QPointF scenePos) const;
  QPointF sceneAt(double x, double y) const;
  // Centres the view on a ground position (jump to a miss or false positive).
  void centreOnGround(double x, double y);

 signals:
  void detectionSelected(int index);  // the user picked a candidate square; -1: cleared
  void visibleCoinCountChanged(int n);
  // Keys for the coin player while the view has the focus.
  void pauseKey();  // Space
  void stopKey();   // Esc

 protected:
  void wheelEvent(QWheelEvent* event) override;
  // The title, the legend of the visible layers and the scale (polar_view_legend.cpp).
  void drawForeground(QPainter* painter, const QRectF& rect) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void rebuild(bool refit);
  void redrawCandidates();
  void addImage();
  void addCoins();
  void addCandidates(bool coarse = true);  // coarse: also I_1's finals
  void addRangeLines();
  void addTruth();
  void refreshTruth();
  void applyLayerVisibility();
  void onSelectionChanged();
  const orchard::trunks::PolarGeometry* geometry() const;
  double toleranceAt(QPoint viewPos) const;  // metres a few screen pixels span there

  QGraphicsScene* scene_;
  TrunkSnapshotPtr snapshot_;
  std::optional<orchard::FrameTruth> truth_;
  int level_ = 0;
  bool density_ = false;
  std::array<bool, LayerCount> layers_;
  std::array<QVector<QGraphicsItem*>, LayerCount> layerItems_;  // non-coin layers
  QVector<QGraphicsItem*> coins_;
  QVector<QGraphicsItem*> detections_;
  int visibleCoins_ = -1;
  int highlighted_ = -1;
  int selectedTruth_ = -1;
  bool quiet_ = false;  // true while the view itself changes the selection
  int rebuilds_ = 0, candidateRedraws_ = 0;
};

}  // namespace orchard::gui
