#include "common/cloud_loader.h"

#include <QDir>
#include <QFileInfo>
#include <QPointer>
#include <QThread>

#include "apples/apple_inputs.h"
#include "framework/errors.h"
#include "io/cloud_io.h"
#include "rgbd/rgbd_io.h"

namespace orchard::gui {

namespace {

// A colour image is an RGB-D frame: its depth and intrinsics by the naming
// rule. Truth that is not a sidecar (GRAP annotations) becomes the fallback
// truth; a truth file that does not load never stops the frame from loading
// (the annotation document reports a bad sidecar itself).
void loadImageFrame(const QString& path, LoadedFrame& out) {
  orchard::apples::AppleInputFiles files;
  files.frame = path.toStdString();
  orchard::apples::AppleBatchInput in;
  try {
    in = orchard::apples::loadAppleInput(files);
  } catch (const std::exception&) {
    files.findTruth = false;
    in = orchard::apples::loadAppleInput(files);  // a frame that does not load throws from here
  }
  out.rgbd = in.frame.rgbd;
  out.cloud = in.frame.cloud;
  if (!out.cloud && out.rgbd) out.cloud = std::make_shared<const orchard::PointCloud>(orchard::rgbdToCloud(*out.rgbd));
  if (in.truth) {
    orchard::FrameTruth t;
    t.apples = *in.truth;
    t.exhaustive = in.truthExhaustive;
    out.truth = t;
  }
}

}  // namespace

CloudLoader::CloudLoader(QObject* parent) : QObject(parent) { qRegisterMetaType<LoadedFrame>(); }

CloudLoader::~CloudLoader() {
  cancel();
  for (QThread* t : findChildren<QThread*>()) t->wait();
}

QString CloudLoader::truthPathFor(const QString& cloudPath) {
  return QString::fromStdString(orchard::sidecarPathFor(cloudPath.toStdString()));
}

void CloudLoader::load(const QString& path) {
  const quint64 generation = ++generation_;
  ++running_;
  auto result = std::make_shared<LoadedFrame>();
  auto error = std::make_shared<QString>();
  QThread* thread = QThread::create([path, result, error] {
    try {
      result->path = path;
      if (orchard::isImagePath(path.toStdString())) loadImageFrame(path, *result);
      else result->cloud = std::make_shared<const orchard::PointCloud>(orchard::loadCloud(path.toStdString()));
      result->truthPath = truthPathFor(path);
    } catch (const std::exception& e) {  // IoError names the file; anything else too
      *error = QString::fromStdString(e.what());
    }
  });
  thread->setParent(this);
  // finished() is emitted in the loading thread; the lambda runs in ours.
  connect(thread, &QThread::finished, this, [this, thread, generation, result, error] {
    --running_;
    thread->deleteLater();
    if (generation != generation_) return;  // superseded or cancelled
    if (!error->isEmpty()) emit failed(*error);
    else emit loaded(*result);
  });
  thread->start();
}

void CloudLoader::cancel() { ++generation_; }

}  // namespace orchard::gui
