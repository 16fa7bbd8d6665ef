#pragma once
// Parameters > Threads: how many worker threads the stages split their
// passes over (framework/worker_threads.h). No result depends on it; fewer
// leave cores to other programs. The choice persists (QSettings
// "stages/threads"; 0 = one per core, the default) and applies at once: a
// run that starts after the click uses it.
class QMenu;

namespace orchard::gui {

// The saved choice, applied (at start, before the first run).
void applySavedWorkerThreads();

// The submenu of `parent`: "One per core (N)", then 1, 2, ... threads, the
// current setting checked.
QMenu* addThreadsMenu(QMenu* parent);

}  // namespace orchard::gui
