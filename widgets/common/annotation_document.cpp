#include "common/annotation_document.h"

#include <QFile>
#include <QFileInfo>
#include <QUndoCommand>
#include <QUndoStack>
#include <cmath>

#include "framework/errors.h"

namespace orchard::gui {

namespace {
// A mark and a detection are at the same place within the millimetre a
// sidecar keeps (orchard::sidecarForm): a mark stored rounded must still
// be found at the exact detection it was made on (3D: sqrt(3) x 0.5 mm).
constexpr double kSamePlace = 0.001;

// One edit of one frame's truth, with the exact state before and after, so
// undo/redo restore it bit for bit whichever frame is open.
class TruthEdit : public QUndoCommand {
 public:
  TruthEdit(AnnotationDocument* doc, QString sidecar, orchard::FrameTruth before, orchard::FrameTruth after,
            const QString& text, int mergeId, int mergeKey)
      : QUndoCommand(text),
        doc_(doc),
        sidecar_(std::move(sidecar)),
        before_(std::move(before)),
        after_(std::move(after)),
        mergeId_(mergeId),
        mergeKey_(mergeKey) {}
  void redo() override { doc_->apply(sidecar_, after_); }
  void undo() override { doc_->apply(sidecar_, before_); }
  int id() const override { return mergeId_; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* o = static_cast<const TruthEdit*>(other);  // same id() => same class
    if (o->sidecar_ != sidecar_ || o->mergeKey_ != mergeKey_) return false;
    after_ = o->after_;
    return true;
  }

