#include "frame_list.h"

#include <QDir>
#include <QFileInfo>

#include "io/cloud_io.h"

namespace orchard::gui {

FrameList::FrameList(QWidget* parent) : QListWidget(parent) {
  connect(this, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row >= 0) emit frameChosen(item(row)->data(Qt::UserRole).toString());
  });
}

QStringList FrameList::cloudFilesIn(const QString& folder) {
  QStringList patterns;
  for (const auto& ext : orchard::supportedCloudExtensions()) patterns << "*" + QString::fromStdString(ext);
  QStringList out;
  for (const QFileInfo& f : QDir(folder).entryInfoList(patterns, QDir::Files, QDir::Name))
    out << f.absoluteFilePath();
  return out;
}

void FrameList::addPaths(const QStringList& paths) {
  const bool wasEmpty = count() == 0;
  for (const QString& p : paths) {
    const QStringList files = QFileInfo(p).isDir() ? cloudFilesIn(p) : QStringList{p};
    for (const QString& f : files) {
      auto* it = new QListWidgetItem(QFileInfo(f).fileName(), this);
      it->setData(Qt::UserRole, QFileInfo(f).absoluteFilePath());
      it->setToolTip(f);
    }
  }
  if (wasEmpty && count() > 0) setCurrentRow(0);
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
