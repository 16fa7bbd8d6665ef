#include "window/threads_menu.h"

#include <QActionGroup>
#include <algorithm>
#include <QMenu>
#include <QSettings>
#include <vector>

#include "framework/worker_threads.h"

namespace orchard::gui {
namespace {

constexpr const char* kKey = "stages/threads";

// 1 .. the cores, every one up to 16, then doublings, the count itself, and
// a saved count that is none of these (saved on a larger machine).
std::vector<int> choices(int saved) {
  std::vector<int> out;
  const int cores = coreCount();
  for (int n = 1; n <= cores; n = n < 16 ? n + 1 : 2 * n) out.push_back(n);
  if (out.back() != cores) out.push_back(cores);
  if (saved > 0 && std::find(out.begin(), out.end(), saved) == out.end()) out.push_back(saved);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

void applySavedWorkerThreads() { setWorkerThreads(QSettings().value(kKey, 0).toInt()); }

QMenu* addThreadsMenu(QMenu* parent) {
  QMenu* menu = parent->addMenu(QObject::tr("&Threads"));
  menu->setToolTipsVisible(true);
  auto* group = new QActionGroup(menu);
  const int saved = QSettings().value(kKey, 0).toInt();
  const auto add = [&](const QString& label, int value) {
    QAction* a = menu->addAction(label);
    a->setCheckable(true);
    a->setData(value);
    a->setChecked(value == saved);
    a->setToolTip(QObject::tr("Worker threads of the heavy stages; the results are the same on any number."));
    group->addAction(a);
    QObject::connect(a, &QAction::triggered, menu, [value] {
      QSettings().setValue(kKey, value);
      setWorkerThreads(value);
    });
  };
  add(QObject::tr("One per core (%1)").arg(coreCount()), 0);
  menu->addSeparator();
  for (int n : choices(saved)) add(n == 1 ? QObject::tr("1 thread") : QObject::tr("%1 threads").arg(n), n);
  return menu;
}

}  // namespace orchard::gui
