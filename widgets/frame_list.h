#pragma once
// The frames of a session: point-cloud files given on the command line, dropped,
// opened or found in a folder. Next/previous with keys; choosing a frame emits
// its path (the main window loads it and re-runs the pipeline).
#include <QListWidget>
#include <QStringList>

namespace orchard::gui {

class FrameList : public QListWidget {
  Q_OBJECT

 public:
  explicit FrameList(QWidget* parent = nullptr);
  // Files are added as they are; folders add their point clouds, sorted.
  void addPaths(const QStringList& paths);
  void next();
  void previous();
  QString currentPath() const;
  static QStringList cloudFilesIn(const QString& folder);

 signals:
  void frameChosen(const QString& path);
};

}  // namespace orchard::gui
