#pragma once
// Loads a frame's point cloud off the GUI thread, so a 20-million-point file does not freeze the window. A newer
// request or cancel() makes the running load's result be dropped (the readers
// themselves cannot be interrupted, so the thread finishes in the background).
#include <QObject>
#include <QString>
#include <any>
#include <memory>
#include <optional>

#include "annotation/frame_truth.h"
#include "common/background_jobs.h"
#include "framework/cloud.h"
#include "rgbd/rgbd_frame.h"

namespace orchard::gui {

struct LoadedFrame {
  QString path;
  std::shared_ptr<const orchard::PointCloud> cloud;
  // Where the frame's annotations live (NAME.truth.json beside the cloud);
  // the AnnotationDocument reads it, so a corrupt sidecar never stops the
  // frame from loading. Empty for frames without a file.
  QString truthPath;
  // Truth that comes with the frame itself (synthetic scenes), used when no
  // sidecar exists yet.
  std::optional<orchard::FrameTruth> truth;
  // A colour image opened as an RGB-D frame (depth and intrinsics found by
  // the core's naming rule, rgbd/rgbd_io.h); `cloud` is then its
  // organized camera-frame cloud. Null for point-cloud files.
  std::shared_ptr<const orchard::RgbdFrame> rgbd;
  // A frame of another kind, read by the pipeline that takes it
  // (PipelineInterface::openFrame: a stereo pair); `cloud` is then null.
  std::any input;
};

class CloudLoader : public QObject {
  Q_OBJECT

 public:
  explicit CloudLoader(QObject* parent = nullptr);
  ~CloudLoader() override;  // waits for running loads: they touch no GUI object
  void load(const QString& path);
  void cancel();
  bool busy() const { return jobs_.running() > 0; }
  // Ground truth beside a cloud: "scene.pcd" -> "scene.truth.json".
  static QString truthPathFor(const QString& cloudPath);

 signals:
  void loaded(const orchard::gui::LoadedFrame& frame);
  void failed(const QString& message);

 private:
  quint64 generation_ = 0;
  BackgroundJobs jobs_;  // last, so the loads are waited for first
};

}  // namespace orchard::gui

Q_DECLARE_METATYPE(orchard::gui::LoadedFrame)
