#include "common/frame_list.h"

#include "registry/pipelines.h"

#include <QDir>
#include <QFileInfo>

#include "annotation/dataset.h"
#include "framework/errors.h"

namespace orchard::gui {

FrameList::FrameList(QWidget* parent) : QListWidget(parent) {
  connect(this, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row >= 0) emit frameChosen(item(row)->data(Qt::UserRole).toString());
  });
}

QStringList FrameList::framesIn(const QString& datasetOrFolder, const QString& pipeline) {
  QStringList out;
  for (const auto& f : orchard::openDataset(datasetOrFolder.toStdString(), pipeline.toStdString()).frames)
    out << QString::fromStdString(f.frame);
  return out;
}

namespace {

// One frame, one entry: the same file reached by another spelling (a
// relative path, "..", a symbolic link) is the same frame.
QString canonical(const QString& path) {
  const QFileInfo info(path);
  const QString c = info.canonicalFilePath();
  return c.isEmpty() ? info.absoluteFilePath() : c;
}

}  // namespace

constexpr int kCanonicalRole = Qt::UserRole + 1;

int FrameList::rowOf(const QString& path) const { return rowOfCanonical(canonical(path)); }

int FrameList::rowOfCanonical(const QString& c) const {
  if (!known_.contains(c)) return -1;  // a folder of 10^4 frames: no scan per file
  for (int i = 0; i < count(); ++i)
    if (item(i)->data(kCanonicalRole).toString() == c) return i;
  return -1;
}

void FrameList::addPaths(const QStringList& paths) {
  const bool wasEmpty = count() == 0;
  QStringList already;
  int lastAlready = -1, added = 0;
  for (const QString& p : paths) {
    // A folder or a dataset file means the same as on the command line.
    QStringList files{p};
    if (QFileInfo(p).isDir() || p.endsWith(".json", Qt::CaseInsensitive)) {
      try {
        files = framesIn(p, pipeline_.isEmpty() ? QString::fromStdString(orchard::pipelines().front()->id()) : pipeline_);
      } catch (const orchard::Error& e) {
        emit error(QString::fromStdString(e.what()));
        continue;
      }
    }
    for (const QString& f : files) {
      const QString c = canonical(f);
      if (const int row = rowOfCanonical(c); row >= 0) {
        already << QFileInfo(f).fileName();
        lastAlready = row;
        continue;
      }
      auto* it = new QListWidgetItem(QFileInfo(f).fileName(), this);
      it->setData(Qt::UserRole, QFileInfo(f).absoluteFilePath());
      it->setData(kCanonicalRole, c);
      known_.insert(c);
      it->setToolTip(f);
      ++added;
    }
  }
  if (!already.isEmpty()) {
    emit notice(tr("Already in the frame list, not added again: %1").arg(already.join(", ")));
    // Opening a file that is there already goes to it.
    if (paths.size() == 1 && already.size() == 1) setCurrentRow(lastAlready);
  }
  if (added == 0) return;  // the list is as it was
  if (wasEmpty && count() > 0) setCurrentRow(0);
  emit framesChanged(this->paths());
}

QStringList FrameList::paths() const {
  QStringList out;
  for (int i = 0; i < count(); ++i) out << item(i)->data(Qt::UserRole).toString();
  return out;
}

void FrameList::clearFrames() {
  blockSignals(true);  // no frameChosen for the rows going away
  clear();
  known_.clear();
  blockSignals(false);
  emit framesChanged({});
}

void FrameList::next() {
  if (currentRow() + 1 < count()) setCurrentRow(currentRow() + 1);
}

void FrameList::previous() {
  if (currentRow() > 0) setCurrentRow(currentRow() - 1);
}

QString FrameList::currentPath() const {
  return currentItem() ? currentItem()->data(Qt::UserRole).toString() : QString();
}

}  // namespace orchard::gui
