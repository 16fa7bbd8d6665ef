#pragma once
// Whether the views keep the user's camera and zoom when the next frame of
// a sequence opens (View > Keep the view between frames), or fit each new
// frame (the default: a frame from elsewhere must not open off screen).
// One switch for the whole window and every pipeline; GUI thread only.
namespace orchard::gui {

bool keepViewsAcrossFrames();
void setKeepViewsAcrossFrames(bool keep);

}  // namespace orchard::gui
