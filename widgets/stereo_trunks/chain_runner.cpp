#include "stereo_trunks/chain_runner.h"

namespace orchard::gui {

std::shared_ptr<const ChainSnapshot> ChainSnapshot::of(const orchard::stereo_trunks::ChainFrame& f,
                                                       const orchard::ParamSet& params,
                                                       const orchard::RunReport& report, std::uint64_t generation) {
  auto s = std::make_shared<ChainSnapshot>();
  s->generation = generation;
  s->params = params;
  s->report = report;
  s->input = f.input;
  s->disparity = f.stereo.disparity[0].clone();
  s->matcher = f.stereo.matcher;
  s->numDisparities = f.stereo.numDisparities;
  s->trunks = TrunkFrameSnapshot::of(f.trunk, params, generation);
  return s;
}

void ChainWorker::run(quint64 generation, orchard::ParamSet params, orchard::CancelToken cancel) {
  runOnWorker(*this, generation, cancel, frame_.input ? QString() : tr("no stereo pair is open"), [&] {
    const orchard::RunReport report = orchard::stereo_trunks::stereoTrunksPipeline().run(params, frame_, cancel);
    completed.fetch_add(1);
    emit done(generation, ChainSnapshot::of(frame_, params, report, generation));
  });
}

ChainRunner::ChainRunner(QObject* parent) : RunScheduler(QStringLiteral("stereo-trunks"), parent) {
  qRegisterMetaType<ChainSnapshotPtr>();
  worker_ = adoptWorker(new ChainWorker, [this](quint64 g, ChainSnapshotPtr s) { onDone(g, s); });
}

int ChainRunner::workerRunsCompleted() const { return worker_->completed.load(); }

void ChainRunner::setInput(std::shared_ptr<const orchard::stereo::StereoInput> input) {
  supersede();
  postToWorker([w = worker_, input = std::move(input)]() mutable { w->setInput(std::move(input)); });
}

void ChainRunner::dispatchRun(quint64 generation, const orchard::ParamSet& params, const orchard::CancelToken& token) {
  postToWorker([w = worker_, generation, params, token] { w->run(generation, params, token); });
}

void ChainRunner::onDone(quint64 generation, ChainSnapshotPtr snapshot) {
  if (!accept(generation)) return;
  last_ = snapshot;
  emit finished(std::move(snapshot));
}

}  // namespace orchard::gui
