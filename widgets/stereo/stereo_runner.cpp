#include "stereo/stereo_runner.h"

namespace orchard::gui {

std::shared_ptr<const StereoSnapshot> StereoSnapshot::of(const orchard::stereo::StereoFrame& f,
                                                         const orchard::ParamSet& params,
                                                         const orchard::RunReport& report, std::uint64_t generation) {
  auto s = std::make_shared<StereoSnapshot>();
  s->generation = generation;
  s->params = params;
  s->report = report;
  s->input = f.input;
  for (int i = 0; i < 2; ++i) {
    // Segmentation holds cv::Mat headers: deep copies, as the worker reuses them.
    const orchard::stereo::Segmentation& from = f.seg[i];
    orchard::stereo::Segmentation& to = s->seg[i];
    to.grey = from.grey.clone();
    to.bands = from.bands;
    to.valleys = from.valleys;
    to.boxes = from.boxes;
    for (auto [a, b] : {std::pair{&from.afterBright, &to.afterBright}, {&from.brightRemoved, &to.brightRemoved},
                        {&from.afterMad, &to.afterMad}, {&from.madRejected, &to.madRejected}, {&from.sky, &to.sky},
                        {&from.beforeContinuity, &to.beforeContinuity}, {&from.continuityCut, &to.continuityCut},
                        {&from.mask, &to.mask}})
      *b = a->clone();
    to.borderRow = from.borderRow;
    s->disparity[i] = f.disparity[i].clone();
  }
  s->matcher = f.matcher;
  s->numDisparities = f.numDisparities;
  s->cloud = f.cloud;
  return s;
}

void StereoWorker::run(quint64 generation, orchard::ParamSet params, orchard::CancelToken cancel) {
  runOnWorker(*this, generation, cancel, frame_.input ? QString() : tr("no stereo pair is open"), [&] {
    const orchard::RunReport report = orchard::stereo::stereoPipeline().run(params, frame_, cancel);
    completed.fetch_add(1);
    emit done(generation, StereoSnapshot::of(frame_, params, report, generation));
  });
}

StereoRunner::StereoRunner(QObject* parent) : RunScheduler(QStringLiteral("stereo-pipeline"), parent) {
  qRegisterMetaType<StereoSnapshotPtr>();
  worker_ = adoptWorker(new StereoWorker, [this](quint64 g, StereoSnapshotPtr s) { onDone(g, s); });
}

int StereoRunner::workerRunsCompleted() const { return worker_->completed.load(); }

void StereoRunner::setInput(std::shared_ptr<const orchard::stereo::StereoInput> input) {
  supersede();
  postToWorker([w = worker_, input = std::move(input)]() mutable { w->setInput(std::move(input)); });
}

void StereoRunner::dispatchRun(quint64 generation, const orchard::ParamSet& params, const orchard::CancelToken& token) {
  postToWorker([w = worker_, generation, params, token] { w->run(generation, params, token); });
}

void StereoRunner::onDone(quint64 generation, StereoSnapshotPtr snapshot) {
  if (!accept(generation)) return;
  last_ = snapshot;
  emit finished(std::move(snapshot));
}

}  // namespace orchard::gui
