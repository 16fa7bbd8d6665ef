#include "common/vtk_layer_cache.h"

// Qt's GL header provides the GL enums; the calls go through vtkOpenGLState
// so that VTK's state cache stays right.
#include <QOpenGLContext>

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>

namespace orchard::gui {

struct VtkLayerCache::Gl {
  vtkNew<vtkOpenGLFramebufferObject> image;  // colour only: overlays go on top
  int width = 0, height = 0;
};

VtkLayerCache::VtkLayerCache() = default;
VtkLayerCache::~VtkLayerCache() = default;

void VtkLayerCache::setLayers(vtkRenderer* renderer, ShowLayers show) {
  renderer_ = renderer;
  show_ = std::move(show);
  valid_ = false;
}

namespace {

// Copies the colour of one framebuffer into another of the same size.
void copyColour(vtkOpenGLState* state, unsigned int from, unsigned int to, int w, int h) {
  state->PushFramebufferBindings();
  state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, from);
  state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
  state->vtkglReadBuffer(GL_COLOR_ATTACHMENT0);
  unsigned int colour = GL_COLOR_ATTACHMENT0;
  state->vtkglDrawBuffers(1, &colour);
  state->vtkglBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  state->PopFramebufferBindings();
}

}  // namespace

void VtkLayerCache::render(vtkGenericOpenGLRenderWindow* win) {
  if (!renderer_ || !show_) {
    win->Render();
    return;
  }
  const int w = win->GetSize()[0], h = win->GetSize()[1];
  vtkCamera* camera = renderer_->GetActiveCamera();
  vtkOpenGLState* state = win->GetState();
  const bool reuse = valid_ && gl_ && gl_->width == w && gl_->height == h && camera->GetMTime() == cameraTime_;
  if (!reuse) {
    if (!gl_) {
      gl_ = std::make_unique<Gl>();
      gl_->image->SetContext(win);
    }
    if (gl_->width != w || gl_->height != h) {
      gl_->image->ReleaseGraphicsResources(win);
      gl_->image->SetContext(win);
      gl_->width = gl_->height = 0;
      state->PushFramebufferBindings();
      const bool made = gl_->image->PopulateFramebuffer(w, h, true, 1, VTK_UNSIGNED_CHAR, false, 0, 0);
      state->PopFramebufferBindings();
      if (!made) {
        // No framebuffer for the image (a driver's limit): paint as one
        // plain render, as without layers.
        show_(true, true);
        win->Render();
        return;
      }
      gl_->width = w;
      gl_->height = h;
    }
    show_(true, false);
    win->Render();
    copyColour(state, win->GetRenderFramebuffer()->GetFBOIndex(), gl_->image->GetFBOIndex(), w, h);
    valid_ = true;
    cameraTime_ = camera->GetMTime();
    ++basePasses_;
  } else {
    copyColour(state, gl_->image->GetFBOIndex(), win->GetRenderFramebuffer()->GetFBOIndex(), w, h);
    ++reusedPasses_;
  }
  // The overlays over the base's colour, with a depth buffer of their own.
  show_(false, true);
  const bool preserved = renderer_->GetPreserveColorBuffer();
  renderer_->PreserveColorBufferOn();
  win->Render();
  renderer_->SetPreserveColorBuffer(preserved);
  show_(true, true);
}

void VtkLayerCache::release(vtkGenericOpenGLRenderWindow* win) {
  if (gl_) gl_->image->ReleaseGraphicsResources(win);
  gl_.reset();
  valid_ = false;
}

}  // namespace orchard::gui
