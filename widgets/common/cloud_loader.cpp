#include "common/cloud_loader.h"

#include <QDir>
#include <QFileInfo>

#include "annotation/frame_truth.h"
#include "framework/errors.h"
#include "io/cloud_io.h"
#include "registry/pipelines.h"
#include "rgbd/rgbd_io.h"

namespace orchard::gui {

namespace {

// A colour image is an RGB-D frame: its depth and intrinsics by the naming
// rule. Truth that is not a sidecar (GRAP annotations, found by the pipeline
// that reads them) becomes the fallback truth; a truth file that does not
// load never stops the frame from loading (the annotation document reports a
// bad sidecar itself).
void loadImageFrame(const QString& path, LoadedFrame& out) {
  const std::string frame = path.toStdString();
  auto rgbd = std::make_shared<const orchard::RgbdFrame>(orchard::readRgbdFrameBeside(frame));
  out.rgbd = rgbd;
  out.cloud = std::make_shared<const orchard::PointCloud>(orchard::rgbdToCloud(*rgbd));
  for (const orchard::PipelineInterface* p : orchard::pipelines()) {
    try {
      if ((out.truth = p->truthBeside(frame, rgbd.get()))) return;
    } catch (const std::exception&) {
      // unreadable annotations: the frame opens without them
    }
  }
}

// A frame one pipeline reads its own way (a stereo pair), with the truth
// beside it; false when no pipeline does.
bool loadPipelineFrame(const QString& path, LoadedFrame& out) {
  const std::string frame = path.toStdString();
  for (const orchard::PipelineInterface* p : orchard::pipelines()) {
    if (!p->accepts(frame)) continue;
    std::any input = p->openFrame(frame);
    if (!input.has_value()) continue;
    out.input = std::move(input);
    try {
      out.truth = p->truthBeside(frame, nullptr);
    } catch (const std::exception&) {
      // unreadable annotations: the frame opens without them
    }
    return true;
  }
  return false;
}

}  // namespace

CloudLoader::CloudLoader(QObject* parent) : QObject(parent) { qRegisterMetaType<LoadedFrame>(); }

CloudLoader::~CloudLoader() { cancel(); }  // jobs_ then waits for the running loads

QString CloudLoader::truthPathFor(const QString& cloudPath) {
  return QString::fromStdString(orchard::sidecarPathFor(cloudPath.toStdString()));
}

void CloudLoader::load(const QString& path) {
  const quint64 generation = ++generation_;
  jobs_.start([this, path, generation]() -> BackgroundJobs::Handback {
    LoadedFrame result;
    QString error;
    try {
      result.path = path;
      const bool own = loadPipelineFrame(path, result);
      if (!own && orchard::isImagePath(path.toStdString())) loadImageFrame(path, result);
      else if (!own) result.cloud = std::make_shared<const orchard::PointCloud>(orchard::loadCloud(path.toStdString()));
      result.truthPath = truthPathFor(path);
    } catch (const std::exception& e) {  // IoError names the file; anything else too
      error = QString::fromStdString(e.what());
    }
    // In this object's thread; `this` is alive there (jobs_ dies with it).
    return [this, generation, result = std::move(result), error] {
      if (generation != generation_) return;  // superseded or cancelled
      if (!error.isEmpty()) emit failed(error);
      else emit loaded(result);
    };
  });
}

void CloudLoader::cancel() { ++generation_; }

}  // namespace orchard::gui
