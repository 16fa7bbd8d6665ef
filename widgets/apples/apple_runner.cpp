#include "apples/apple_runner.h"

#include "apples/apple_overlay.h"

namespace orchard::gui {

std::shared_ptr<const AppleSnapshot> AppleSnapshot::of(const orchard::apples::AppleFrame& f,
                                                       const orchard::ParamSet& params,
                                                       const orchard::RunReport& report, std::uint64_t generation) {
  auto s = std::make_shared<AppleSnapshot>();
  s->generation = generation;
  s->params = params;
  s->report = report;
  s->cloud = f.cloud;  // immutable inputs, shared
  s->rgbd = f.rgbd;
  s->intrinsics = f.intrinsics;
  s->color = orchard::apples::frameColorImage(f);  // a new image (cloned or built)
  s->distanceKept = f.distanceKept;
  s->colorKept = f.colorKept;
  s->clusters = f.clusters;
  s->circles = f.circles;
  s->spheres = f.spheres;
  s->apples = f.apples;
  return s;
}

// ---------------------------------------------------------------------------

void AppleWorker::setRgbd(std::shared_ptr<const orchard::RgbdFrame> frame) {
  // Building the cloud can throw (image sizes that disagree): remember why,
  // and report it from the run, where the GUI listens for failures.
  inputError_.clear();
  try {
    frame_.setRgbd(std::move(frame));
  } catch (const std::exception& e) {
    frame_.setCloud(nullptr);
    inputError_ = QString::fromStdString(e.what());
  }
}

void AppleWorker::setCloud(std::shared_ptr<const orchard::PointCloud> cloud) {
  inputError_.clear();
  frame_.setCloud(std::move(cloud));
}

void AppleWorker::run(quint64 generation, orchard::ParamSet params, orchard::CancelToken cancel) {
  runOnWorker(*this, generation, cancel, inputError_, [&] {
    const orchard::RunReport report = orchard::apples::applePipeline().run(params, frame_, cancel);
    completed.fetch_add(1);
    emit done(generation, AppleSnapshot::of(frame_, params, report, generation));
  });
}

// ---------------------------------------------------------------------------

AppleRunner::AppleRunner(QObject* parent) : RunScheduler(QStringLiteral("apple-pipeline"), parent) {
  qRegisterMetaType<AppleSnapshotPtr>();
  worker_ = adoptWorker(new AppleWorker, [this](quint64 g, AppleSnapshotPtr s) { onDone(g, s); });
}

int AppleRunner::workerRunsCompleted() const { return worker_->completed.load(); }

void AppleRunner::setRgbd(std::shared_ptr<const orchard::RgbdFrame> frame) {
  supersede();
  postToWorker([w = worker_, frame = std::move(frame)]() mutable { w->setRgbd(std::move(frame)); });
}

void AppleRunner::setCloud(std::shared_ptr<const orchard::PointCloud> cloud) {
  supersede();
  postToWorker([w = worker_, cloud = std::move(cloud)]() mutable { w->setCloud(std::move(cloud)); });
}

void AppleRunner::dispatchRun(quint64 generation, const orchard::ParamSet& params, const orchard::CancelToken& token) {
  postToWorker([w = worker_, generation, params, token] { w->run(generation, params, token); });
}

void AppleRunner::onDone(quint64 generation, AppleSnapshotPtr snapshot) {
  if (!accept(generation)) return;
  last_ = snapshot;
  emit finished(std::move(snapshot));
}

}  // namespace orchard::gui
