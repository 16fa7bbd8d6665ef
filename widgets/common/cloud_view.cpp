#include "common/cloud_view.h"
#include "common/view_policy.h"

#include <QGuiApplication>

#include <pcl/point_types.h>
#include <pcl/visualization/pcl_visualizer.h>
#include <vtkCamera.h>
#include <vtkCylinderSource.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPropCollection.h>
#include <vtkTransform.h>

#include "common/cloud_view_impl.h"

namespace orchard::gui {

CloudView::CloudView(QWidget* parent) : QWidget(parent), d_(std::make_unique<Impl>()) {
  d_->stack = new QStackedLayout(this);
  d_->stack->setContentsMargins(0, 0, 0, 0);
  d_->placeholder = new QLabel(this);
  d_->placeholder->setObjectName("cloudViewPlaceholder");
  d_->placeholder->setAlignment(Qt::AlignCenter);
  d_->placeholder->setWordWrap(true);
  d_->placeholder->setMinimumSize(64, 64);
  d_->placeholder->setStyleSheet("QLabel { background: #17191d; color: #c8ccd2; }");
  d_->stack->addWidget(d_->placeholder);

  if (!VtkGlWidget::platformSupportsGl()) {
    showPlaceholder(tr("no OpenGL on the \"%1\" platform").arg(QGuiApplication::platformName()));
    return;
  }
  d_->gl = new VtkGlWidget(this);
  d_->stack->addWidget(d_->gl);
  d_->stack->setCurrentWidget(d_->gl);
  d_->renderer = vtkSmartPointer<vtkRenderer>::New();
  // PCL's visualizer on our renderer and window, without its own interactor:
  // VtkGlWidget forwards Qt's input to a VTK trackball style instead.
  d_->viz = std::make_unique<pcl::visualization::PCLVisualizer>(
      d_->renderer, vtkSmartPointer<vtkRenderWindow>(d_->gl->renderWindow()), "OrchardLab cloud view", false);
  d_->viz->setShowFPS(false);
  d_->viz->setBackgroundColor(0.09, 0.10, 0.12);
  // The cloud is the base layer, kept as an image while the camera stays;
  // the markers (detections, truth, spheres) are the overlays, so a
  // threshold change repaints them without drawing the cloud again.
  d_->gl->setLayers(d_->renderer, [this](bool base, bool overlays) { showLayers(base, overlays); });
  connect(d_->gl, &VtkGlWidget::clicked, this, &CloudView::onClicked);
  // Queued: the failure is reported from inside the GL widget's paint.
  connect(d_->gl, &VtkGlWidget::glUnavailable, this, &CloudView::showPlaceholder, Qt::QueuedConnection);
  updatePlaceholderText();
}

// One layer's props, or (both true) every prop as it was: props the
// visualizer hides itself (its FPS text) stay hidden.
void CloudView::showLayers(bool base, bool overlays) {
  vtkPropCollection* props = d_->renderer->GetViewProps();
  if (base && overlays) {
    for (const auto& [prop, visible] : d_->shownProps) prop->SetVisibility(visible);
    d_->shownProps.clear();
    return;
  }
  vtkProp* cloud = nullptr;
  const auto it = d_->viz->getCloudActorMap()->find(kCloudId);
  if (it != d_->viz->getCloudActorMap()->end()) cloud = it->second.actor;
  // The first pass of a paint records the props; the others see the same
  // ones in the same order (nothing is added or removed during a paint).
  const bool first = d_->shownProps.empty();
  std::size_t k = 0;
  props->InitTraversal();
  while (vtkProp* p = props->GetNextProp()) {
    if (first) d_->shownProps.emplace_back(p, p->GetVisibility() != 0);
    const bool visible = k < d_->shownProps.size() && d_->shownProps[k].first == p && d_->shownProps[k].second;
    p->SetVisibility(visible && (p == cloud ? base : overlays));
    ++k;
  }
}

CloudView::~CloudView() {
  // The actors (owned by the visualizer) hold GL objects of the widget's
  // context: free them while that context still exists.
  if (d_->gl) d_->gl->releaseGraphics();
  d_->viz.reset();
}

void CloudView::showPlaceholder(const QString& why) {
  d_->placeholderWhy = why;
  updatePlaceholderText();
  d_->stack->setCurrentWidget(d_->placeholder);
}

bool CloudView::isPlaceholder() const { return d_->stack->currentWidget() == d_->placeholder; }
QString CloudView::placeholderText() const { return d_->placeholder->text(); }
std::size_t CloudView::pointCount() const { return d_->points.size(); }
const std::vector<CylinderMark>& CloudView::detections() const { return d_->detections; }
CloudView::ColorMode CloudView::colorMode() const { return d_->mode; }
bool CloudView::cloudHasRgb() const { return !d_->rgb.empty(); }
double CloudView::pointSize() const { return d_->pointSize; }
int CloudView::highlighted() const { return d_->highlight; }

void CloudView::updatePlaceholderText() {
  int accepted = 0;
  for (const auto& det : d_->detections) accepted += det.accepted ? 1 : 0;
  d_->placeholder->setText(tr("3D view unavailable (%1)\n%2 points, %3 detections (%4 accepted), %5 ground-truth trunks")
                               .arg(d_->placeholderWhy.isEmpty() ? tr("no OpenGL") : d_->placeholderWhy)
                               .arg(d_->points.size())
                               .arg(d_->detections.size())
                               .arg(accepted)
                               .arg(d_->truth.trunks.size()) +
                           (d_->spheres.empty() ? QString() : tr("\n%1 spheres").arg(d_->spheres.size())));
}

void CloudView::requestRender() {
  if (d_->gl) d_->gl->update();
}

void CloudView::setCloud(const PointCloud& cloud, const Eigen::Isometry3f& groundFromInput,
                         const std::vector<std::uint32_t>& groundIndices) {
  ++cloudsSet_;
  std::vector<std::uint8_t> inGround(cloud.size(), 0);
  for (std::uint32_t i : groundIndices)
    if (i < inGround.size()) inGround[i] = 1;
  const bool colored = cloud.rgb.size() == cloud.size();
  d_->points.clear();
  d_->isGround.clear();
  d_->rgb.clear();
  d_->source.clear();
  d_->custom.clear();
  d_->fromInput = groundFromInput;
  d_->inputSize = cloud.size();
  d_->points.reserve(cloud.size());
  d_->isGround.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!p.allFinite()) continue;
    d_->points.push_back(groundFromInput * p);
    d_->isGround.push_back(inGround[i]);
    d_->source.push_back(static_cast<std::uint32_t>(i));
    if (colored) d_->rgb.push_back(cloud.rgb[i]);
  }
  d_->sensor = groundFromInput.translation();
  rebuildCloud();
  updatePlaceholderText();
  // A frame's first cloud gets the sensor's view (beginFrame); re-runs keep the user's.
  if (!d_->cameraPlaced && !d_->points.empty()) {
    setCameraPreset(CameraPreset::Sensor);
    d_->cameraPlaced = true;
  }
  requestRender();
}

