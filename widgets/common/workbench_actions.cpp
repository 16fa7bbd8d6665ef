#include "common/workbench_actions.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QGraphicsScene>
#include <QMenu>
#include <QPainter>

#include "common/annotation_document.h"
#include "common/cloud_view.h"
#include "framework/errors.h"

namespace orchard::gui {

void addExportActions(QMenu* menu, QObject* context, const std::function<bool(const QString&)>& exportTruth,
                      const std::function<bool(const QString&)>& exportMetrics) {
  menu->addAction(QObject::tr("&Ground truth (JSON or CSV)..."), context, [exportTruth] {
    const QString p = QFileDialog::getSaveFileName(nullptr, QObject::tr("Export ground truth"), {},
                                                   QObject::tr("Ground truth (*.json *.csv)"));
    if (!p.isEmpty()) exportTruth(p);
  });
  menu->addAction(QObject::tr("&Metrics report (HTML, Markdown, JSON or CSV)..."), context, [exportMetrics] {
    const QString p = QFileDialog::getSaveFileName(nullptr, QObject::tr("Export metrics"), {},
                                                   QObject::tr("Reports (*.html *.md *.json *.csv)"));
    if (!p.isEmpty()) exportMetrics(p);
  });
}

void addCloudViewActions(QMenu* view, CloudView* cloud, QObject* context) {
  QMenu* camera = view->addMenu(QObject::tr("3D ca&mera"));
  camera->addAction(QObject::tr("&Top"), QKeySequence(Qt::Key_T), context,
                    [cloud] { cloud->setCameraPreset(CloudView::CameraPreset::Top); });
  camera->addAction(QObject::tr("&Side"), QKeySequence(Qt::Key_S), context,
                    [cloud] { cloud->setCameraPreset(CloudView::CameraPreset::Side); });
  camera->addAction(QObject::tr("Se&nsor"), QKeySequence(Qt::Key_V), context,
                    [cloud] { cloud->setCameraPreset(CloudView::CameraPreset::Sensor); });
  for (double size : {1.0, 2.0, 4.0})
    view->addAction(QObject::tr("3D point size %1").arg(size), context, [cloud, size] { cloud->setPointSize(size); });
}

void addSaveImageAction(QMenu* menu, const QString& text, QObject* context, const std::function<QImage()>& grab,
                        const std::function<void(const QString&)>& onError) {
  menu->addAction(text, context, [grab, onError] {
    const QString p = QFileDialog::getSaveFileName(nullptr, QObject::tr("Save as PNG"), {},
                                                   QObject::tr("PNG images (*.png)"));
    if (!p.isEmpty() && !grab().save(p, "PNG")) onError(QObject::tr("cannot write %1").arg(p));
  });
}

nlohmann::json frameProvenance(const QString& framePath, const AnnotationDocument& doc, const orchard::ParamSet& params,
                               const std::string& pipeline) {
  std::vector<std::string> inputs;
  for (const QString& f : {framePath, doc.sidecarPath()})
    if (!f.isEmpty() && QFileInfo::exists(f)) inputs.push_back(f.toStdString());
  return orchard::exportProvenance(inputs, params, pipeline);
}

QString exportTruthFile(const AnnotationDocument& doc, const nlohmann::json& provenance, const QString& path) {
  try {
    orchard::exportFrameTruth(doc.truth(), provenance, path.toStdString());
  } catch (const std::exception& e) {  // orchard::Error (file, format) and JSON errors alike
    return QString::fromStdString(e.what());
  }
  return {};
}

QImage renderScene(const QGraphicsView* view, QSize size, QRectF source) {
  QGraphicsScene* scene = view->scene();
  if (!scene) return {};
  if (source.isEmpty()) source = scene->sceneRect();
  if (source.isEmpty()) return {};
  const QSize target = source.size().scaled(size, Qt::KeepAspectRatio).toSize().expandedTo({1, 1});
  QImage image(target, QImage::Format_RGB32);
  image.fill(view->backgroundBrush().style() == Qt::NoBrush ? QColor(Qt::white) : view->backgroundBrush().color());
  QPainter painter(&image);
  painter.setRenderHint(QPainter::Antialiasing);
  scene->render(&painter, QRectF(QPointF(0, 0), QSizeF(target)), source, Qt::KeepAspectRatio);
  return image;
}

void addFigure(orchard::MetricsExport& m, const QString& reportPath, const QString& caption, const QString& suffix,
               const QImage& image) {
  const QFileInfo info(reportPath);
  const QString name = info.completeBaseName() + suffix;
  if (!image.isNull() && image.save(info.dir().filePath(name), "PNG"))
    m.figures.emplace_back(caption.toStdString(), name.toStdString());
}

}  // namespace orchard::gui
