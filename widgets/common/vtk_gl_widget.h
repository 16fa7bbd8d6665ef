#pragma once
// A QOpenGLWidget that hosts a VTK render window: the Qt6 <-> VTK bridge.
//
// Debian's VTK Qt module (QVTKOpenGLNativeWidget) is built against Qt5, so we
// host VTK ourselves: a vtkGenericOpenGLRenderWindow renders into its own
// framebuffers inside this widget's GL context, and paintGL() blits the result
// into the widget's framebuffer. Qt input events are forwarded to a
// vtkGenericRenderWindowInteractor, so VTK's interactor styles work unchanged.
//
// The widget needs an OpenGL 3.2 core context. Where there is none (the
// offscreen platform, a display without GLX) glAvailable() is false after the
// first initializeGL() attempt and glUnavailable() is emitted; callers show a
// placeholder instead (see CloudView). VTK headers stay out of this header.
#include <QOpenGLWidget>
#include <QPoint>
#include <QString>
#include <QSurfaceFormat>
#include <memory>

#include "common/vtk_layer_cache.h"

class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkRenderer;

namespace orchard::gui {

class VtkGlWidget : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit VtkGlWidget(QWidget* parent = nullptr);
  ~VtkGlWidget() override;

  // What VTK's OpenGL2 backend needs: 3.2 core, 8-bit RGBA, depth, no MSAA
  // (VTK resolves its own framebuffers; Qt multisampling would only cost).
  static QSurfaceFormat vtkFormat();
  // False on platforms that cannot give this widget an OpenGL context at all
  // (e.g. QT_QPA_PLATFORM=offscreen); then do not create the widget.
  static bool platformSupportsGl();

  // The scene, valid from construction (VTK objects need no context until
  // the first render). Add renderers to renderWindow(); they render on paint.
  vtkGenericOpenGLRenderWindow* renderWindow() const;
  vtkGenericRenderWindowInteractor* interactor() const;

  bool glAvailable() const { return glOk_; }
  const QString& glError() const { return glError_; }

  // Draws `renderer`'s scene in two layers (common/vtk_layer_cache.h): a
  // base whose image is kept while the camera, the size and the base stay,
  // and overlays drawn over it on every paint. Call invalidateBase() when
  // the base's props change.
  void setLayers(vtkRenderer* renderer, VtkLayerCache::ShowLayers show);
  void invalidateBase();
  const VtkLayerCache& layers() const;

  // Renders now (if the context exists) and returns the widget's image.
  QImage grabImage();
  // Frees VTK's GL resources while our context is current. Called from the
  // destructor; owners whose actors outlive this widget call it earlier.
  void releaseGraphics();

 signals:
  // A press and release of the left button without dragging, in widget
  // (logical) pixels: a pick, as opposed to the start of a rotation.
  void clicked(QPoint pos);
  // initializeGL() found no usable context (or too old a GL version).
  void glUnavailable(const QString& why);

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;

  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void keyReleaseEvent(QKeyEvent* e) override;
  void enterEvent(QEnterEvent* e) override;
  void leaveEvent(QEvent* e) override;

 private:
  struct Vtk;  // the VTK objects and observers (vtk_gl_widget.cpp)
  std::unique_ptr<Vtk> vtk_;
  bool glOk_ = false;
  bool glTried_ = false;
  QString glError_;
  QPoint pressPos_;
  bool pressed_ = false;

  void setEventPosition(const QPointF& logical, Qt::KeyboardModifiers mods, int repeat = 0);
  void syncSize();
};

}  // namespace orchard::gui
