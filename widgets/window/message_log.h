#pragma once
// The window's messages — load errors, pipeline switches, warnings — in one
// list that never takes the focus. Nothing a frame change can reach may open
// a dialog: demo mode's auto-advance and the opening of a folder of frames
// must never stop and wait for a click. A message that is already listed is
// not added again: its row counts the repeats and moves to the end, so a
// warning that comes back for every frame is one line.
#include <QListWidget>

namespace orchard::gui {

class MessageLog : public QListWidget {
  Q_OBJECT

 public:
  enum class Level { Info, Warning, Error };
  explicit MessageLog(QWidget* parent = nullptr);

  void post(Level level, const QString& text);
  // Warnings and errors (repeats included) posted since the user last looked.
  int unread() const { return unread_; }
  void markRead();
  // The text of row `row` without its repeat count.
  QString messageAt(int row) const;
  int repeatsAt(int row) const;

 signals:
  void posted(orchard::gui::MessageLog::Level level, const QString& text);
  void unreadChanged(int unread);

 private:
  int unread_ = 0;
};

}  // namespace orchard::gui
