// The parameter panel is generated from the trunk pipeline's specs and never
// holds values itself: it writes to ParamModel and mirrors it.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QGroupBox>
#include <QSignalSpy>
#include <QLabel>
#include <QScrollArea>
#include <QScrollBar>
#include <QSlider>
#include <QTest>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QAbstractButton>
#include <cmath>
#include <set>

#include "framework/params.h"
#include "common/param_model.h"
#include "common/param_panel.h"
#include "registry/pipelines.h"
#include "trunks/trunk_pipeline.h"

using namespace orchard;
using orchard::gui::ParamModel;
using orchard::gui::ParamPanel;

namespace {

// Works with gtest_main or with a main that already made a QApplication.
using orchard::gui::testing::ensureApp;

class ParamPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ensureApp();
    model = std::make_unique<ParamModel>(trunks::trunkPipeline().defaultParams(), "trunks");
    panel = std::make_unique<ParamPanel>(model.get(), gui::paramGroupsOf(pipelineById("trunks")));
  }
  std::unique_ptr<ParamModel> model;
  std::unique_ptr<ParamPanel> panel;
};

}  // namespace

TEST_F(ParamPanelTest, BuildsExactlyOneControlPerParameterWithItsTypeAndRange) {
  const ParamSpecList& specs = trunks::trunkPipeline().paramSpecs();
  ASSERT_GT(specs.size(), 20u);
  EXPECT_EQ(panel->controlCount(), static_cast<int>(specs.size()));
  std::set<QWidget*> seen;
  int numeric = 0;
  for (const ParamSpec& s : specs) {
    const QString key = QString::fromStdString(s.key);
    SCOPED_TRACE(s.key);
    QWidget* w = panel->controlFor(key);
    ASSERT_NE(w, nullptr);
    EXPECT_TRUE(seen.insert(w).second) << "control shared between parameters";
    EXPECT_FALSE(w->toolTip().isEmpty());
    switch (s.type) {
      case ParamType::Real: {
        auto* spin = qobject_cast<QDoubleSpinBox*>(w);
        ASSERT_NE(spin, nullptr);
        EXPECT_DOUBLE_EQ(spin->minimum(), s.minValue);
        EXPECT_DOUBLE_EQ(spin->maximum(), s.maxValue);
        EXPECT_DOUBLE_EQ(spin->singleStep(), s.step);
        EXPECT_NEAR(spin->value(), s.defaultValue, 1e-9);
        if (!s.unit.empty()) {
          EXPECT_TRUE(spin->suffix().contains(QString::fromStdString(s.unit)));
        }
        // The step must be representable at the chosen decimals (0.0005 needs 4).
        EXPECT_NEAR(std::round(s.step * std::pow(10, spin->decimals())) / std::pow(10, spin->decimals()), s.step, 1e-12);
        ASSERT_NE(panel->sliderFor(key), nullptr);
        ++numeric;
        break;
      }
      case ParamType::Int: {
        auto* spin = qobject_cast<QSpinBox*>(w);
        ASSERT_NE(spin, nullptr);
        EXPECT_EQ(spin->minimum(), static_cast<int>(s.minValue));
        EXPECT_EQ(spin->maximum(), static_cast<int>(s.maxValue));
        EXPECT_EQ(spin->value(), static_cast<int>(s.defaultValue));
        ASSERT_NE(panel->sliderFor(key), nullptr);
        ++numeric;
        break;
      }
      case ParamType::Bool: {
        auto* check = qobject_cast<QCheckBox*>(w);
        ASSERT_NE(check, nullptr);
        EXPECT_EQ(check->isChecked(), s.defaultValue != 0);
        EXPECT_EQ(panel->sliderFor(key), nullptr);
        break;
      }
      case ParamType::Choice: {
        auto* combo = qobject_cast<QComboBox*>(w);
        ASSERT_NE(combo, nullptr);
        ASSERT_EQ(combo->count(), static_cast<int>(s.choices.size()));
        for (int i = 0; i < combo->count(); ++i)
          EXPECT_EQ(combo->itemText(i).toStdString(), s.choices[static_cast<std::size_t>(i)]);
        EXPECT_EQ(combo->currentIndex(), static_cast<int>(s.defaultValue));
        break;
      }
    }
  }
  // Nothing else in the panel edits a value: exactly one editor per spec.
  const auto editors = panel->findChildren<QDoubleSpinBox*>().size() + panel->findChildren<QSpinBox*>().size() +
                       panel->findChildren<QCheckBox*>().size() + panel->findChildren<QComboBox*>().size();
  EXPECT_EQ(static_cast<std::size_t>(editors), specs.size());
  EXPECT_EQ(panel->findChildren<QSlider*>().size(), numeric);
  // One group per stage with parameters.
  int stagesWithParams = 0;
  for (const auto& st : trunks::trunkPipeline().stages()) stagesWithParams += st.params.empty() ? 0 : 1;
  EXPECT_EQ(panel->findChildren<QGroupBox*>().size(), stagesWithParams);
  EXPECT_EQ(panel->controlFor("no_such_key"), nullptr);
}