void CloudView::beginFrame() {
  if (!keepViewsAcrossFrames()) d_->cameraPlaced = false;
}

void CloudView::rebuildCloud() {
  if (!d_->viz) return;
  d_->gl->invalidateBase();
  if (d_->points.empty()) {
    if (d_->cloudAdded) d_->viz->removePointCloud(kCloudId);
    d_->cloudAdded = false;
    return;
  }
  auto pc = pcl::make_shared<pcl::PointCloud<pcl::PointXYZRGB>>();
  pc->resize(d_->points.size());
  const std::vector<std::uint32_t> colors = d_->colors();
  for (std::size_t i = 0; i < d_->points.size(); ++i) {
    pcl::PointXYZRGB& q = (*pc)[i];
    q.x = d_->points[i].x();
    q.y = d_->points[i].y();
    q.z = d_->points[i].z();
    q.rgba = colors[i] | 0xFF000000u;
  }
  pc->is_dense = true;
  const pcl::visualization::PointCloudColorHandlerRGBField<pcl::PointXYZRGB> handler(pc);
  if (d_->cloudAdded) {
    d_->viz->updatePointCloud<pcl::PointXYZRGB>(pc, handler, kCloudId);
  } else {
    d_->viz->addPointCloud<pcl::PointXYZRGB>(pc, handler, kCloudId);
    d_->cloudAdded = true;
  }
  d_->viz->setPointCloudRenderingProperties(pcl::visualization::PCL_VISUALIZER_POINT_SIZE, d_->pointSize, kCloudId);
}

void CloudView::rebuildColors() {
  // PCL's visualizer has no colour-only update; the geometry is re-sent.
  rebuildCloud();
  requestRender();
}

void CloudView::setDetections(const std::vector<CylinderMark>& detections) {
  d_->detections = detections;
  d_->highlight = -1;  // indices of the old list mean nothing in the new one
  rebuildDetections();
  updatePlaceholderText();
  requestRender();
}

