#include "common/frame_list.h"

#include "registry/pipelines.h"

#include <QDir>
#include <QFileInfo>
#include <QStyle>
#include <filesystem>

#include "annotation/dataset.h"
#include "annotation/frame_truth.h"
#include "common/annotation_document.h"
#include "framework/errors.h"
#include "io/bag/bag_frames.h"

namespace orchard::gui {

FrameList::FrameList(QWidget* parent) : QListWidget(parent) {
  connect(this, &QListWidget::currentRowChanged, this, [this](int row) {
    // The frame left behind has just been committed: its state may be new.
    if (previousRow_ >= 0 && previousRow_ < count()) refresh(previousRow_);
    previousRow_ = row;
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

QString FrameList::displayName(const QString& path) {
  // "run.bag  /zed/points @ 1690000000.100": the bag, the topic, the stamp to the ms.
  if (const auto r = orchard::bag::parseBagFrameRef(path.toStdString())) {
    const QString stamp = QString::fromStdString(orchard::bag::stampText(r->first.stampNs)).left(14);
    return QString("%1  %2 @ %3").arg(QFileInfo(QString::fromStdString(r->bag)).fileName(),
                                      QString::fromStdString(r->first.topic), stamp);
  }
  return QFileInfo(path).fileName();
}

// Lists up to this many frames have every sidecar read when added (about a
// millisecond each); longer ones only when their frame is visited.
constexpr qsizetype kDeepRefreshFrames = 500;
constexpr int kCanonicalRole = Qt::UserRole + 1;
constexpr int kStateRole = Qt::UserRole + 2;
constexpr int kPipelineRole = Qt::UserRole + 3;
constexpr int kProblemRole = Qt::UserRole + 4;

FrameList::State FrameList::stateAt(int row) const {
  return item(row) ? static_cast<State>(item(row)->data(kStateRole).toInt()) : State::NoTruth;
}

QString FrameList::pipelineAt(int row) const { return item(row) ? item(row)->data(kPipelineRole).toString() : QString(); }

void FrameList::refresh(int row, bool shallow) {
  QListWidgetItem* it = item(row);
  if (!it) return;
  const std::string file = it->data(Qt::UserRole).toString().toStdString();
  QString pipeline;
  try {
    pipeline = QString::fromStdString(orchard::pipelineForFrames({file}).id());
  } catch (const orchard::Error&) {
  }
  State state = State::NoTruth;
  QString problem;
  const std::string sidecar = orchard::sidecarPathFor(file);
  std::error_code ec;
  if (std::filesystem::exists(AnnotationDocument::autosavePathFor(QString::fromStdString(sidecar)).toStdString(), ec)) {
    state = State::Autosaved;
  } else if (std::filesystem::exists(sidecar, ec)) {
    state = State::Annotated;
    if (!shallow) {
      try {
        orchard::loadFrameTruth(sidecar);
      } catch (const orchard::Error& e) {
        state = State::ReadOnly;
        problem = QString::fromStdString(e.what());
      }
    }
  }
  it->setData(kStateRole, static_cast<int>(state));
  it->setData(kPipelineRole, pipeline);
  it->setData(kProblemRole, problem);
  show(row);
}

void FrameList::markFailed(const QString& path, const QString& message) {
  const int row = rowOf(path);
  if (row < 0) return;
  item(row)->setData(kStateRole, static_cast<int>(State::Failed));
  item(row)->setData(kProblemRole, message);
  show(row);
}

void FrameList::show(int row) {
  QListWidgetItem* it = item(row);
  const State state = stateAt(row);
  static const char* words[] = {QT_TR_NOOP("no ground truth"), QT_TR_NOOP("annotated"),
                                QT_TR_NOOP("unsaved edits (autosave)"), QT_TR_NOOP("read-only: the sidecar cannot be read"),
                                QT_TR_NOOP("failed to load")};
  static const QStyle::StandardPixmap icons[] = {QStyle::SP_FileIcon, QStyle::SP_DialogApplyButton,
                                                 QStyle::SP_DialogSaveButton, QStyle::SP_MessageBoxWarning,
                                                 QStyle::SP_MessageBoxCritical};
  const int s = static_cast<int>(state);
  const QString pipeline = pipelineAt(row);
  const QString name = displayName(it->data(Qt::UserRole).toString());
  it->setText(state == State::NoTruth ? name : QString("%1  — %2").arg(name, tr(words[s])));
  it->setIcon(style()->standardIcon(icons[s]));
  QString tip = it->data(Qt::UserRole).toString() + "\n" + tr(words[s]);
  tip += "\n" + (pipeline.isEmpty() ? tr("no pipeline reads it") : tr("read by the %1 pipeline").arg(pipeline));
  if (const QString problem = it->data(kProblemRole).toString(); !problem.isEmpty()) tip += "\n" + problem;
  it->setToolTip(tip);
}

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
    // A recording: which of its messages are frames is the user's choice.
    if (orchard::bag::isBagPath(p.toStdString())) {
      emit bagOpened(p);
      continue;
    }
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
      auto* it = new QListWidgetItem(displayName(f), this);
      it->setData(Qt::UserRole, QFileInfo(f).absoluteFilePath());
      it->setData(kCanonicalRole, c);
      known_.insert(c);
      refresh(row(it), paths.size() * files.size() > kDeepRefreshFrames);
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

void FrameList::openPath(const QString& path) {
  const QString c = canonical(path);
  if (rowOfCanonical(c) < 0) addPaths({path});
  const int row = rowOfCanonical(c);
  if (row < 0) return;
  if (row == currentRow()) {
    refresh(row);
    emit frameChosen(item(row)->data(Qt::UserRole).toString());
  } else {
    setCurrentRow(row);
  }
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
  previousRow_ = -1;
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
