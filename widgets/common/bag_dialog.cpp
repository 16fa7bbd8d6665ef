#include "common/bag_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "framework/errors.h"
#include "io/bag/bag_frames.h"

namespace orchard::gui {

namespace {
bool isFrameType(const std::string& type) {
  const auto k = orchard::bag::kindOfType(type);
  return k == orchard::bag::MsgKind::PointCloud2 || k == orchard::bag::MsgKind::Image ||
         k == orchard::bag::MsgKind::CompressedImage;
}
bool isImageType(const std::string& type) {
  const auto k = orchard::bag::kindOfType(type);
  return k == orchard::bag::MsgKind::Image || k == orchard::bag::MsgKind::CompressedImage;
}
}  // namespace

BagDialog::BagDialog(const QString& bagPath, QWidget* parent) : QDialog(parent), bag_(bagPath) {
  setWindowTitle(tr("Open a recording: %1").arg(bagPath));
  summary_ = std::make_unique<orchard::bag::BagSummary>(orchard::bag::summarizeBag(bagPath.toStdString()));
  damage_ = QString::fromStdString(summary_->damage);

  auto* layout = new QVBoxLayout(this);
  auto* head = new QLabel(tr("%1 — %2").arg(bagPath, QString::fromStdString(summary_->format)), this);
  head->setWordWrap(true);
  layout->addWidget(head);
  topics_ = new QTableWidget(0, 4, this);
  topics_->setObjectName("bagTopics");
  topics_->setHorizontalHeaderLabels({tr("Topic"), tr("Type"), tr("Messages"), tr("Span (s)")});
  topics_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  topics_->verticalHeader()->hide();
  topics_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  topics_->setSelectionBehavior(QAbstractItemView::SelectRows);
  layout->addWidget(topics_);

  auto* form = new QFormLayout;
  topic_ = new QComboBox(this);
  topic_->setObjectName("bagTopic");
  pair_ = new QComboBox(this);
  pair_->setObjectName("bagPairTopic");
  every_ = new QSpinBox(this);
  every_->setRange(1, 1000000);
  every_->setPrefix(tr("every "));
  every_->setSuffix(tr(" message(s)"));
  from_ = new QDoubleSpinBox(this);
  to_ = new QDoubleSpinBox(this);
  for (QDoubleSpinBox* s : {from_, to_}) {
    s->setRange(-1, 1e9);
    s->setDecimals(3);
    s->setSuffix(" s");
    s->setSpecialValueText(tr("open"));  // -1: no bound
    s->setValue(-1);
  }
  form->addRow(tr("Frames from"), topic_);
  form->addRow(tr("Paired by stamp with"), pair_);
  form->addRow(tr("Take"), every_);
  form->addRow(tr("From (after the first message)"), from_);
  form->addRow(tr("To"), to_);
  layout->addLayout(form);
  result_ = new QLabel(this);
  result_->setObjectName("bagResult");
  result_->setWordWrap(true);
  layout->addWidget(result_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Open | QDialogButtonBox::Cancel, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);

  openButton_ = buttons->button(QDialogButtonBox::Open);
  fillTopics();
  const auto changed = [this] { update(); };
  connect(topic_, &QComboBox::currentIndexChanged, this, changed);
  connect(pair_, &QComboBox::currentIndexChanged, this, changed);
  connect(every_, &QSpinBox::valueChanged, this, changed);
  connect(from_, &QDoubleSpinBox::valueChanged, this, changed);
  connect(to_, &QDoubleSpinBox::valueChanged, this, changed);
  update();
}

BagDialog::~BagDialog() = default;

void BagDialog::fillTopics() {
  topics_->setRowCount(static_cast<int>(summary_->topics.size()));
  int row = 0;
  for (const auto& t : summary_->topics) {
    topics_->setItem(row, 0, new QTableWidgetItem(QString::fromStdString(t.info.name)));
    topics_->setItem(row, 1, new QTableWidgetItem(QString::fromStdString(t.info.type)));
    topics_->setItem(row, 2, new QTableWidgetItem(QString::number(t.info.count)));
    topics_->setItem(row, 3, new QTableWidgetItem(QString::number(static_cast<double>(t.lastNs - t.firstNs) * 1e-9, 'f', 3)));
    ++row;
    if (isFrameType(t.info.type)) topic_->addItem(QString::fromStdString(t.info.name));
  }
  pair_->addItem(tr("(none)"), QString());
  for (const auto& t : summary_->topics)
    if (isImageType(t.info.type)) pair_->addItem(QString::fromStdString(t.info.name), QString::fromStdString(t.info.name));
}

void BagDialog::update() {
  frames_.clear();
  unmatched_ = 0;
  if (topic_->currentIndex() < 0) {
    result_->setText(tr("The bag has no PointCloud2 or image topic: nothing to open."));
  } else {
    orchard::bag::BagSelection s;
    s.topic = topic_->currentText().toStdString();
    s.pairTopic = pair_->currentData().toString().toStdString();
    if (s.pairTopic == s.topic) s.pairTopic.clear();
    s.every = static_cast<std::size_t>(every_->value());
    s.fromS = from_->value();
    s.toS = to_->value();
    try {
      const auto f = orchard::bag::selectBagFrames(bag_.toStdString(), s);
      for (const auto& r : f.frames) frames_ << QString::fromStdString(r);
      unmatched_ = f.unmatched;
      result_->setText(summary());
    } catch (const orchard::Error& e) {
      result_->setText(QString::fromStdString(e.what()));
    }
  }
  if (openButton_) openButton_->setEnabled(!frames_.isEmpty());
}

QString BagDialog::summary() const {
  QString s = tr("%n frame(s)", nullptr, static_cast<int>(frames_.size()));
  if (unmatched_ > 0) s += tr("; %1 message(s) without a partner within 20 ms dropped (the CLI: --pair-tolerance)").arg(unmatched_);
  if (!damage_.isEmpty()) s += "\n" + tr("Damaged: %1").arg(damage_);
  return s;
}

void BagDialog::setTopic(const QString& topic) { topic_->setCurrentText(topic); }

void BagDialog::setPairTopic(const QString& topic) {
  const int i = pair_->findData(topic);
  pair_->setCurrentIndex(i < 0 ? 0 : i);
}

void BagDialog::setEvery(int n) { every_->setValue(n); }

void BagDialog::setWindow(double fromS, double toS) {
  from_->setValue(fromS);
  to_->setValue(toS);
}

}  // namespace orchard::gui
