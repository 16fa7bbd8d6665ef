// A pipeline registered in the core only (the tests' toy, tests/core/toy) gets
// the GUI's generated parameter panel with no change outside its own files:
// sliders from its descriptions, edits that validate and undo, presets under
// its id.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QDoubleSpinBox>
#include <QSlider>
#include <QTemporaryDir>
#include <QUndoStack>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/param_model.h"
#include "common/param_panel.h"
#include "core/toy/toy_pipeline.h"
#include "registry/pipelines.h"

using namespace orchard;
using namespace orchard::gui;

TEST(RegisteredPipeline, ItsParameterPanelIsGeneratedFromItsDescriptions) {
  orchard::gui::testing::ensureApp();
  toy::registerToyPipeline();
  const PipelineInterface& toy = pipelineById("toy");
  const auto groups = paramGroupsOf(toy);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].label, "1: Keep large values");

  QUndoStack undo;
  ParamModel model(toy.defaultParams(), QString::fromStdString(toy.id()));
  model.setUndoStack(&undo);
  ParamPanel panel(&model, groups);
  ASSERT_EQ(panel.controlCount(), 1);
  QSlider* slider = panel.sliderFor("threshold");
  auto* spin = qobject_cast<QDoubleSpinBox*>(panel.controlFor("threshold"));
  ASSERT_NE(slider, nullptr);
  ASSERT_NE(spin, nullptr);
  EXPECT_DOUBLE_EQ(spin->minimum(), 0);
  EXPECT_DOUBLE_EQ(spin->maximum(), 10);

  // The user drags the slider to its end: the model follows, one undo step.
  slider->setValue(slider->maximum());
  EXPECT_DOUBLE_EQ(model.value("threshold"), 10);
  EXPECT_EQ(undo.count(), 1);
  undo.undo();
  EXPECT_DOUBLE_EQ(model.value("threshold"), 0.5);
  EXPECT_DOUBLE_EQ(spin->value(), 0.5);
  EXPECT_FALSE(model.set("threshold", 11)) << "outside its described range";

  // Presets are written and read under the pipeline's id.
  QTemporaryDir dir;
  const QString preset = dir.filePath("toy.json");
  model.set("threshold", 2.5);
  ASSERT_TRUE(panel.savePresetTo(preset));
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(preset.toStdString()))["pipeline"], "toy");
  model.set("threshold", 1);
  ASSERT_TRUE(panel.loadPresetFrom(preset));
  EXPECT_DOUBLE_EQ(model.value("threshold"), 2.5);
}
