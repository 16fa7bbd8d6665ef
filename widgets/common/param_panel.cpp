#include "common/param_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "common/param_model.h"

namespace orchard::gui {

std::vector<ParamGroup> paramGroupsOf(const orchard::PipelineInterface& pipeline) {
  const orchard::ParamSet all = pipeline.defaultParams();
  std::vector<ParamGroup> groups;
  for (const orchard::StageInfo& stage : pipeline.stages()) {
    if (stage.keys.empty()) continue;
    ParamGroup g{QString::fromStdString(stage.label), {}};
    for (const auto& key : stage.keys) g.specs.push_back(all.spec(key));
    groups.push_back(std::move(g));
  }
  return groups;
}
namespace {

using orchard::ParamSpec;
using orchard::ParamType;

QString tooltipOf(const ParamSpec& s) {
  QString tip = QStringLiteral("<b>%1</b> (<code>%2</code>)<br>%3<br>Range: %4; default %5")
                    .arg(QString::fromStdString(s.label).toHtmlEscaped(),
                         QString::fromStdString(s.key),
                         QString::fromStdString(s.help).toHtmlEscaped(),
                         QString::fromStdString(s.rangeText()).toHtmlEscaped(),
                         QString::fromStdString(s.format(s.defaultValue)).toHtmlEscaped());
  return tip;
}

}  // namespace

int ParamPanel::sliderSteps(const ParamSpec& s) {
  const double span = s.maxValue - s.minValue;
  if (!(span > 0) || !(s.step > 0)) return 0;
  const double steps = std::round(span / s.step);
  return static_cast<int>(std::clamp(steps, 1.0, static_cast<double>(kMaxSliderSteps)));
}

double ParamPanel::sliderToValue(const ParamSpec& s, int position) {
  const int n = sliderSteps(s);
  if (n == 0) return s.minValue;
  double v = s.minValue + (s.maxValue - s.minValue) * position / n;
  // Snap to the spec's step grid so that a slider never produces a value the
  // spin box would display differently (and presets stay readable).
  if (s.step > 0) v = s.minValue + std::round((v - s.minValue) / s.step) * s.step;
  if (s.type == ParamType::Int) v = std::round(v);
  // Drop the binary noise of min + k * step (0.035000000000000003), which
  // would otherwise land in saved presets.
  const double scale = std::pow(10.0, decimalsFor(s));
  v = std::round(v * scale) / scale;
  return std::clamp(v, s.minValue, s.maxValue);
}

int ParamPanel::valueToSlider(const ParamSpec& s, double value) {
  const int n = sliderSteps(s);
  if (n == 0) return 0;
  const double t = (value - s.minValue) / (s.maxValue - s.minValue);
  return static_cast<int>(std::clamp(std::round(t * n), 0.0, static_cast<double>(n)));
}

int ParamPanel::decimalsFor(const ParamSpec& s) {
  // Enough decimals to show the step, the minimum and the default exactly
  // (0.0005 needs 4; 0.25 needs 2), capped where doubles stop being exact.
  int d = 0;
  for (double v : {s.step, s.minValue, s.defaultValue}) {
    int k = 0;
    while (k < 6 && std::abs(v * std::pow(10.0, k) - std::round(v * std::pow(10.0, k))) > 1e-6) ++k;
    d = std::max(d, k);
  }
  return d;
}

ParamPanel::ParamPanel(ParamModel* model, std::vector<ParamGroup> groups, QWidget* parent)
    : QWidget(parent), model_(model) {
  auto* top = new QVBoxLayout(this);

  auto* buttons = new QHBoxLayout;
  auto* load = new QPushButton(tr("Load preset…"), this);
  auto* save = new QPushButton(tr("Save preset…"), this);
  auto* resetAll = new QPushButton(tr("Reset all"), this);
  resetAll_ = resetAll;
  load->setToolTip(tr("Apply a preset JSON file (keys it omits keep their value), as --preset does"));
  save->setToolTip(tr("Write every value to a preset JSON file usable with the CLI's --preset"));
  resetAll->setToolTip(tr("Restore every parameter's default"));
  buttons->addWidget(load);
  buttons->addWidget(save);
  buttons->addStretch();
  buttons->addWidget(resetAll);
  top->addLayout(buttons);

  status_ = new QLabel(this);
  status_->setWordWrap(true);
  status_->setStyleSheet(QStringLiteral("color: #c03030"));
  status_->hide();
  top->addWidget(status_);

  filter_ = new QLineEdit(this);
  filter_->setPlaceholderText(tr("Filter parameters by name, key or help…"));
  filter_->setClearButtonEnabled(true);
  filter_->setObjectName(QStringLiteral("paramFilter"));
  top->addWidget(filter_);
  connect(filter_, &QLineEdit::textChanged, this, &ParamPanel::setFilter);

  // The groups scroll vertically only: every row fits the dock's width
  // (label above, slider and value below), so nothing hides to the right.
  auto* scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  auto* content = new QWidget(scroll);
  auto* column = new QVBoxLayout(content);
  for (const ParamGroup& g : groups) {
    QWidget* box = buildGroup(g);
    groupBoxes_.push_back({box, g});
    column->addWidget(box);
  }
  column->addStretch();
  scroll->setWidget(content);
  top->addWidget(scroll, 1);

  connect(load, &QPushButton::clicked, this, &ParamPanel::browseLoad);
  connect(save, &QPushButton::clicked, this, &ParamPanel::browseSave);
  connect(resetAll, &QPushButton::clicked, this, [this] {
    clearStatus();
    model_->resetAll();
  });
  connect(model_, &ParamModel::changed, this, &ParamPanel::sync);
  connect(model_, &ParamModel::baselineChanged, this, [this] {
    for (auto it = rows_.begin(); it != rows_.end(); ++it) sync(it.key());
  });
  connect(model_, &ParamModel::error, this, [this](const QString& message) {
    status_->setText(message);
    status_->show();
  });
}

QWidget* ParamPanel::buildGroup(const ParamGroup& group) {
  auto* box = new QGroupBox(group.label);
  auto* grid = new QGridLayout(box);
  grid->setColumnStretch(0, 1);  // the slider takes the room left
  int line = 0;
  for (const ParamSpec& s : group.specs) buildRow(grid, line++, s);
  return box;
}

void ParamPanel::buildRow(QGridLayout* grid, int line, const ParamSpec& s) {
  const QString key = QString::fromStdString(s.key);
  const QString tip = tooltipOf(s);
  const QString unit = s.unit.empty() ? QString() : QStringLiteral(" ") + QString::fromStdString(s.unit);
  Row row;
  row.spec = s;
  // Two lines per parameter: its name across the group, then the slider
  // (at least kMinSliderWidth wide), the value with its unit, and reset.
  row.label = new QLabel(QString::fromStdString(s.label));
  row.label->setToolTip(tip);
  row.label->setWordWrap(true);
  const int top = 2 * line, controls = 2 * line + 1;

  switch (s.type) {
    case ParamType::Real:
    case ParamType::Int: {
      row.slider = new QSlider(Qt::Horizontal);
      row.slider->setRange(0, sliderSteps(s));
      row.slider->setToolTip(tip);
      row.slider->setObjectName(key + QStringLiteral("_slider"));
      row.slider->setMinimumWidth(kMinSliderWidth);
      grid->addWidget(row.slider, controls, 0);
      // Dragging writes on every move (tracking on); the runner debounces.
      connect(row.slider, &QSlider::valueChanged, this,
              [this, key, s](int pos) { write(key, sliderToValue(s, pos)); });
      if (s.type == ParamType::Real) {
        auto* spin = new QDoubleSpinBox;
        spin->setDecimals(decimalsFor(s));
        spin->setRange(s.minValue, s.maxValue);
        spin->setSingleStep(s.step);
        spin->setSuffix(unit);
        spin->setKeyboardTracking(false);  // typing "150" must not run with 1 and 15 first
        connect(spin, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
                [this, key](double v) { write(key, v); });
        row.editor = spin;
      } else {
        auto* spin = new QSpinBox;
        spin->setRange(static_cast<int>(s.minValue), static_cast<int>(s.maxValue));
        spin->setSingleStep(std::max(1, static_cast<int>(s.step)));
        spin->setSuffix(unit);
        spin->setKeyboardTracking(false);
        connect(spin, qOverload<int>(&QSpinBox::valueChanged), this,
                [this, key](int v) { write(key, v); });
        row.editor = spin;
      }
      break;
    }
    case ParamType::Bool: {
      auto* check = new QCheckBox;
      connect(check, &QCheckBox::toggled, this, [this, key](bool on) { write(key, on ? 1.0 : 0.0); });
      row.editor = check;
      break;
    }
    case ParamType::Choice: {
      auto* combo = new QComboBox;
      for (const auto& c : s.choices) combo->addItem(QString::fromStdString(c));
      connect(combo, qOverload<int>(&QComboBox::currentIndexChanged), this,
              [this, key](int i) { write(key, i); });
      row.editor = combo;
      break;
    }
  }
  row.editor->setToolTip(tip);
  row.editor->setObjectName(key);
  // Bool and Choice have no slider: let their editor use the slider's column too.
  // Bool and Choice: on the name's line, which they complete.
  if (row.slider) {
    grid->addWidget(row.label, top, 0, 1, 3);
    grid->addWidget(row.editor, controls, 1);
  } else {
    grid->addWidget(row.label, top, 0);
    grid->addWidget(row.editor, top, 1);
  }

  auto* reset = new QToolButton;
  reset->setText(QStringLiteral("↺"));
  reset->setToolTip(tr("Reset to the default (%1)").arg(QString::fromStdString(s.format(s.defaultValue))));
  reset->setAutoRaise(true);
  connect(reset, &QToolButton::clicked, this, [this, key] {
    clearStatus();
    model_->reset(key);
  });
  row.reset = reset;
  grid->addWidget(reset, row.slider ? controls : top, 2);

  rows_.insert(key, row);
  sync(key);
}

void ParamPanel::write(const QString& key, double value) {
  clearStatus();
  // A refused value (unlikely: the controls enforce the range) snaps the
  // controls back to what the model holds, so they never show a value that
  // is not in effect.
  if (!model_->set(key, value)) sync(key);
}

void ParamPanel::sync(const QString& key) {
  auto it = rows_.find(key);
  if (it == rows_.end()) return;  // a parameter of a stage this panel does not show
  Row& row = *it;
  const double v = model_->value(key);
  if (row.slider) {
    const QSignalBlocker block(row.slider);
    row.slider->setValue(valueToSlider(row.spec, v));
  }
  {
    const QSignalBlocker block(row.editor);
    if (auto* d = qobject_cast<QDoubleSpinBox*>(row.editor))
      d->setValue(v);
    else if (auto* i = qobject_cast<QSpinBox*>(row.editor))
      i->setValue(static_cast<int>(std::llround(v)));
    else if (auto* c = qobject_cast<QCheckBox*>(row.editor))
      c->setChecked(v != 0.0);
    else if (auto* b = qobject_cast<QComboBox*>(row.editor))
      b->setCurrentIndex(static_cast<int>(std::llround(v)));
  }
  // Values changed from the preset (or the defaults) stand out, with a dot
  // and in bold, so a screenshot shows what differs from the starting point.
  const bool changed = model_->isChangedFromBaseline(key);
  QFont f = row.label->font();
  f.setBold(changed);
  row.label->setFont(f);
  const QString name = QString::fromStdString(row.spec.label);
  row.label->setText(changed ? QStringLiteral("● ") + name : name);
  row.label->setToolTip(changed ? tr("Changed from %1 (%2)<br>")
                                      .arg(model_->baselineName().toHtmlEscaped(),
                                           QString::fromStdString(row.spec.format(model_->baselineValue(key))))
                                          + tooltipOf(row.spec)
                                : tooltipOf(row.spec));
  row.reset->setEnabled(!model_->isDefault(key));
}

void ParamPanel::setFilter(const QString& text) {
  const QString t = text.trimmed();
  for (auto& [box, group] : groupBoxes_) {
    int shown = 0;
    for (const ParamSpec& s : group.specs) {
      const Row& row = rows_[QString::fromStdString(s.key)];
      const bool match = t.isEmpty() || QString::fromStdString(s.label).contains(t, Qt::CaseInsensitive) ||
                         QString::fromStdString(s.key).contains(t, Qt::CaseInsensitive) ||
                         QString::fromStdString(s.help).contains(t, Qt::CaseInsensitive);
      for (QWidget* w : {static_cast<QWidget*>(row.label), row.editor, static_cast<QWidget*>(row.slider),
                         static_cast<QWidget*>(row.reset)})
        if (w) w->setVisible(match);
      shown += match;
    }
    box->setVisible(shown > 0);
  }
}

bool ParamPanel::rowShown(const QString& key) const {
  auto it = rows_.find(key);
  return it != rows_.end() && !it->label->isHidden();
}

QWidget* ParamPanel::controlFor(const QString& key) const {
  auto it = rows_.find(key);
  return it == rows_.end() ? nullptr : it->editor;
}

QSlider* ParamPanel::sliderFor(const QString& key) const {
  auto it = rows_.find(key);
  return it == rows_.end() ? nullptr : it->slider;
}

QAbstractButton* ParamPanel::resetButtonFor(const QString& key) const {
  auto it = rows_.find(key);
  return it == rows_.end() ? nullptr : it->reset;
}

QString ParamPanel::lastError() const { return status_->text(); }

void ParamPanel::clearStatus() {
  status_->clear();
  status_->hide();
}

bool ParamPanel::loadPresetFrom(const QString& path) {
  clearStatus();
  return model_->loadPreset(path);
}

bool ParamPanel::savePresetTo(const QString& path) {
  clearStatus();
  return model_->savePreset(path);
}

void ParamPanel::browseLoad() {
  const QString path = QFileDialog::getOpenFileName(this, tr("Load preset"), QString(),
                                                    tr("Presets (*.json);;All files (*)"));
  if (!path.isEmpty()) loadPresetFrom(path);
}

void ParamPanel::browseSave() {
  QString path = QFileDialog::getSaveFileName(this, tr("Save preset"), QString(),
                                              tr("Presets (*.json);;All files (*)"));
  if (path.isEmpty()) return;
  if (!path.endsWith(QStringLiteral(".json"), Qt::CaseInsensitive)) path += QStringLiteral(".json");
  savePresetTo(path);
}

}  // namespace orchard::gui
