#include "common/vtk_gl_widget.h"

// Qt's GL header (through QOpenGLContext) provides the GL 3 enums we pass to
// VTK; VTK's own GL loader header is not needed for the few calls below, all
// of which go through vtkOpenGLState so that its state cache stays correct.
#include <QGuiApplication>
#include <QImage>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QWheelEvent>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkOpenGLState.h>

namespace orchard::gui {

struct VtkGlWidget::Vtk {
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkGenericRenderWindowInteractor> interactor;
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  vtkNew<vtkCallbackCommand> makeCurrent, isCurrent, frame, renderRequest;
  VtkLayerCache layers;
  bool inPaint = false;
};

namespace {

VtkGlWidget* widgetOf(void* clientData) { return static_cast<VtkGlWidget*>(clientData); }

// Qt key -> VTK key symbol (X11 names, which VTK's styles test for).
const char* keySym(int key) {
  switch (key) {
    case Qt::Key_Left: return "Left";
    case Qt::Key_Right: return "Right";
    case Qt::Key_Up: return "Up";
    case Qt::Key_Down: return "Down";
    case Qt::Key_Return: return "Return";
    case Qt::Key_Enter: return "KP_Enter";
    case Qt::Key_Escape: return "Escape";
    case Qt::Key_Backspace: return "BackSpace";
    case Qt::Key_Delete: return "Delete";
    case Qt::Key_Tab: return "Tab";
    case Qt::Key_Space: return "space";
    case Qt::Key_Shift: return "Shift_L";
    case Qt::Key_Control: return "Control_L";
    case Qt::Key_Alt: return "Alt_L";
    case Qt::Key_Plus: return "plus";
    case Qt::Key_Minus: return "minus";
    default: return nullptr;
  }
}

// PCL 1.13 draws every cloud and shape with a vtkLODActor, which copies its
// mapper through accessors VTK 9.0 deprecated: sixteen warnings per actor
// and render that say nothing about our code and bury real ones. Warnings
// go through this filter instead of loguru's stderr sink; errors still go
// straight to stderr.
void printVtkWarning(void*, const vtkLogger::Message& m) {
  if (m.verbosity != vtkLogger::VERBOSITY_WARNING) return;
  if (m.message && std::strstr(m.message, "was deprecated for VTK")) return;
  std::fprintf(stderr, "%s%s%s%s\n", m.preamble, m.indentation, m.prefix, m.message);
}

void filterVtkWarnings() {
  static std::once_flag once;
  std::call_once(once, [] {
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_ERROR);
    vtkLogger::AddCallback("orchard-vtk-warnings", &printVtkWarning, nullptr, vtkLogger::VERBOSITY_WARNING);
  });
}

}  // namespace

QSurfaceFormat VtkGlWidget::vtkFormat() {
  QSurfaceFormat f;
  f.setRenderableType(QSurfaceFormat::OpenGL);
  f.setVersion(3, 2);
  f.setProfile(QSurfaceFormat::CoreProfile);
  f.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
  f.setRedBufferSize(8);
  f.setGreenBufferSize(8);
  f.setBlueBufferSize(8);
  f.setAlphaBufferSize(8);
  f.setDepthBufferSize(24);
  f.setStencilBufferSize(0);
  f.setSamples(0);
  return f;
}

bool VtkGlWidget::platformSupportsGl() {
  // The offscreen and minimal platforms have no windows to host GL widgets;
  // asking QOpenGLWidget for a context there aborts or draws nothing.
  const QString platform = QGuiApplication::platformName();
  if (platform == QLatin1String("offscreen") || platform == QLatin1String("minimal")) return false;
  // Elsewhere (xcb without GLX, a broken driver) a trial context tells.
  static const bool ok = [] {
    QOpenGLContext ctx;
    ctx.setFormat(vtkFormat());
    if (!ctx.create()) return false;
    const QSurfaceFormat got = ctx.format();
    return got.majorVersion() > 3 || (got.majorVersion() == 3 && got.minorVersion() >= 2);
  }();
  return ok;
}