TEST_F(ParamPanelTest, ControlsWriteToTheModel) {
  QSignalSpy changed(model.get(), &ParamModel::changed);
  qobject_cast<QDoubleSpinBox*>(panel->controlFor("t_o"))->setValue(150);
  EXPECT_DOUBLE_EQ(model->value("t_o"), 150);
  ASSERT_EQ(changed.count(), 1);
  EXPECT_EQ(changed.at(0).at(0).toString(), QString("t_o"));

  qobject_cast<QSpinBox*>(panel->controlFor("k_o"))->setValue(15);
  EXPECT_EQ(model->params().integer("k_o"), 15);

  qobject_cast<QCheckBox*>(panel->controlFor("fov_wall"))->setChecked(false);
  EXPECT_FALSE(model->params().flag("fov_wall"));

  qobject_cast<QComboBox*>(panel->controlFor("position"))->setCurrentIndex(0);
  EXPECT_EQ(model->params().choice("position"), "shadow_edge");

  // A slider writes its snapped value, and the spin box follows it.
  const ParamSpec& spec = model->params().spec("hole_angle");
  QSlider* slider = panel->sliderFor("hole_angle");
  slider->setValue(slider->maximum() / 4);
  const double expected = ParamPanel::sliderToValue(spec, slider->maximum() / 4);
  EXPECT_NEAR(model->value("hole_angle"), expected, 1e-12);
  EXPECT_NEAR(qobject_cast<QDoubleSpinBox*>(panel->controlFor("hole_angle"))->value(), expected, 1e-9);
}

TEST_F(ParamPanelTest, ModelChangesShowInTheControlsWithoutEchoing) {
  QSignalSpy changed(model.get(), &ParamModel::changed);
  ASSERT_TRUE(model->set("t_o", 300));
  ASSERT_TRUE(model->set("k_o", 21));
  ASSERT_TRUE(model->set("ransac_refit", 0));
  ASSERT_TRUE(model->set("density_points", 0));
  EXPECT_DOUBLE_EQ(qobject_cast<QDoubleSpinBox*>(panel->controlFor("t_o"))->value(), 300);
  EXPECT_EQ(panel->sliderFor("t_o")->value(), ParamPanel::valueToSlider(model->params().spec("t_o"), 300));
  EXPECT_EQ(qobject_cast<QSpinBox*>(panel->controlFor("k_o"))->value(), 21);
  EXPECT_FALSE(qobject_cast<QCheckBox*>(panel->controlFor("ransac_refit"))->isChecked());
  EXPECT_EQ(qobject_cast<QComboBox*>(panel->controlFor("density_points"))->currentIndex(), 0);
  // Syncing the controls must not write back (signals blocked): one change per set.
  EXPECT_EQ(changed.count(), 4);
  EXPECT_TRUE(panel->resetButtonFor("t_o")->isEnabled());
  EXPECT_FALSE(panel->resetButtonFor("mu_n")->isEnabled());
}

TEST_F(ParamPanelTest, OutOfRangeValueIsRefusedAndKept) {
  QSignalSpy errors(model.get(), &ParamModel::error);
  QSignalSpy changed(model.get(), &ParamModel::changed);
  EXPECT_FALSE(model->set("t_o", -5));
  EXPECT_FALSE(model->set("levels", 9));
  EXPECT_FALSE(model->set("no_such_key", 1));
  EXPECT_DOUBLE_EQ(model->value("t_o"), 200);
  EXPECT_EQ(model->params().integer("levels"), 2);
  EXPECT_EQ(errors.count(), 3);
  EXPECT_EQ(changed.count(), 0);
  EXPECT_TRUE(errors.at(0).at(0).toString().contains("t_o"));
  EXPECT_FALSE(panel->lastError().isEmpty());
  EXPECT_DOUBLE_EQ(qobject_cast<QDoubleSpinBox*>(panel->controlFor("t_o"))->value(), 200);
}

TEST_F(ParamPanelTest, ResetButtonsRestoreDefaults) {
  model->set("t_o", 300);
  model->set("mu_n", 0.1);
  panel->resetButtonFor("t_o")->click();
  EXPECT_DOUBLE_EQ(model->value("t_o"), 200);
  EXPECT_DOUBLE_EQ(model->value("mu_n"), 0.1);
  panel->resetAllButton()->click();
  EXPECT_DOUBLE_EQ(model->value("mu_n"), 0.05);
  EXPECT_NEAR(qobject_cast<QDoubleSpinBox*>(panel->controlFor("mu_n"))->value(), 0.05, 1e-12);
}

