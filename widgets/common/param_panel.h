#pragma once
// Parameter controls generated from the pipeline's ParamSpecs, one group per
// stage. Nothing is placed per parameter by hand: a new spec in a stage's file
// appears here with its range, step, unit and help.
#include <QHash>
#include <QString>
#include <QWidget>
#include <vector>

#include "framework/params.h"
#include "framework/pipeline_interface.h"

class QAbstractButton;
class QGridLayout;
class QLabel;
class QLineEdit;
class QSlider;

namespace orchard::gui {

class ParamModel;

struct ParamGroup {
  QString label;  // the stage's label, e.g. "4: Polar images"
  orchard::ParamSpecList specs;
};

// One group per stage that has parameters, in pipeline order.
std::vector<ParamGroup> paramGroupsOf(const orchard::PipelineInterface& pipeline);

class ParamPanel : public QWidget {
  Q_OBJECT

 public:
  // Every key in `groups` must exist in the model's ParamSet.
  ParamPanel(ParamModel* model, std::vector<ParamGroup> groups, QWidget* parent = nullptr);

  // The value editor of a parameter: QDoubleSpinBox (Real), QSpinBox (Int),
  // QCheckBox (Bool) or QComboBox (Choice); nullptr for unknown keys.
  QWidget* controlFor(const QString& key) const;
  QSlider* sliderFor(const QString& key) const;  // Real and Int only
  QAbstractButton* resetButtonFor(const QString& key) const;
  QAbstractButton* resetAllButton() const { return resetAll_; }
  int controlCount() const { return static_cast<int>(rows_.size()); }
  QString lastError() const;
  // Shows only the parameters whose label, key or help contains `text`
  // (case-insensitive), and only the groups that keep one; empty: all.
  void setFilter(const QString& text);
  bool rowShown(const QString& key) const;  // not hidden by the filter
  static constexpr int kMinSliderWidth = 120;  // shown under the buttons; empty when the last action succeeded

  // What the Load/Save buttons do after their file dialog; tests call these.
  bool loadPresetFrom(const QString& path);
  bool savePresetTo(const QString& path);

  // Slider positions <-> values (a slider has at most kMaxSliderSteps positions;
  // the spin box keeps the spec's full resolution).
  static constexpr int kMaxSliderSteps = 10000;
  static int sliderSteps(const orchard::ParamSpec& spec);
  static double sliderToValue(const orchard::ParamSpec& spec, int position);
  static int valueToSlider(const orchard::ParamSpec& spec, double value);
  static int decimalsFor(const orchard::ParamSpec& spec);

 private:
  struct Row {
    orchard::ParamSpec spec;
    QWidget* editor = nullptr;
    QSlider* slider = nullptr;
    QAbstractButton* reset = nullptr;
    QLabel* label = nullptr;
  };

  QWidget* buildGroup(const ParamGroup& group);
  void buildRow(QGridLayout* grid, int line, const orchard::ParamSpec& spec);
  void write(const QString& key, double value);  // control -> model
  void sync(const QString& key);                  // model -> controls, signals blocked
  void clearStatus();
  void browseLoad();
  void browseSave();

  ParamModel* model_;
  QHash<QString, Row> rows_;
  QAbstractButton* resetAll_ = nullptr;
  QLabel* status_ = nullptr;
  QLineEdit* filter_ = nullptr;
  std::vector<std::pair<QWidget*, ParamGroup>> groupBoxes_;
};

}  // namespace orchard::gui
