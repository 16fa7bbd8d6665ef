#pragma once
// Two-pass drawing of a VTK scene whose base (a large point cloud) changes
// rarely and whose overlays (detection and truth markers) change with every
// parameter move. The base is drawn alone and its image kept; a later paint
// that changes neither the camera, the size nor the base (invalidate())
// copies that image back and draws only the overlays over it. Under a
// software rasteriser (Mesa's llvmpipe, the only GL under Xvfb) 777,600
// points cost about 85 ms a paint and the copy about 1 ms, so a threshold
// change repaints in a few milliseconds instead of re-drawing the cloud.
//
// The overlays are always drawn over the base (they depth-test among
// themselves only), in both passes alike, so a reused paint is the same
// image as a full one. VTK headers stay out of this header.
#include <functional>
#include <memory>

class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

namespace orchard::gui {

class VtkLayerCache {
 public:
  // Shows the props of the base, of the overlays, or of both.
  using ShowLayers = std::function<void(bool base, bool overlays)>;

  VtkLayerCache();
  ~VtkLayerCache();

  // The renderer both layers live in (its camera decides when the base's
  // image is stale) and how to show each layer. Without it render() is one
  // plain render.
  void setLayers(vtkRenderer* renderer, ShowLayers show);
  // The base changed (its points, colours, point size): the next paint draws it.
  void invalidate() { valid_ = false; }

  // Renders the window's scene, both layers, into its render framebuffer.
  // The window's context must be current.
  void render(vtkGenericOpenGLRenderWindow* window);
  // Frees the kept image; the context must be current.
  void release(vtkGenericOpenGLRenderWindow* window);

  int basePasses() const { return basePasses_; }      // paints that drew the base
  int reusedPasses() const { return reusedPasses_; }  // paints that copied it back

 private:
  struct Gl;  // the kept image's framebuffer
  std::unique_ptr<Gl> gl_;
  vtkRenderer* renderer_ = nullptr;
  ShowLayers show_;
  bool valid_ = false;
  unsigned long cameraTime_ = 0;
  int basePasses_ = 0, reusedPasses_ = 0;
};

}  // namespace orchard::gui