TEST_F(ParamPanelTest, PresetsRoundTripInTheCliFormatAndBadOnesChangeNothing) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString path = dir.filePath("mine.json");
  model->set("t_o", 333);
  model->set("k_o", 15);
  ASSERT_TRUE(panel->savePresetTo(path));
  // The CLI's own loader reads it.
  ParamSet cli = trunks::trunkPipeline().defaultParams();
  cli.loadPreset(path.toStdString());
  EXPECT_DOUBLE_EQ(cli.value("t_o"), 333);

  panel->resetAllButton()->click();
  QSignalSpy changed(model.get(), &ParamModel::changed);
  ASSERT_TRUE(panel->loadPresetFrom(path));
  EXPECT_DOUBLE_EQ(model->value("t_o"), 333);
  EXPECT_EQ(qobject_cast<QSpinBox*>(panel->controlFor("k_o"))->value(), 15);
  EXPECT_EQ(changed.count(), 2);  // only the keys that differ

  const QString bad = dir.filePath("bad.json");
  QFile f(bad);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write(R"({"pipeline": "trunks", "params": {"k_o": 5, "t_o": -1}})");
  f.close();
  QSignalSpy errors(model.get(), &ParamModel::error);
  EXPECT_FALSE(panel->loadPresetFrom(bad));
  EXPECT_EQ(errors.count(), 1);
  EXPECT_EQ(model->params().integer("k_o"), 15);  // not half-applied
  EXPECT_FALSE(panel->lastError().isEmpty());
  EXPECT_FALSE(panel->loadPresetFrom(dir.filePath("missing.json")));
}

// At the window's default dock width (440 px) every row fits: no horizontal
// scrolling, each slider at least 120 px, each value box fully inside.
TEST_F(ParamPanelTest, ReadableAtTheDefaultDockWidth) {
  panel->resize(440, 900);
  panel->show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(panel.get()));
  QTest::qWait(50);
  auto* scroll = panel->findChild<QScrollArea*>();
  ASSERT_NE(scroll, nullptr);
  EXPECT_FALSE(scroll->horizontalScrollBar()->isVisible());
  const int right = scroll->viewport()->mapTo(panel.get(), QPoint(scroll->viewport()->width(), 0)).x();
  for (const ParamSpec& s : trunks::trunkPipeline().paramSpecs()) {
    const QString key = QString::fromStdString(s.key);
    SCOPED_TRACE(s.key);
    if (QSlider* slider = panel->sliderFor(key)) {
      EXPECT_GE(slider->width(), ParamPanel::kMinSliderWidth);
    }
    QWidget* editor = panel->controlFor(key);
    EXPECT_LE(editor->mapTo(panel.get(), QPoint(editor->width(), 0)).x(), right) << "clipped on the right";
    EXPECT_LE(panel->resetButtonFor(key)->mapTo(panel.get(), QPoint(panel->resetButtonFor(key)->width(), 0)).x(), right);
  }
}

TEST_F(ParamPanelTest, TheFilterShowsMatchingParametersOnly) {
  panel->show();
  panel->setFilter("ransac");
  int shown = 0;
  for (const ParamSpec& s : trunks::trunkPipeline().paramSpecs()) {
    const QString key = QString::fromStdString(s.key);
    const bool match = QString::fromStdString(s.label + " " + s.key + " " + s.help).contains("ransac", Qt::CaseInsensitive);
    EXPECT_EQ(panel->rowShown(key), match) << s.key;
    shown += panel->rowShown(key);
  }
  EXPECT_GE(shown, 3);
  EXPECT_LT(shown, panel->controlCount());
  // A group with no match is hidden as a whole.
  int hiddenGroups = 0;
  for (QGroupBox* g : panel->findChildren<QGroupBox*>()) hiddenGroups += g->isHidden();
  EXPECT_GT(hiddenGroups, 0);
  panel->setFilter("");
  for (const ParamSpec& s : trunks::trunkPipeline().paramSpecs()) EXPECT_TRUE(panel->rowShown(QString::fromStdString(s.key)));
}

// A value changed from the loaded preset is marked; the preset's own values
// (even where they differ from the defaults) are not.
TEST_F(ParamPanelTest, ValuesChangedFromThePresetAreMarked) {
  QTemporaryDir dir;
  const QString preset = dir.filePath("p.json");
  QFile f(preset);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write(R"({"pipeline": "trunks", "params": {"t_o": 250}})");
  f.close();
  auto* label = [&] {
    for (QLabel* l : panel->findChildren<QLabel*>())
      if (l->text().endsWith("T_O - occupancy threshold")) return l;
    return static_cast<QLabel*>(nullptr);
  }();
  ASSERT_NE(label, nullptr);
  ASSERT_TRUE(panel->loadPresetFrom(preset));
  EXPECT_EQ(model->value("t_o"), 250);
  EXPECT_FALSE(label->text().startsWith("●")) << label->text().toStdString();
  ASSERT_TRUE(model->set("t_o", 300));
  EXPECT_TRUE(label->text().startsWith("●"));
  EXPECT_TRUE(label->toolTip().contains("p.json"));
  ASSERT_TRUE(model->set("t_o", 250));
  EXPECT_FALSE(label->text().startsWith("●"));
}
