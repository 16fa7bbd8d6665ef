#pragma once
// The ground truth of the frame being annotated, and the only way to change
// it. Every edit is one undoable step on the workbench's QUndoStack (which
// also holds the parameter changes), is autosaved at once, and is committed to
// the frame's sidecar when the frame changes, the session is saved or the
// window closes.
//
// Never losing work:
//  - autosave: after each edit the truth is written (atomically) to
//    "<sidecar>.autosave"; a commit writes the sidecar (atomically) and removes
//    the autosave. An autosave found when a frame is opened is therefore left
//    over from a crash: it is restored as an undoable step and reported.
//  - a sidecar that does not load (corrupt, newer schema) makes the frame
//    read-only: edits are refused with the reason, and the file is never
//    written -- the user fixes or moves it, nothing is overwritten.
//  - undo of an edit made on another frame rewrites that frame's sidecar: an
//    edit is a (sidecar, before, after) triple, so history never applies to
//    the wrong frame.
#include <QObject>
#include <QString>
#include <optional>

#include "annotation/frame_truth.h"

class QUndoStack;

namespace orchard::gui {

class AnnotationDocument : public QObject {
  Q_OBJECT

 public:
  AnnotationDocument(QUndoStack* stack, QObject* parent = nullptr);
  ~AnnotationDocument() override;

  // Commits the current frame, then opens a frame's sidecar (empty path: a
  // frame without a file, e.g. the built-in demo -- edits stay in memory).
  // `fallback` is the truth to start from when no sidecar exists (synthetic
  // frames bring their own). Returns false when the sidecar could not be
  // read (the frame is then read-only; problem() says why).
  bool open(const QString& framePath, const QString& sidecarPath,
            const std::optional<orchard::FrameTruth>& fallback = {});
  // Writes pending edits to the sidecar and removes the autosave.
  // false (and error()) when the write fails; the autosave is kept then.
  bool commit();

  const orchard::FrameTruth& truth() const { return truth_; }
  // The truth to score the frame against: none when the frame has no
  // sidecar, no truth of its own (fallback) and no edits yet -- such a frame
  // is not annotated, as `orchardlab-cli eval` counts it.
  std::optional<orchard::FrameTruth> groundTruth() const;
  const QString& sidecarPath() const { return sidecar_; }
  QString autosavePath() const;
  static QString autosavePathFor(const QString& sidecarPath);
  bool readOnly() const { return !problem_.isEmpty(); }
  const QString& problem() const { return problem_; }
  bool dirty() const { return dirty_; }  // edits not yet committed
  QUndoStack* undoStack() const { return stack_; }

  // Edits. Each is one undoable step; false (and error()) when read-only or
  // the index is out of range.
  bool addTrunk(double x, double y, double diameter);
  // Consecutive moves of one trunk merge into one step (a drag is one undo).
  bool moveTrunk(int index, double x, double y);
  bool setTrunkDiameter(int index, double diameter);
  bool deleteTrunk(int index);
  // A trunk that exists but the sensor cannot see (neither a miss nor a
  // false positive when detected).
  bool setTrunkVisible(int index, bool visible);
  // A detection accepted as ground truth: a trunk there (and any rejection
  // mark at that place removed).
  bool acceptDetection(double x, double y, double diameter);
  // A detection marked as a false positive (kept in the sidecar's "rejected").
  bool markFalsePositive(double x, double y);  // a trunk detection
  bool markFalsePositive(const std::string& object, const Eigen::Vector3d& position);

  // Apples (camera frame). acceptApple also removes a rejection mark at the
  // apple's centre.
  bool addApple(const orchard::AppleTruth& apple);
  bool acceptApple(const orchard::AppleTruth& apple);
  bool setAppleDiameter(int index, double diameter);  // consecutive changes of one apple merge
  bool deleteApple(int index);
  // Whether the truth labels every object of the frame (FPR defined).
  bool setExhaustive(bool exhaustive);
  // The whole truth replaced (imports, "annotate from detections").
  bool replaceTruth(const orchard::FrameTruth& truth, const QString& what);

  // Trunk or rejection mark within `radius` of (x, y), nearest first; -1: none.
  int trunkAt(double x, double y, double radius) const;
  int rejectedAt(double x, double y, double radius) const;

  // Used by the undo commands: sets the truth of `sidecar` (the open frame's,
  // or another frame's file).
  void apply(const QString& sidecar, const orchard::FrameTruth& truth);

 signals:
  void changed();                       // truth() changed (edit, undo, redo, open)
  void recovered(const QString& what);  // an autosave from a crash was restored
  void error(const QString& message);

 private:
  bool edit(const orchard::FrameTruth& after, const QString& text, int mergeId = -1, int mergeKey = -1);
  void autosave();

  QUndoStack* stack_;
  QString sidecar_;
  QString problem_;
  orchard::FrameTruth truth_;
  bool dirty_ = false;
  bool hasTruth_ = false;  // a sidecar or fallback was there, or the user edited
};

}  // namespace orchard::gui