void CloudView::rebuildDetections() {
  if (!d_->viz) return;
  for (int i = 0; i < d_->shownDetections; ++i) d_->viz->removeShape(detectionId(i));
  d_->shownDetections = 0;
  for (std::size_t i = 0; i < d_->detections.size(); ++i) {
    const auto& det = d_->detections[i];
    // A capped cylinder (PCL's addCylinder is an open tube, which from the
    // top preset would be an invisible ring): VTK's source is centred on the
    // origin along y, so stand it up on z and put its foot on the ground.
    vtkNew<vtkCylinderSource> source;
    source->SetRadius(drawnRadius(det));
    source->SetHeight(kTrunkHeight);
    source->SetResolution(24);
    source->CappingOn();
    source->Update();
    auto pose = vtkSmartPointer<vtkTransform>::New();
    pose->Translate(det.x, det.y, kTrunkHeight / 2);
    pose->RotateX(90);
    const std::string id = detectionId(static_cast<int>(i));
    d_->viz->addModelFromPolyData(source->GetOutput(), pose, id);
    double rgb[3];
    d_->detectionColor(static_cast<int>(i), rgb);
    d_->viz->setShapeRenderingProperties(pcl::visualization::PCL_VISUALIZER_COLOR, rgb[0], rgb[1], rgb[2], id);
    ++d_->shownDetections;
  }
}

void CloudView::setGroundTruth(const FrameTruth& truth) {
  d_->truth = truth;
  rebuildTruth();
  updatePlaceholderText();
  requestRender();
}

void CloudView::rebuildTruth() {
  if (!d_->viz) return;
  for (int i = 0; i < d_->shownTruth; ++i) {
    d_->viz->removeShape(truthId(i));
    d_->viz->removeShape(truthStemId(i));
  }
  d_->shownTruth = 0;
  for (std::size_t i = 0; i < d_->truth.trunks.size(); ++i) {
    const TrunkTruth& t = d_->truth.trunks[i];
    // A ball above the true trunk on a stem down to the ground: visible from
    // above and from the side, and never hidden inside a detection cylinder.
    // Trunks the sensor cannot see are grey (they are not counted as misses).
    const double r = t.visible ? 0.25 : 0.55, g = t.visible ? 0.55 : 0.55, b = t.visible ? 1.0 : 0.6;
    const pcl::PointXYZ top(static_cast<float>(t.x), static_cast<float>(t.y), static_cast<float>(kMarkerHeight));
    const pcl::PointXYZ foot(static_cast<float>(t.x), static_cast<float>(t.y), 0.0f);
    const int k = static_cast<int>(i);
    d_->viz->addSphere(top, std::max(0.08, t.diameter / 4), r, g, b, truthId(k));
    d_->viz->addLine(foot, top, r, g, b, truthStemId(k));
    ++d_->shownTruth;
  }
}

void CloudView::clear() {
  d_->points.clear();
  d_->isGround.clear();
  d_->rgb.clear();
  d_->source.clear();
  d_->custom.clear();
  d_->inputSize = 0;
  rebuildCloud();
  setDetections({});
  setGroundTruth({});
  setSpheres({});
}

void CloudView::setPointColors(const std::vector<std::uint32_t>& colors) {
  std::vector<std::uint32_t> drawn;
  if (!colors.empty()) {
    // Only the finite points are drawn: pick their colours by source index.
    if (colors.size() != d_->inputSize) return;
    drawn.reserve(d_->source.size());
    for (std::uint32_t i : d_->source) drawn.push_back(colors[i]);
  }
  d_->custom = std::move(drawn);
  rebuildColors();
}

bool CloudView::hasPointColors() const { return !d_->custom.empty(); }

void CloudView::setSpheres(const std::vector<SphereMark>& spheres) {
  d_->spheres = spheres;
  rebuildSpheres();
  updatePlaceholderText();
  requestRender();
}

std::size_t CloudView::sphereCount() const { return d_->spheres.size(); }

void CloudView::rebuildSpheres() {
  if (!d_->viz) return;
  for (int i = 0; i < d_->shownSpheres; ++i) d_->viz->removeShape(sphereId(i));
  d_->shownSpheres = 0;
  for (const SphereMark& s : d_->spheres) {
    const Eigen::Vector3f c = d_->fromInput * s.centre.cast<float>();
    if (!c.allFinite() || !(s.radius > 0)) continue;
    const std::string id = sphereId(d_->shownSpheres++);
    d_->viz->addSphere(pcl::PointXYZ(c.x(), c.y(), c.z()), s.radius, s.color.redF(), s.color.greenF(),
                       s.color.blueF(), id);
    if (s.wireframe)
      d_->viz->setShapeRenderingProperties(pcl::visualization::PCL_VISUALIZER_REPRESENTATION,
                                           pcl::visualization::PCL_VISUALIZER_REPRESENTATION_WIREFRAME, id);
    if (s.opacity < 1)
      d_->viz->setShapeRenderingProperties(pcl::visualization::PCL_VISUALIZER_OPACITY, std::clamp(s.opacity, 0.0, 1.0), id);
  }
}

