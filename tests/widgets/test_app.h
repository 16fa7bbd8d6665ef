#pragma once
// One QApplication for all widget tests in a binary (offscreen unless the
// environment says otherwise), created on first use.
#include <QApplication>

namespace orchard::gui::testing {

inline void ensureApp() {
  if (QApplication::instance()) return;
  if (!qEnvironmentVariableIsSet("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "orchard_widgets_tests";
  static char* argv[] = {name, nullptr};
  new QApplication(argc, argv);
}

}  // namespace orchard::gui::testing