VtkGlWidget::VtkGlWidget(QWidget* parent) : QOpenGLWidget(parent), vtk_(std::make_unique<Vtk>()) {
  filterVtkWarnings();
  setFormat(vtkFormat());
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(64, 64);

  vtkGenericOpenGLRenderWindow* win = vtk_->window;
  // VTK renders into its own framebuffers; paintGL blits them into ours.
  win->SetFrameBlitModeToNoBlit();
  win->SetMultiSamples(0);
  // No rendering before initializeGL() has made a context available.
  win->SetReadyForRendering(false);
  win->SetSupportsOpenGL(1);
  win->SetIsDirect(1);
  win->SetScreenSize(1920, 1080);  // PCL's visualizer sizes windows from the "screen"

  vtk_->makeCurrent->SetClientData(this);
  // VTK asks for its context many times per render. QOpenGLWidget::makeCurrent
  // also binds the widget's framebuffer, behind the back of VTK's state cache:
  // VTK would then attach its buffers to ours. Only switch when needed.
  vtk_->makeCurrent->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    QOpenGLContext* ctx = widgetOf(self)->context();
    if (ctx && QOpenGLContext::currentContext() != ctx) widgetOf(self)->makeCurrent();
  });
  vtk_->isCurrent->SetClientData(this);
  vtk_->isCurrent->SetCallback([](vtkObject*, unsigned long, void* self, void* callData) {
    QOpenGLContext* ctx = widgetOf(self)->context();
    *static_cast<bool*>(callData) = ctx && QOpenGLContext::currentContext() == ctx;
  });
  // A render triggered outside paintGL (by code holding the render window)
  // only reached VTK's framebuffer: repaint so it reaches the screen.
  vtk_->frame->SetClientData(this);
  vtk_->frame->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    VtkGlWidget* w = widgetOf(self);
    if (!w->vtk_->inPaint) w->update();
  });
  win->AddObserver(vtkCommand::WindowMakeCurrentEvent, vtk_->makeCurrent);
  win->AddObserver(vtkCommand::WindowIsCurrentEvent, vtk_->isCurrent);
  win->AddObserver(vtkCommand::WindowFrameEvent, vtk_->frame);

  // Interactor styles call Render() on every drag step; with rendering
  // disabled that becomes a RenderEvent, and the render happens in paintGL
  // (once per Qt frame, in the right context).
  vtk_->interactor->SetRenderWindow(win);
  vtk_->interactor->EnableRenderOff();
  vtk_->interactor->SetInteractorStyle(vtk_->style);
  vtk_->renderRequest->SetClientData(this);
  vtk_->renderRequest->SetCallback([](vtkObject*, unsigned long, void* self, void*) { widgetOf(self)->update(); });
  vtk_->interactor->AddObserver(vtkCommand::RenderEvent, vtk_->renderRequest);
  vtk_->interactor->Initialize();
}

VtkGlWidget::~VtkGlWidget() {
  // QOpenGLWidget's destructor destroys the context after this object is gone:
  // detach from it first, then free VTK's GL objects while it still exists.
  if (context()) disconnect(context(), nullptr, this, nullptr);
  releaseGraphics();
  // The window outlives this body (members die later) and finalizes itself
  // again on destruction: its observers must not call back into a widget
  // that is being destroyed.
  vtk_->window->RemoveAllObservers();
  vtk_->interactor->RemoveAllObservers();
}

vtkGenericOpenGLRenderWindow* VtkGlWidget::renderWindow() const { return vtk_->window; }
vtkGenericRenderWindowInteractor* VtkGlWidget::interactor() const { return vtk_->interactor; }

void VtkGlWidget::setLayers(vtkRenderer* renderer, VtkLayerCache::ShowLayers show) {
  vtk_->layers.setLayers(renderer, std::move(show));
}
void VtkGlWidget::invalidateBase() { vtk_->layers.invalidate(); }
const VtkLayerCache& VtkGlWidget::layers() const { return vtk_->layers; }

void VtkGlWidget::releaseGraphics() {
  if (!glOk_) return;
  makeCurrent();
  vtk_->layers.release(vtk_->window);
  vtk_->window->Finalize();  // releases the renderers' and the window's GL objects
  doneCurrent();
  vtk_->window->SetReadyForRendering(false);
  glOk_ = false;
}

