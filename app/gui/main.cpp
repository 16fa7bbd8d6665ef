// orchardlab: the workbench GUI. `orchardlab [FILE|FOLDER...]` opens frames;
// with none it opens the built-in synthetic orchard. `--screenshot OUT.png`
// renders the window after the pipeline ran, saves it and exits; `--demo`
// starts in demo mode (F11 or Esc leaves it).
#include <QApplication>
#include <QCommandLineParser>

#include "framework/memory_policy.h"
#include "window/main_window.h"
#include "window/threads_menu.h"

int main(int argc, char** argv) {
  orchard::keepFreedMemoryForReuse();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("OrchardLab");
  QApplication::setApplicationName("OrchardLab");
  orchard::gui::applySavedWorkerThreads();  // Parameters > Threads, before the first run
  QCommandLineParser cli;
  cli.setApplicationDescription("OrchardLab workbench: tune perception pipelines live.");
  cli.addHelpOption();
  QCommandLineOption screenshot("screenshot", "Save the window as PNG after the first run, then exit.", "OUT.png");
  cli.addOption(screenshot);
  QCommandLineOption demo("demo", "Start in demo mode: full screen, views only, frames advance by themselves.");
  cli.addOption(demo);
  cli.addPositionalArgument("files", "Point clouds or folders of them.", "[FILE...]");
  cli.process(app);
  orchard::gui::MainWindow::Options options;
  options.files = cli.positionalArguments();
  options.screenshot = cli.value(screenshot);
  options.demo = cli.isSet(demo);
  orchard::gui::MainWindow window(options);
  window.resize(1600, 1000);
  window.show();
  return QApplication::exec();
}
