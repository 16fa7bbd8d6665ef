// From a T_O change to the last view repainted, as the user sees it: the
// trunk workbench shown in a window with the 777,600-point ZED cloud, T_O
// changed through its parameter model, the worker's re-run, and the paints
// of the polar image, the 3D view and the detection table. Issue 12's target:
// <= 100 ms. Run under Xvfb for real GL paints (offscreen has no GL context:
// the 3D view is a placeholder there, and the figure leaves its rendering out):
//   xvfb-run -s "-screen 0 1920x1080x24" build/tests/bench/orchard_bench_gui
//     --benchmark_filter=Repaint --benchmark_repetitions=5   (one line)
// The runner's debounce (120 ms, so that a slider drag runs once) is set to 0:
// the figure is the work after the last change, not the wait for a drag to end.
// cloud_image_kept:0 is the baseline in the same run: the 3D view draws the
// whole cloud on every paint, as it did before it kept the cloud's image.
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QEvent>
#include <QOpenGLWidget>
#include <QSplitter>
#include <QTabWidget>
#include <QWindow>
#include <chrono>
#include <map>
#include <vector>

#include "bench_scene.h"
#include "common/cloud_view.h"
#include "common/param_model.h"
#include "common/vtk_gl_widget.h"
#include "trunks/detection_table.h"
#include "trunks/polar_view.h"
#include "trunks/trunk_workbench.h"

using namespace orchard;
using namespace orchard::gui;
using Clock = std::chrono::steady_clock;

namespace {

QApplication& app() {
  static int argc = 1;
  static char name[] = "orchard_bench_gui";
  static char* argv[] = {name, nullptr};
  static QApplication* a = new QApplication(argc, argv);
  return *a;
}

// When each watched widget last received a Paint event (it has been painted
// once the event returns: paint events are handled synchronously).
class PaintWatch : public QObject {
 public:
  void watch(QWidget* w) {
    last_[w] = {};
    order_.push_back(w);
    w->installEventFilter(this);
  }
  void reset() {
    for (auto& [w, t] : last_) t = {};
  }
  bool allPainted() const {
    for (const auto& [w, t] : last_)
      if (t == Clock::time_point{}) return false;
    return true;
  }
  // Each watched widget's last paint, in order of watch(), as times since t.
  std::vector<double> since(Clock::time_point t) const {
    std::vector<double> out;
    for (QWidget* w : order_) out.push_back(std::chrono::duration<double>(last_.at(w) - t).count());
    return out;
  }
  Clock::time_point lastPaint() const {
    Clock::time_point m{};
    for (const auto& [w, t] : last_) m = std::max(m, t);
    return m;
  }

 protected:
  bool eventFilter(QObject* o, QEvent* e) override {
    if (e->type() == QEvent::Paint) {
      auto* w = static_cast<QWidget*>(o);
      // Stamped after the paint itself: deliver it now, then note the time.
      w->removeEventFilter(this);
      QApplication::sendEvent(w, e);
      w->installEventFilter(this);
      last_[w] = Clock::now();
      ++paints_;
      return true;
    }
    return false;
  }

 private:
  std::map<QWidget*, Clock::time_point> last_;
  std::vector<QWidget*> order_;

 public:
  long paints_ = 0;  // paint events seen, all widgets
};

// Processes events until `done` or the deadline; false on the deadline.
template <class Done>
bool spin(Done done, std::chrono::milliseconds limit) {
  const auto end = Clock::now() + limit;
  while (!done()) {
    if (Clock::now() > end) return false;
    app().processEvents(QEventLoop::AllEvents, 5);
  }
  return true;
}

void BM_TOChangeToLastViewRepainted(benchmark::State& state) {
  app();
  // One window, the views over the details, as the main window lays them out.
  // Declared first, so destroyed last: the workbench deletes its views while
  // the window still holds them (the other order deleted them twice, an
  // occasional crash at the end of a repetition).
  QSplitter window(Qt::Vertical);
  TrunkWorkbench wb;
  wb.runner().setDebounceMs(0);
  int finished = 0;
  Clock::time_point finishedAt;
  QObject::connect(&wb, &PipelineWorkbench::runFinished, [&] { ++finished, finishedAt = Clock::now(); });
  window.addWidget(wb.mainView());
  window.addWidget(wb.detailView());
  window.resize(1600, 1000);
  window.show();
  QWidget* views = &window;
  LoadedFrame frame;
  frame.path = "zed-777600";
  frame.cloud = bench::zedCloud();
  wb.setFrame(frame);
  if (!spin([&] { return finished > 0 && views->windowHandle() && views->windowHandle()->isExposed(); },
            std::chrono::seconds(60))) {
    state.SkipWithError("the first run or the window did not come");
    return;
  }
  // Argument 0: the 3D view draws the whole cloud on every paint, as before
  // its image was kept (common/vtk_layer_cache.h): the baseline.
  if (state.range(0) == 0)
    if (auto* vtkGl = wb.cloudView()->findChild<orchard::gui::VtkGlWidget*>()) vtkGl->setLayers(nullptr, {});
  PaintWatch watch;
  watch.watch(wb.polarView()->viewport());
  auto* gl = wb.cloudView()->findChild<QOpenGLWidget*>();
  watch.watch(gl ? static_cast<QWidget*>(gl) : wb.cloudView());
  watch.watch(wb.table()->viewport());
  spin([] { return false; }, std::chrono::milliseconds(500));  // first paints settle

  const double t0 = wb.model()->params().real("t_o");
  bool flip = false;
  // Where the time goes (means, ms after the change): the result shown, each view painted.
  double toResult = 0;
  std::vector<double> toPaint(3, 0.0);
  for (auto _ : state) {
    watch.reset();
    const int before = finished;
    const auto start = Clock::now();
    wb.model()->set("t_o", flip ? t0 : t0 * 1.3);  // moves detections across the threshold
    flip = !flip;
    if (!spin([&] { return finished > before && watch.allPainted(); }, std::chrono::seconds(10))) {
      state.SkipWithError("a view did not repaint within 10 s");
      return;
    }
    state.SetIterationTime(std::chrono::duration<double>(watch.lastPaint() - start).count());
    toResult += std::chrono::duration<double>(finishedAt - start).count();
    const auto paints = watch.since(start);
    for (std::size_t i = 0; i < toPaint.size(); ++i) toPaint[i] += paints[i];
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["result_ms"] = 1e3 * toResult / n;
  state.counters["paints"] = static_cast<double>(watch.paints_) / n;  // per change, the three views
  state.counters["polar_ms"] = 1e3 * toPaint[0] / n;
  state.counters["view3d_ms"] = 1e3 * toPaint[1] / n;
  state.counters["table_ms"] = 1e3 * toPaint[2] / n;
  state.counters["points"] = static_cast<double>(frame.cloud->size());
  state.counters["gl"] = gl ? 1 : 0;  // 0: no GL context (offscreen), the 3D view not rendered
  state.SetLabel(QApplication::platformName().toStdString());
}
BENCHMARK(BM_TOChangeToLastViewRepainted)
    ->ArgName("cloud_image_kept")
    ->Arg(1)
    ->Arg(0)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20);

}  // namespace
