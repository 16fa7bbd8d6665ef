// "View it as a sensor" in the trunk workbench: a cloud that is not what one
// sensor at its origin saw (a plot scan, a map; synth/viewpoint_check.h)
// gets a bar over the views that says so and offers to re-observe it from a
// pose; the view made joins the frame list (PipelineWorkbench::frameCreated).
#include <QFrame>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>

#include "common/annotation_document.h"
#include "synth/viewpoint_check.h"
#include "trunks/reobserve_dialog.h"
#include "trunks/trunk_workbench.h"

namespace orchard::gui {

QWidget* TrunkWorkbench::makeViewBar() {
  viewBar_ = new QFrame;
  viewBar_->setObjectName("notSingleViewBar");
  viewBar_->setStyleSheet("#notSingleViewBar { background: #5a4a12; } #notSingleViewBar QLabel { color: white; }");
  auto* row = new QHBoxLayout(viewBar_);
  row->setContentsMargins(8, 4, 8, 4);
  viewBarText_ = new QLabel;
  viewBarText_->setWordWrap(true);
  auto* button = new QPushButton(tr("View it as a sensor…"));
  button->setObjectName("viewAsSensorButton");
  row->addWidget(viewBarText_, 1);
  row->addWidget(button);
  connect(button, &QPushButton::clicked, this, [this] { openReobserveDialog(); });
  viewBar_->hide();
  return viewBar_;
}

void TrunkWorkbench::checkViewpointOf(const LoadedFrame& f) {
  if (f.cloud && f.cloud == cloudShown_) return;  // the same cloud again: the same verdict, the bar as it is
  cloudShown_ = f.cloud;
  const orchard::ViewpointCheck c = f.cloud ? orchard::checkViewpoint(*f.cloud) : orchard::ViewpointCheck{};
  viewBar_->setVisible(!c.singleView);
  if (c.singleView) return;
  viewBarText_->setText(tr("This cloud does not look like one sensor's view: %1. The detector assumes a sensor at the "
                           "origin; pick a pose to see the scan as a sensor would.")
                            .arg(QString::fromStdString(c.reason)));
  emit notice(tr("%1 is not one sensor's view: \"View it as a sensor…\" re-observes it from a pose").arg(f.path));
}

ReobserveDialog* TrunkWorkbench::openReobserveDialog() {
  if (!cloudShown_) return nullptr;
  if (!reobserve_) {
    reobserve_ = new ReobserveDialog(views_->window());
    connect(reobserve_, &ReobserveDialog::created, this, &PipelineWorkbench::frameCreated);
    connect(reobserve_, &ReobserveDialog::failed, this, &PipelineWorkbench::failed);
  }
  // The scan's sidecar is its tree map, in the scan's own x, y.
  reobserve_->setScan(framePath_, cloudShown_, doc_->groundTruth());
  reobserve_->show();
  reobserve_->raise();
  return reobserve_;
}

}  // namespace orchard::gui
