#pragma once
// The frames of a session: files given on the command line, dropped, opened,
// or listed by a folder or dataset file. Next/previous with keys; choosing a frame emits
// its path (the main window loads it and re-runs the pipeline).
#include <QListWidget>
#include <QSet>
#include <QStringList>

namespace orchard::gui {

class FrameList : public QListWidget {
  Q_OBJECT

 public:
  explicit FrameList(QWidget* parent = nullptr);
  // Files are added as they are; folders add their point clouds, sorted. A
  // file already in the list (by canonical path) is not added again: a
  // notice names it, and opening just that file selects it.
  void addPaths(const QStringList& paths);
  int rowOf(const QString& path) const;  // -1: not in the list
  void next();
  void previous();
  QString currentPath() const;
  QStringList paths() const;  // every frame, in list order
  void clearFrames();
  // Adds a frame (if new) and opens it; a frame already open is read again
  // (its file was just rewritten, e.g. a re-observed view made again).
  void openPath(const QString& path);
  // The frames of a folder or dataset file (orchard::openDataset: the same
  // rule as the CLI). Throws orchard::Error.
  static QStringList framesIn(const QString& datasetOrFolder, const QString& pipeline);
  void setPipeline(const QString& pipeline) { pipeline_ = pipeline; }

  // Each frame's state, shown by its icon and text: which pipeline reads
  // it, and whether it has ground truth (a sidecar that loads), edits only
  // in an autosave, a sidecar that cannot be read (read-only), or failed to
  // load. Files are looked at when a frame is added or refreshed; a load
  // failure is told by the window.
  enum class State { NoTruth, Annotated, Autosaved, ReadOnly, Failed };
  State stateAt(int row) const;
  QString pipelineAt(int row) const;  // the pipeline id that reads it; empty: none
  // Re-reads the frame's files. shallow: only whether a sidecar exists (a
  // long list is added without parsing 10^4 sidecars; each is read when
  // its frame is visited).
  void refresh(int row, bool shallow = false);
  void refreshCurrent() { refresh(currentRow()); }
  void markFailed(const QString& path, const QString& message);
  // What a frame is called in the list: its file name, or for a recording's
  // message the bag, topic and stamp.
  static QString displayName(const QString& path);

 signals:
  void frameChosen(const QString& path);
  void framesChanged(const QStringList& paths);
  void error(const QString& message);
  void notice(const QString& message);  // for the status bar: nothing went wrong
  // A bag was opened: the window asks which of its messages are frames
  // (common/bag_dialog.h) and adds them.
  void bagOpened(const QString& bag);

 private:
  int rowOfCanonical(const QString& canonicalPath) const;
  void show(int row);

  QString pipeline_;  // set by the window; empty: the first registered pipeline
  QSet<QString> known_;  // the frames' canonical paths
  int previousRow_ = -1;
};

}  // namespace orchard::gui
