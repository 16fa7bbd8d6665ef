// Picking in the 3D view: which detection or point is under the mouse.
#include <limits>

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>

#include "common/cloud_view_impl.h"

namespace orchard::gui {

int CloudView::detectionAt(QPoint pos) const {
  if (!d_->gl || !d_->gl->glAvailable() || isPlaceholder() || d_->detections.empty()) return -1;
  vtkRenderer* ren = d_->renderer;
  vtkCamera* cam = ren->GetActiveCamera();
  const int* size = d_->gl->renderWindow()->GetSize();
  const double dpr = d_->gl->devicePixelRatioF();
  Eigen::Vector3d eye, dop, up;
  cam->GetPosition(eye.data());
  cam->GetDirectionOfProjection(dop.data());
  cam->GetViewUp(up.data());
  const Eigen::Vector3d right = dop.cross(up).normalized();
  // World -> widget pixels; false for points behind the camera, whose
  // projection would land (mirrored) inside the view.
  const auto project = [&](const Eigen::Vector3d& w, QPointF& out) {
    if ((w - eye).dot(dop) <= 0) return false;
    ren->SetWorldPoint(w.x(), w.y(), w.z(), 1.0);
    ren->WorldToDisplay();
    const double* dp = ren->GetDisplayPoint();
    out = QPointF(dp[0] / dpr, (size[1] - dp[1]) / dpr);
    return true;
  };
  const QPointF p(pos);
  int best = -1;
  double bestDist = 0;
  for (std::size_t i = 0; i < d_->detections.size(); ++i) {
    const auto& det = d_->detections[i];
    const Eigen::Vector3d foot(det.x, det.y, 0), top(det.x, det.y, kTrunkHeight), mid = (foot + top) / 2;
    QPointF a, b, m, edge;
    if (!project(foot, a) || !project(top, b) || !project(mid, m) ||
        !project(mid + right * drawnRadius(det), edge))
      continue;
    const double radiusPx = std::hypot(edge.x() - m.x(), edge.y() - m.y());
    // Distance from the click to the cylinder's projected axis.
    const QPointF ab = b - a, ap = p - a;
    const double len2 = QPointF::dotProduct(ab, ab);
    const double t = len2 > 0 ? std::clamp(QPointF::dotProduct(ap, ab) / len2, 0.0, 1.0) : 0.0;
    const QPointF q = a + t * ab;
    const double dist = std::hypot(p.x() - q.x(), p.y() - q.y()) - radiusPx;
    if (dist > kPickSlackPx) continue;
    if (best < 0 || dist < bestDist) {
      best = static_cast<int>(i);
      bestDist = dist;
    }
  }
  return best;
}

std::optional<Eigen::Vector3d> CloudView::pointAt(QPoint pos) const {
  if (!d_->gl || !d_->gl->glAvailable() || isPlaceholder() || d_->points.empty()) return std::nullopt;
  vtkRenderer* ren = d_->renderer;
  const int* size = d_->gl->renderWindow()->GetSize();
  const double dpr = d_->gl->devicePixelRatioF();
  // The ray under the pixel: the display point unprojected at the near and
  // far planes.
  const auto unproject = [&](double depth) {
    ren->SetDisplayPoint(pos.x() * dpr, size[1] - pos.y() * dpr, depth);
    ren->DisplayToWorld();
    const double* w = ren->GetWorldPoint();
    return Eigen::Vector3d(w[0] / w[3], w[1] / w[3], w[2] / w[3]);
  };
  const Eigen::Vector3d origin = unproject(0.0), dir = (unproject(1.0) - origin).normalized();
  // The nearest drawn point within a few pixels of the ray (an angle that
  // grows with the view angle per pixel), else where the ray meets the ground.
  const double perPixel = ren->GetActiveCamera()->GetViewAngle() * M_PI / 180 / std::max(1, size[1]) * dpr;
  const double tanTol = std::tan(kPickSlackPx * perPixel);
  double bestT = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best;
  for (const Eigen::Vector3f& pf : d_->points) {
    const Eigen::Vector3d v = pf.cast<double>() - origin;
    const double t = v.dot(dir);
    if (t <= 0 || t >= bestT) continue;
    if ((v - t * dir).norm() <= t * tanTol) bestT = t, best = pf.cast<double>();
  }
  if (std::isfinite(bestT)) return best;
  if (std::abs(dir.z()) < 1e-9) return std::nullopt;
  const double t = -origin.z() / dir.z();
  if (t <= 0) return std::nullopt;
  return origin + t * dir;
}

}  // namespace orchard::gui