void VtkGlWidget::initializeGL() {
  glTried_ = true;
  QOpenGLContext* ctx = context();
  const auto fail = [this](const QString& why) {
    glOk_ = false;
    glError_ = why;
    emit glUnavailable(why);
  };
  if (!ctx || !ctx->isValid()) return fail(tr("No OpenGL context is available"));
  const QSurfaceFormat got = ctx->format();
  if (got.majorVersion() < 3 || (got.majorVersion() == 3 && got.minorVersion() < 2))
    return fail(tr("OpenGL %1.%2 is too old; the 3D view needs 3.2").arg(got.majorVersion()).arg(got.minorVersion()));
  // Qt recreates the context when the widget moves to another top-level
  // window; VTK must then let go of objects that lived in the old one.
  connect(ctx, &QOpenGLContext::aboutToBeDestroyed, this, &VtkGlWidget::releaseGraphics, Qt::UniqueConnection);

  vtkGenericOpenGLRenderWindow* win = vtk_->window;
  win->SetOwnContext(false);  // Qt owns the context; VTK must never destroy it
  win->SetReadyForRendering(true);
  if (!win->InitializeFromCurrentContext()) {
    win->SetReadyForRendering(false);
    return fail(tr("VTK could not use the OpenGL context"));
  }
  glOk_ = true;
  syncSize();
}

void VtkGlWidget::syncSize() {
  const qreal dpr = devicePixelRatioF();
  const int w = qMax(1, qRound(width() * dpr)), h = qMax(1, qRound(height() * dpr));
  // UpdateSize resizes the render window too, and keeps the interactor's
  // y flip (Qt: top-left origin, VTK: bottom-left) in step.
  vtk_->interactor->UpdateSize(w, h);
  const int* s = vtk_->window->GetSize();
  if (s[0] != w || s[1] != h) vtk_->window->SetSize(w, h);
}

void VtkGlWidget::resizeGL(int, int) { syncSize(); }

void VtkGlWidget::paintGL() {
  if (!glOk_) return;
  vtk_->inPaint = true;
  syncSize();
  vtkGenericOpenGLRenderWindow* win = vtk_->window;
  vtkOpenGLState* state = win->GetState();
  // VTK caches GL state; Qt changed it since the last frame. Record the
  // current state, render, and put Qt's state back afterwards.
  state->Reset();
  state->Push();
  vtk_->layers.render(win);
  state->Pop();

  // A render may have made another context current (e.g. a progress event
  // repainting another GL widget): come back before blitting.
  makeCurrent();
  const int w = win->GetSize()[0], h = win->GetSize()[1];
  state->Reset();
  state->Push();
  state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  unsigned int colour = GL_COLOR_ATTACHMENT0;
  state->vtkglDrawBuffers(1, &colour);
  state->vtkglViewport(0, 0, w, h);
  state->vtkglScissor(0, 0, w, h);
  win->BlitDisplayFramebuffer(0, 0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  // VTK's background has alpha 0; Qt composes the widget's framebuffer as
  // premultiplied RGBA, so force the alpha to opaque or the view is garbage.
  state->vtkglColorMask(false, false, false, true);
  state->vtkglClearColor(0, 0, 0, 1);
  state->vtkglClear(GL_COLOR_BUFFER_BIT);
  state->Pop();
  vtk_->inPaint = false;
}

QImage VtkGlWidget::grabImage() {
  // grabFramebuffer() initialises GL if needed and runs paintGL into the
  // widget's framebuffer, so the image is what the screen shows.
  QImage img = grabFramebuffer();
  if (!glOk_ || img.isNull()) return grab().toImage();
  return img;
}

void VtkGlWidget::setEventPosition(const QPointF& logical, Qt::KeyboardModifiers mods, int repeat) {
  const qreal dpr = devicePixelRatioF();
  syncSize();
  vtk_->interactor->SetEventInformationFlipY(qRound(logical.x() * dpr), qRound(logical.y() * dpr),
                                             (mods & Qt::ControlModifier) ? 1 : 0,
                                             (mods & Qt::ShiftModifier) ? 1 : 0, 0, repeat);
  vtk_->interactor->SetAltKey((mods & Qt::AltModifier) ? 1 : 0);
}

static unsigned long pressEventOf(Qt::MouseButton b) {
  switch (b) {
    case Qt::LeftButton: return vtkCommand::LeftButtonPressEvent;
    case Qt::MiddleButton: return vtkCommand::MiddleButtonPressEvent;
    case Qt::RightButton: return vtkCommand::RightButtonPressEvent;
    default: return vtkCommand::NoEvent;
  }
}

static unsigned long releaseEventOf(Qt::MouseButton b) {
  switch (b) {
    case Qt::LeftButton: return vtkCommand::LeftButtonReleaseEvent;
    case Qt::MiddleButton: return vtkCommand::MiddleButtonReleaseEvent;
    case Qt::RightButton: return vtkCommand::RightButtonReleaseEvent;
    default: return vtkCommand::NoEvent;
  }
}

void VtkGlWidget::mousePressEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton) {
    pressPos_ = e->position().toPoint();
    pressed_ = true;
  }
  const unsigned long ev = pressEventOf(e->button());
  if (ev == vtkCommand::NoEvent) return;
  setEventPosition(e->position(), e->modifiers());
  vtk_->interactor->InvokeEvent(ev, nullptr);
}