 private:
  AnnotationDocument* doc_;
  QString sidecar_;
  orchard::FrameTruth before_, after_;
  int mergeId_, mergeKey_;
};

constexpr int kMoveMergeId = 0x7a11;      // drags of one trunk
constexpr int kDiameterMergeId = 0x7a12;  // repeated +/- on one trunk
constexpr int kAppleDiameterMergeId = 0x7a13;

double dist(double ax, double ay, double bx, double by) { return std::hypot(ax - bx, ay - by); }

}  // namespace

AnnotationDocument::AnnotationDocument(QUndoStack* stack, QObject* parent) : QObject(parent), stack_(stack) {}

AnnotationDocument::~AnnotationDocument() { commit(); }

QString AnnotationDocument::autosavePathFor(const QString& sidecarPath) { return sidecarPath + ".autosave"; }

QString AnnotationDocument::autosavePath() const { return sidecar_.isEmpty() ? QString() : autosavePathFor(sidecar_); }

bool AnnotationDocument::open(const QString& framePath, const QString& sidecarPath,
                              const std::optional<orchard::FrameTruth>& fallback) {
  commit();
  sidecar_ = sidecarPath;
  problem_.clear();
  dirty_ = false;
  truth_ = orchard::sidecarForm(fallback.value_or(orchard::FrameTruth{}));
  hasTruth_ = fallback.has_value();
  if (!framePath.isEmpty()) truth_.frame = QFileInfo(framePath).fileName().toStdString();
  if (!sidecar_.isEmpty() && QFileInfo::exists(sidecar_)) {
    try {
      truth_ = orchard::loadFrameTruth(sidecar_.toStdString());
      hasTruth_ = true;
    } catch (const orchard::Error& e) {
      // Read-only from here on; the file is left exactly as it is.
      problem_ = tr("Annotations are read-only: %1").arg(QString::fromStdString(e.what()));
      truth_ = orchard::FrameTruth{};
      hasTruth_ = false;
    }
  }
  emit changed();
  if (readOnly()) {
    emit error(problem_);
    return false;
  }
  const QString autosaved = autosavePath();
  if (!autosaved.isEmpty() && QFileInfo::exists(autosaved)) {
    try {
      const orchard::FrameTruth restored = orchard::loadFrameTruth(autosaved.toStdString());
      if (!(restored == truth_)) {
        edit(restored, tr("Recover unsaved annotations"));
        emit recovered(tr("Restored annotations that were not saved (from %1); Undo returns to the saved ones.")
                           .arg(QFileInfo(autosaved).fileName()));
      } else {
        orchard::removeFrameTruth(autosaved.toStdString());
      }
    } catch (const orchard::Error& e) {
      emit error(tr("An autosave was found but cannot be read, so it was left alone: %1")
                     .arg(QString::fromStdString(e.what())));
    }
  }
  return true;
}

bool AnnotationDocument::commit() {
  if (!dirty_ || sidecar_.isEmpty() || readOnly()) return true;
  try {
    orchard::saveFrameTruth(truth_, sidecar_.toStdString());
  } catch (const orchard::Error& e) {
    emit error(tr("Annotations not saved (the autosave keeps them): %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  // With the autosave go the files written beside it (a stereo frame's
  // masks); the sidecar has its own.
  if (!autosavePath().isEmpty()) orchard::removeFrameTruth(autosavePath().toStdString());
  dirty_ = false;
  return true;
}

void AnnotationDocument::apply(const QString& sidecar, const orchard::FrameTruth& truth) {
  if (sidecar != sidecar_) {
    // Undo/redo of an edit made on a frame that is no longer open: that
    // frame's own file takes the change.
    try {
      orchard::saveFrameTruth(truth, sidecar.toStdString());
    } catch (const orchard::Error& e) {
      emit error(QString::fromStdString(e.what()));
    }
    return;
  }
  truth_ = truth;
  dirty_ = true;
  hasTruth_ = true;
  autosave();
  emit changed();
}

std::optional<orchard::FrameTruth> AnnotationDocument::groundTruth() const {
  if (!hasTruth_) return std::nullopt;
  return truth_;
}

void AnnotationDocument::autosave() {
  if (sidecar_.isEmpty()) return;
  try {
    orchard::saveFrameTruth(truth_, autosavePath().toStdString());
  } catch (const orchard::Error& e) {
    emit error(tr("Autosave failed: %1").arg(QString::fromStdString(e.what())));
  }
}

bool AnnotationDocument::edit(const orchard::FrameTruth& after, const QString& text, int mergeId, int mergeKey) {
  if (readOnly()) {
    emit error(problem_);
    return false;
  }
  // Every edit lands as its sidecar will keep it (1 mm, 0.1 mm, 0.1 px), so
  // the open document always equals what loads back from its file.
  stack_->push(new TruthEdit(this, sidecar_, truth_, orchard::sidecarForm(after), text, mergeId, mergeKey));
  return true;
}

bool AnnotationDocument::addTrunk(double x, double y, double diameter) {
  orchard::FrameTruth t = truth_;
  t.trunks.push_back({x, y, std::max(0.0, diameter), true});
  return edit(t, tr("Add trunk at (%1, %2)").arg(x, 0, 'f', 2).arg(y, 0, 'f', 2));
}

bool AnnotationDocument::moveTrunk(int index, double x, double y) {
  if (index < 0 || index >= static_cast<int>(truth_.trunks.size())) return false;
  orchard::FrameTruth t = truth_;
  t.trunks[static_cast<std::size_t>(index)].x = x;
  t.trunks[static_cast<std::size_t>(index)].y = y;
  return edit(t, tr("Move trunk %1").arg(index + 1), kMoveMergeId, index);
}

bool AnnotationDocument::setTrunkDiameter(int index, double diameter) {
  if (index < 0 || index >= static_cast<int>(truth_.trunks.size()) || !(diameter >= 0)) return false;
  orchard::FrameTruth t = truth_;
  t.trunks[static_cast<std::size_t>(index)].diameter = diameter;
  return edit(t, tr("Trunk %1 diameter %2 m").arg(index + 1).arg(diameter, 0, 'f', 3), kDiameterMergeId, index);
}

bool AnnotationDocument::deleteTrunk(int index) {
  if (index < 0 || index >= static_cast<int>(truth_.trunks.size())) return false;
  orchard::FrameTruth t = truth_;
  t.trunks.erase(t.trunks.begin() + index);
  return edit(t, tr("Delete trunk %1").arg(index + 1));
}

bool AnnotationDocument::setTrunkVisible(int index, bool visible) {
  if (index < 0 || index >= static_cast<int>(truth_.trunks.size())) return false;
  orchard::FrameTruth t = truth_;
  t.trunks[static_cast<std::size_t>(index)].visible = visible;
  return edit(t, visible ? tr("Trunk %1 visible").arg(index + 1) : tr("Trunk %1 not visible").arg(index + 1));
}

bool AnnotationDocument::acceptDetection(double x, double y, double diameter) {
  orchard::FrameTruth t = truth_;
  const int mark = rejectedAt(x, y, kSamePlace);
  if (mark >= 0) t.rejected.erase(t.rejected.begin() + mark);
  t.trunks.push_back({x, y, std::max(0.0, diameter), true});
  return edit(t, tr("Accept detection at (%1, %2)").arg(x, 0, 'f', 2).arg(y, 0, 'f', 2));
}

bool AnnotationDocument::markFalsePositive(double x, double y) {
  return markFalsePositive("trunk", Eigen::Vector3d(x, y, 0));
}

bool AnnotationDocument::markFalsePositive(const std::string& object, const Eigen::Vector3d& p) {
  for (const auto& r : truth_.rejected)
    if (r.object == object && (r.position - p).norm() < kSamePlace) return true;  // already marked
  orchard::FrameTruth t = truth_;
  t.rejected.push_back({object, p});
  return edit(t, tr("Mark %1 false positive at (%2, %3, %4)")
                     .arg(QString::fromStdString(object))
                     .arg(p.x(), 0, 'f', 3)
                     .arg(p.y(), 0, 'f', 3)
                     .arg(p.z(), 0, 'f', 3));
}

bool AnnotationDocument::addApple(const orchard::AppleTruth& apple) {
  orchard::FrameTruth t = truth_;
  t.apples.push_back(apple);
  return edit(t, tr("Add apple, diameter %1 mm").arg(apple.diameter * 1000, 0, 'f', 0));
}

bool AnnotationDocument::acceptApple(const orchard::AppleTruth& apple) {
  orchard::FrameTruth t = truth_;
  for (auto it = t.rejected.begin(); it != t.rejected.end(); ++it)
    if (it->object == "apple" && (it->position - apple.centre).norm() < kSamePlace) {
      t.rejected.erase(it);
      break;
    }
  t.apples.push_back(apple);
  return edit(t, tr("Accept apple detection, diameter %1 mm").arg(apple.diameter * 1000, 0, 'f', 0));
}

bool AnnotationDocument::setAppleDiameter(int index, double diameter) {
  if (index < 0 || index >= static_cast<int>(truth_.apples.size()) || !(diameter >= 0)) return false;
  orchard::FrameTruth t = truth_;
  t.apples[static_cast<std::size_t>(index)].diameter = diameter;
  return edit(t, tr("Apple %1 diameter %2 mm").arg(index + 1).arg(diameter * 1000, 0, 'f', 0), kAppleDiameterMergeId,
              index);
}

bool AnnotationDocument::deleteApple(int index) {
  if (index < 0 || index >= static_cast<int>(truth_.apples.size())) return false;
  orchard::FrameTruth t = truth_;
  t.apples.erase(t.apples.begin() + index);
  return edit(t, tr("Delete apple %1").arg(index + 1));
}

bool AnnotationDocument::setExhaustive(bool exhaustive) {
  if (truth_.exhaustive == exhaustive) return true;
  orchard::FrameTruth t = truth_;
  t.exhaustive = exhaustive;
  return edit(t, exhaustive ? tr("Ground truth labels every object") : tr("Ground truth labels only some objects"));
}

bool AnnotationDocument::replaceTruth(const orchard::FrameTruth& truth, const QString& what) {
  orchard::FrameTruth t = truth;
  t.frame = truth_.frame;
  return edit(t, what);
}

int AnnotationDocument::trunkAt(double x, double y, double radius) const {
  int best = -1;
  double bestD = radius;
  for (std::size_t i = 0; i < truth_.trunks.size(); ++i) {
    const double d = dist(truth_.trunks[i].x, truth_.trunks[i].y, x, y);
    if (d <= bestD) bestD = d, best = static_cast<int>(i);
  }
  return best;
}

int AnnotationDocument::rejectedAt(double x, double y, double radius) const {
  int best = -1;
  double bestD = radius;
  for (std::size_t i = 0; i < truth_.rejected.size(); ++i) {
    const auto& p = truth_.rejected[i].position;
    const double d = dist(p.x(), p.y(), x, y);
    if (d <= bestD) bestD = d, best = static_cast<int>(i);
  }
  return best;
}

}  // namespace orchard::gui
