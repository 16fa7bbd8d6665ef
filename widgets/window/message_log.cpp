#include "window/message_log.h"

#include <QApplication>
#include <QStyle>
#include <QTime>

namespace orchard::gui {

namespace {
constexpr int kText = Qt::UserRole;
constexpr int kRepeats = Qt::UserRole + 1;
constexpr int kLevel = Qt::UserRole + 2;

QString shown(const QString& text, int repeats) {
  const QString when = QTime::currentTime().toString("HH:mm:ss");
  return repeats > 1 ? QString("%1  %2  (×%3)").arg(when, text).arg(repeats) : QString("%1  %2").arg(when, text);
}
}  // namespace

MessageLog::MessageLog(QWidget* parent) : QListWidget(parent) {
  setWordWrap(true);
  setSelectionMode(QAbstractItemView::ExtendedSelection);
  setObjectName("messageLog");
}

void MessageLog::post(Level level, const QString& text) {
  if (text.isEmpty()) return;
  int repeats = 1;
  for (int r = 0; r < count(); ++r) {
    QListWidgetItem* old = item(r);
    if (old->data(kText).toString() == text && old->data(kLevel).toInt() == static_cast<int>(level)) {
      repeats = old->data(kRepeats).toInt() + 1;
      delete takeItem(r);
      break;
    }
  }
  auto* it = new QListWidgetItem(shown(text, repeats));
  it->setData(kText, text);
  it->setData(kRepeats, repeats);
  it->setData(kLevel, static_cast<int>(level));
  it->setToolTip(text);
  const QStyle::StandardPixmap icon = level == Level::Error     ? QStyle::SP_MessageBoxCritical
                                      : level == Level::Warning ? QStyle::SP_MessageBoxWarning
                                                                : QStyle::SP_MessageBoxInformation;
  it->setIcon(QApplication::style()->standardIcon(icon));
  addItem(it);
  scrollToItem(it);
  // Info lines (a pipeline switch) are listed but do not ask for attention.
  if (level != Level::Info) {
    ++unread_;
    emit unreadChanged(unread_);
  }
  emit posted(level, text);
}

void MessageLog::markRead() {
  if (unread_ == 0) return;
  unread_ = 0;
  emit unreadChanged(0);
}

QString MessageLog::messageAt(int row) const { return item(row) ? item(row)->data(kText).toString() : QString(); }

int MessageLog::repeatsAt(int row) const { return item(row) ? item(row)->data(kRepeats).toInt() : 0; }

}  // namespace orchard::gui
