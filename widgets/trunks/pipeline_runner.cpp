#include "trunks/pipeline_runner.h"

#include "framework/cloud.h"

namespace orchard::gui {

std::shared_ptr<const TrunkFrameSnapshot> TrunkFrameSnapshot::of(const orchard::trunks::TrunkFrame& f,
                                                                 const orchard::ParamSet& params,
                                                                 std::uint64_t generation) {
  auto s = std::make_shared<TrunkFrameSnapshot>();
  s->generation = generation;
  s->params = params;
  s->cloud = f.cloud;  // immutable input, shared
  s->plane = f.plane;
  s->groundFromInput = f.groundFromInput;
  s->groundIndices.assign(f.ground.indices.begin(), f.ground.indices.end());
  s->polar.reserve(f.polar.size());
  for (const auto& im : f.polar) {
    orchard::trunks::PolarImage copy = im;
    copy.counts = im.counts.clone();
    copy.occupied = im.occupied.clone();
    s->polar.push_back(std::move(copy));
  }
  s->concavity = f.concavity;  // plain vectors: copied by value
  s->selection.detections = f.selection.detections;
  s->selection.density = f.selection.density.clone();
  s->stageKeys = f.cache.keys;
  return s;
}

bool TrunkFrameSnapshot::sameOutputsUpTo(const TrunkFrameSnapshot& other, const std::string& stageId) const {
  const auto& stages = orchard::trunks::trunkPipeline().stages();
  for (std::size_t i = 0; i < stages.size(); ++i)
    if (stages[i].id == stageId)
      return cloud == other.cloud && i < stageKeys.size() && i < other.stageKeys.size() &&
             stageKeys[i] == other.stageKeys[i];
  return false;
}

// ---------------------------------------------------------------------------

void TrunkWorker::setCloud(std::shared_ptr<const orchard::PointCloud> cloud) {
  frame_.setCloud(std::move(cloud));
}

void TrunkWorker::run(quint64 generation, orchard::ParamSet params, orchard::CancelToken cancel) {
  runOnWorker(*this, generation, cancel, QString(), [&] {
    orchard::RunReport report = orchard::trunks::trunkPipeline().run(params, frame_, cancel);
    completed.fetch_add(1);
    emit done(generation, TrunkFrameSnapshot::of(frame_, params, generation), std::move(report));
  });
}

// ---------------------------------------------------------------------------

TrunkRunner::TrunkRunner(QObject* parent) : RunScheduler(QStringLiteral("trunk-pipeline"), parent) {
  qRegisterMetaType<TrunkSnapshotPtr>();
  qRegisterMetaType<orchard::RunReport>();
  worker_ = adoptWorker(new TrunkWorker, [this](quint64 g, TrunkSnapshotPtr s, orchard::RunReport r) { onDone(g, s, r); });
}

int TrunkRunner::workerRunsCompleted() const { return worker_->completed.load(); }

void TrunkRunner::setFrame(std::shared_ptr<const orchard::PointCloud> cloud) {
  supersede();
  postToWorker([w = worker_, cloud = std::move(cloud)]() mutable { w->setCloud(std::move(cloud)); });
}

void TrunkRunner::dispatchRun(quint64 generation, const orchard::ParamSet& params, const orchard::CancelToken& token) {
  postToWorker([w = worker_, generation, params, token] { w->run(generation, params, token); });
}

void TrunkRunner::onDone(quint64 generation, TrunkSnapshotPtr snapshot, orchard::RunReport report) {
  if (!accept(generation)) return;
  lastReport_ = report;
  last_ = snapshot;
  emit finished(std::move(snapshot), std::move(report));
}

}  // namespace orchard::gui
