#pragma once
// A session file (core/annotation/session.h) from and into the GUI: the frame
// list, the active workbench's parameters and its view state. The window
// calls these; they live here so they are tested without a window.
#include "annotation/session.h"

namespace orchard::gui {

class FrameList;
class PipelineWorkbench;

// Commits the workbench's annotations (their sidecars are part of the
// session) and describes the rest. Throws orchard::Error when a commit fails.
orchard::Session captureSession(PipelineWorkbench& workbench, const FrameList& frames);
// Applies parameters (one undoable step) and view state, then replaces the
// frames and selects the session's current one (which loads it).
// Throws orchard::Error when the session is for another pipeline or its
// parameters do not apply.
void applySession(const orchard::Session& session, PipelineWorkbench& workbench, FrameList& frames);

}  // namespace orchard::gui
