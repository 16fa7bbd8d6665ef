#include "cloud_loader.h"

#include <QDir>
#include <QFileInfo>
#include <QPointer>
#include <QThread>

#include "framework/errors.h"
#include "io/cloud_io.h"

namespace orchard::gui {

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
      result->cloud = std::make_shared<const orchard::PointCloud>(orchard::loadCloud(path.toStdString()));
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
