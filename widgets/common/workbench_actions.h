#pragma once
// What every workbench's menus do the same way: File > Export's two entries,
// the provenance of the open frame, the ground-truth file, screenshots saved
// beside a metrics report, and the View menu's 3D camera, point size and
// "save view as PNG" entries.
#include <QGraphicsView>
#include <QImage>
#include <QString>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "eval/metrics_export.h"
#include "framework/params.h"

class QMenu;
class QObject;

namespace orchard::gui {

class AnnotationDocument;
class CloudView;

// 3D camera presets (T top, S side, V sensor) and point sizes.
void addCloudViewActions(QMenu* view, CloudView* cloud, QObject* context);
// "Save ... as PNG...": asks for a file and writes grab(); onError gets the message.
void addSaveImageAction(QMenu* menu, const QString& text, QObject* context, const std::function<QImage()>& grab,
                        const std::function<void(const QString&)>& onError);

// "Ground truth (JSON or CSV)..." and "Metrics report (...)...": each asks for
// a file name and calls its function with it.
void addExportActions(QMenu* menu, QObject* context, const std::function<bool(const QString&)>& exportTruth,
                      const std::function<bool(const QString&)>& exportMetrics);

// exportProvenance of the open frame and its sidecar (those that exist).
nlohmann::json frameProvenance(const QString& framePath, const AnnotationDocument& doc, const orchard::ParamSet& params,
                               const std::string& pipeline);

// The document's truth as JSON (loads back) or CSV with provenance. Returns
// the error message, empty on success.
QString exportTruthFile(const AnnotationDocument& doc, const nlohmann::json& provenance, const QString& path);

// Saves `image` as REPORT_STEM + suffix beside the report and lists it as a
// figure (path relative to the report); nothing when the image is empty or
// cannot be written.
void addFigure(orchard::MetricsExport& m, const QString& reportPath, const QString& caption, const QString& suffix,
               const QImage& image);
// A graphics view's whole scene as an image at most `size` (aspect kept), in
// the view's background: what the view holds, whatever its zoom, scroll bars
// or whether its tab is shown (a hidden view's grab() is an empty frame).
// `source` empty: the scene rect.
QImage renderScene(const QGraphicsView* view, QSize size = {1600, 1000}, QRectF source = {});

}  // namespace orchard::gui