void CloudView::setColorMode(ColorMode mode) {
  if (mode == d_->mode) return;
  d_->mode = mode;
  rebuildColors();
}

void CloudView::setPointSize(double pixels) {
  d_->pointSize = std::clamp(pixels, 1.0, 20.0);
  if (d_->gl) d_->gl->invalidateBase();
  if (d_->viz && d_->cloudAdded)
    d_->viz->setPointCloudRenderingProperties(pcl::visualization::PCL_VISUALIZER_POINT_SIZE, d_->pointSize, kCloudId);
  requestRender();
}

void CloudView::setCameraPreset(CameraPreset preset) {
  if (!d_->renderer) return;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(-1), hi = Eigen::Vector3f::Constant(1);
  if (!d_->points.empty()) {
    lo = hi = d_->points.front();
    for (const auto& p : d_->points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Eigen::Vector3f c = (lo + hi) / 2;
  vtkCamera* cam = d_->renderer->GetActiveCamera();
  switch (preset) {
    case CameraPreset::Top:
      // Heading up on screen, as in a map and in the polar view.
      cam->SetFocalPoint(c.x(), c.y(), c.z());
      cam->SetPosition(c.x(), c.y(), c.z() + 100);
      cam->SetViewUp(1, 0, 0);
      d_->renderer->ResetCamera();
      break;
    case CameraPreset::Side:
      // From the sensor's right (negative y), slightly raised, so trunks
      // stand upright and their heights can be compared.
      cam->SetFocalPoint(c.x(), c.y(), c.z());
      cam->SetPosition(c.x(), c.y() - 100, c.z() + 10);
      cam->SetViewUp(0, 0, 1);
      d_->renderer->ResetCamera();
      break;
    case CameraPreset::Sensor: {
      // The ground frame's x is the sensor heading; a 10 degree downward look
      // and a 60 degree vertical field of view match a ZED-like camera.
      const Eigen::Vector3f& s = d_->sensor;
      cam->SetPosition(s.x(), s.y(), s.z());
      cam->SetFocalPoint(s.x() + 10.0, s.y(), s.z() - 10.0 * std::tan(10.0 * M_PI / 180.0));
      cam->SetViewUp(0, 0, 1);
      cam->SetViewAngle(60);
      d_->renderer->ResetCameraClippingRange();
      break;
    }
  }
  requestRender();
}

void CloudView::highlight(int detectionIndex) {
  if (detectionIndex < -1 || detectionIndex >= static_cast<int>(d_->detections.size())) detectionIndex = -1;
  if (detectionIndex == d_->highlight) return;
  const int previous = d_->highlight;
  d_->highlight = detectionIndex;
  applyHighlight(previous);
  requestRender();
}

void CloudView::applyHighlight(int previous) {
  if (!d_->viz) return;
  for (int i : {previous, d_->highlight}) {
    if (i < 0 || i >= d_->shownDetections) continue;
    double rgb[3];
    d_->detectionColor(i, rgb);
    d_->viz->setShapeRenderingProperties(pcl::visualization::PCL_VISUALIZER_COLOR, rgb[0], rgb[1], rgb[2],
                                         detectionId(i));
  }
}

void CloudView::onClicked(QPoint pos) {
  // Shift+click annotates: a trunk where the click meets the cloud.
  if (QGuiApplication::keyboardModifiers() & Qt::ShiftModifier) {
    if (const auto p = pointAt(pos)) emit annotateAt(p->x(), p->y());
    return;
  }
  const int index = detectionAt(pos);
  if (index < 0) return;
  highlight(index);
  emit detectionPicked(index);
}

QImage CloudView::grabImage() {
  if (d_->gl && !isPlaceholder()) {
    QImage img = d_->gl->grabImage();
    // initializeGL may have failed during the grab: show what the user sees.
    if (!isPlaceholder() && d_->gl->glAvailable()) return img;
  }
  return d_->placeholder->grab().toImage();
}

}  // namespace orchard::gui
