// The convex workbench's categorising by a person (the paper's protocol:
// pick a fruit, say C1/C2/C3; each one undoable edit), its menus, its demo
// tour and its view state.
#include <QAction>
#include <QCheckBox>
#include <QMenu>
#include <QSpinBox>
#include <QStyle>
#include <QTabWidget>
#include <QTimer>
#include <QToolButton>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "common/annotation_document.h"
#include "common/cloud_view.h"
#include "common/workbench_actions.h"
#include "convex/convex_image_view.h"
#include "convex/convex_workbench.h"

namespace orchard::gui {

namespace cx = orchard::convex;

namespace {

// The pixel bounds of a mask (inclusive), nullopt when it is empty.
std::optional<orchard::ImageBox> boundsOf(const cv::Mat& mask) {
  const cv::Rect r = cv::boundingRect(mask);
  if (r.area() == 0) return std::nullopt;
  return orchard::ImageBox{double(r.x), double(r.y), double(r.x + r.width - 1), double(r.y + r.height - 1)};
}

bool sameBox(const orchard::ImageBox& a, const orchard::ImageBox& b) {
  return a.u0 == b.u0 && a.v0 == b.v0 && a.u1 == b.u1 && a.v1 == b.v1;
}

}  // namespace

bool ConvexWorkbench::selectAt(QPointF pixel) {
  selection_.reset();
  // Only on the open frame's own run: until a newly opened frame has run,
  // the picture is the previous frame's, and its boxes belong there.
  if (snapshot_ && snapshot_->input == input_ && pixel.x() >= 0 && pixel.y() >= 0) {
    const int u = static_cast<int>(std::floor(pixel.x())), v = static_cast<int>(std::floor(pixel.y()));
    if (u < snapshot_->ranged.width() && v < snapshot_->ranged.height()) {
      // The exact label's box is the fruit's own outline; a segment's box is
      // the best guess on frames without labels (the person judges it).
      const cx::ObjectLabels& labels = snapshot_->input->labels;
      if (!labels.empty()) {
        const int id = labels.ids.at<int>(v, u);
        const auto o = labels.objects.find(id);
        if (o != labels.objects.end() && o->second.fruit) selection_ = boundsOf(labels.ids == id);
      }
      const int s = snapshot_->segmentAt(u, v);
      if (!selection_ && s >= 0) selection_ = boundsOf(snapshot_->segmentLabels == s);
    }
  }
  image_->setSelection(selection_);
  return selection_.has_value();
}

bool ConvexWorkbench::setCategory(int category) {
  if (!selection_ || category < 1 || category > 3) return false;
  orchard::FrameTruth t = doc_->truth();
  auto it = std::find_if(t.convexFruit.begin(), t.convexFruit.end(),
                         [&](const orchard::FruitMark& m) { return sameBox(m.box, *selection_); });
  if (it == t.convexFruit.end()) {
    orchard::FruitMark m;
    m.box = *selection_;
    m.kind = "fruit";
    // The label's kind when the box is an exact fruit's (its centre pixel is that fruit).
    const int cu = static_cast<int>(0.5 * (m.box.u0 + m.box.u1)), cv = static_cast<int>(0.5 * (m.box.v0 + m.box.v1));
    const cx::ObjectLabels* labels = snapshot_ ? &snapshot_->input->labels : nullptr;
    if (labels && !labels->empty()) {
      const auto o = labels->objects.find(labels->ids.at<int>(cv, cu));
      if (o != labels->objects.end() && o->second.fruit) m.kind = o->second.kind;
    }
    t.convexFruit.push_back(m);
    it = t.convexFruit.end() - 1;
  }
  if (it->category == category) return false;
  it->category = category;
  return doc_->replaceTruth(t, tr("Fruit at (%1, %2) is C%3").arg(it->box.u0).arg(it->box.v0).arg(category));
}

bool ConvexWorkbench::removeSelectedMark() {
  if (!selection_) return false;
  orchard::FrameTruth t = doc_->truth();
  const auto n = t.convexFruit.size();
  t.convexFruit.erase(std::remove_if(t.convexFruit.begin(), t.convexFruit.end(),
                                     [&](const orchard::FruitMark& m) { return sameBox(m.box, *selection_); }),
                      t.convexFruit.end());
  if (t.convexFruit.size() == n) return false;
  return doc_->replaceTruth(t,
                            tr("Remove the category of the fruit at (%1, %2)").arg(selection_->u0).arg(selection_->v0));
}

void ConvexWorkbench::setDemoMode(bool on) {
  if (!on) {
    stopGrowing();
    for (int l = 0; l < ConvexImageView::LayerCount; ++l)
      image_->setLayerVisible(static_cast<ConvexImageView::Layer>(l), true);
    setStep(-1);
  }
}

// Each demo frame replays the growing in kGrowingSeconds (the audience sees
// segments spread over each fruit), then holds the finished segments for
// the rest of the frame's time.
void ConvexWorkbench::demoTick() { playGrowing(); }

void ConvexWorkbench::playGrowing() {
  if (traceLength() == 0) return;
  setStep(0);
  growTimer_->start();
  playGrowing_->setIcon(playGrowing_->style()->standardIcon(QStyle::SP_MediaStop));
}

int ConvexWorkbench::step() const { return stepSpin_->value(); }
bool ConvexWorkbench::growingPlays() const { return growTimer_->isActive(); }

void ConvexWorkbench::stopGrowing() {
  growTimer_->stop();
  playGrowing_->setIcon(playGrowing_->style()->standardIcon(QStyle::SP_MediaPlay));
}

// Events per frame so that the whole trace takes kGrowingSeconds, whatever
// its length (a few thousand events on a 320 x 240 image).
void ConvexWorkbench::advanceGrowing() {
  const int n = traceLength();
  const int frames = kGrowingSeconds * 1000 / kGrowingFrameMs;
  const int next = stepSpin_->value() + std::max(1, (n + frames - 1) / frames);
  if (n == 0 || next >= n) {
    stopGrowing();
    setStep(-1);
    return;
  }
  setStep(next);
}

void ConvexWorkbench::populateAnnotateMenu(QMenu* menu) {
  for (int c = 1; c <= 3; ++c) {
    static const char* names[] = {"", "C&1: one segment covers the fruit", "C&2: the fruit is over-segmented",
                                  "C&3: a segment spills over a neighbour"};
    menu->addAction(tr(names[c]), QKeySequence(Qt::Key_0 + c), this, [this, c] { setCategory(c); });
  }
  menu->addAction(tr("&Remove the selected fruit's category"), QKeySequence(Qt::Key_Delete), this,
                  [this] { removeSelectedMark(); });
  addSaveAndHelp(menu, tr("Image: click a fruit (its label's box, else the segment's), then 1/2/3; each is one undo "
                          "step"));
}

void ConvexWorkbench::populateViewMenu(QMenu* view) {
  QMenu* layers = view->addMenu(tr("Image &layers"));
  const QStringList names = {tr("Mesh edges"), tr("Rejected triangles (grazing red, over holes blue)"), tr("Segments"),
                             tr("Fruit outlines from the labels (yellow)"), tr("Categorised fruit (boxes)")};
  for (int l = 0; l < ConvexImageView::LayerCount; ++l) {
    QAction* a = layers->addAction(names.value(l));
    a->setCheckable(true);
    a->setChecked(image_->layerVisible(static_cast<ConvexImageView::Layer>(l)));
    connect(a, &QAction::toggled, this,
            [this, l](bool on) { image_->setLayerVisible(static_cast<ConvexImageView::Layer>(l), on); });
  }
  QAction* colour = view->addAction(tr("Show the &colour image (RGB-D frames)"));
  colour->setCheckable(true);
  colour->setChecked(colour_->isChecked());
  connect(colour, &QAction::toggled, colour_, &QCheckBox::setChecked);
  view->addAction(tr("Growing: &previous step"), QKeySequence(Qt::Key_BracketLeft), this,
                  [this] { setStep(image_->step() < 0 ? traceLength() - 1 : image_->step() - 1); });
  view->addAction(tr("Growing: &next step"), QKeySequence(Qt::Key_BracketRight), this,
                  [this] { setStep(image_->step() < 0 ? 0 : image_->step() + 1); });
  view->addAction(tr("Growing: &finished"), this, [this] { setStep(-1); });
  addCloudViewActions(view, cloud_, this);
  view->addSeparator();
  const auto error = [this](const QString& m) { emit failed(m); };
  addSaveImageAction(
      view, tr("Save the &image view as PNG..."), this, [this] { return image_->grab().toImage(); }, error);
}

nlohmann::json ConvexWorkbench::viewState() const {
  nlohmann::json layers = nlohmann::json::array();
  for (int l = 0; l < ConvexImageView::LayerCount; ++l)
    layers.push_back(image_->layerVisible(static_cast<ConvexImageView::Layer>(l)));
  return {{"layers", layers},
          {"colour", colour_->isChecked()},
          {"lower_tab", lower_->currentIndex()},
          {"details_tab", details_->currentIndex()}};
}

void ConvexWorkbench::restoreViewState(const nlohmann::json& s) {
  if (!s.is_object()) return;  // unknown or missing keys keep the current state
  if (s.contains("layers") && s["layers"].is_array())
    for (int l = 0; l < ConvexImageView::LayerCount && l < static_cast<int>(s["layers"].size()); ++l)
      if (s["layers"][l].is_boolean())
        image_->setLayerVisible(static_cast<ConvexImageView::Layer>(l), s["layers"][l].get<bool>());
  if (s.contains("colour") && s["colour"].is_boolean()) colour_->setChecked(s["colour"].get<bool>());
  if (s.contains("lower_tab") && s["lower_tab"].is_number_integer()) lower_->setCurrentIndex(s["lower_tab"].get<int>());
  if (s.contains("details_tab") && s["details_tab"].is_number_integer())
    details_->setCurrentIndex(s["details_tab"].get<int>());
}

}  // namespace orchard::gui