void VtkGlWidget::mouseDoubleClickEvent(QMouseEvent* e) {
  const unsigned long ev = pressEventOf(e->button());
  if (ev == vtkCommand::NoEvent) return;
  setEventPosition(e->position(), e->modifiers(), 1);  // VTK marks a double click by repeat
  vtk_->interactor->InvokeEvent(ev, nullptr);
}

void VtkGlWidget::mouseReleaseEvent(QMouseEvent* e) {
  const unsigned long ev = releaseEventOf(e->button());
  if (ev != vtkCommand::NoEvent) {
    setEventPosition(e->position(), e->modifiers());
    vtk_->interactor->InvokeEvent(ev, nullptr);
  }
  // A click is a press and release a few pixels apart at most; anything
  // longer was a camera drag and must not change the selection.
  if (e->button() == Qt::LeftButton && pressed_) {
    pressed_ = false;
    if ((e->position().toPoint() - pressPos_).manhattanLength() <= 4) emit clicked(pressPos_);
  }
}

void VtkGlWidget::mouseMoveEvent(QMouseEvent* e) {
  setEventPosition(e->position(), e->modifiers());
  vtk_->interactor->InvokeEvent(vtkCommand::MouseMoveEvent, nullptr);
}

void VtkGlWidget::wheelEvent(QWheelEvent* e) {
  setEventPosition(e->position(), e->modifiers());
  const QPoint d = e->angleDelta();
  // One VTK wheel event per 15 degree notch (touchpads send smaller steps).
  if (d.y() > 0) vtk_->interactor->InvokeEvent(vtkCommand::MouseWheelForwardEvent, nullptr);
  else if (d.y() < 0) vtk_->interactor->InvokeEvent(vtkCommand::MouseWheelBackwardEvent, nullptr);
  else if (d.x() > 0) vtk_->interactor->InvokeEvent(vtkCommand::MouseWheelLeftEvent, nullptr);
  else if (d.x() < 0) vtk_->interactor->InvokeEvent(vtkCommand::MouseWheelRightEvent, nullptr);
  e->accept();
}

void VtkGlWidget::keyPressEvent(QKeyEvent* e) {
  const QString text = e->text();
  const char ascii = text.size() == 1 && text[0].unicode() < 128 ? text[0].toLatin1() : 0;
  std::string sym = keySym(e->key()) ? keySym(e->key()) : std::string(ascii ? 1 : 0, ascii);
  vtkGenericRenderWindowInteractor* iren = vtk_->interactor;
  iren->SetKeyEventInformation((e->modifiers() & Qt::ControlModifier) ? 1 : 0,
                               (e->modifiers() & Qt::ShiftModifier) ? 1 : 0, ascii,
                               e->isAutoRepeat() ? 1 : 0, sym.empty() ? nullptr : sym.c_str());
  iren->SetAltKey((e->modifiers() & Qt::AltModifier) ? 1 : 0);
  iren->InvokeEvent(vtkCommand::KeyPressEvent, nullptr);
  if (ascii) iren->InvokeEvent(vtkCommand::CharEvent, nullptr);
}

void VtkGlWidget::keyReleaseEvent(QKeyEvent* e) {
  const QString text = e->text();
  const char ascii = text.size() == 1 && text[0].unicode() < 128 ? text[0].toLatin1() : 0;
  std::string sym = keySym(e->key()) ? keySym(e->key()) : std::string(ascii ? 1 : 0, ascii);
  vtk_->interactor->SetKeyEventInformation((e->modifiers() & Qt::ControlModifier) ? 1 : 0,
                                           (e->modifiers() & Qt::ShiftModifier) ? 1 : 0, ascii, 0,
                                           sym.empty() ? nullptr : sym.c_str());
  vtk_->interactor->InvokeEvent(vtkCommand::KeyReleaseEvent, nullptr);
}

void VtkGlWidget::enterEvent(QEnterEvent* e) {
  setEventPosition(e->position(), e->modifiers());
  vtk_->interactor->InvokeEvent(vtkCommand::EnterEvent, nullptr);
}

void VtkGlWidget::leaveEvent(QEvent* e) { vtk_->interactor->InvokeEvent(vtkCommand::LeaveEvent, nullptr); }

}  // namespace orchard::gui
