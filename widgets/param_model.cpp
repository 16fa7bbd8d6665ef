#include "param_model.h"

#include "framework/errors.h"

namespace orchard::gui {

ParamModel::ParamModel(orchard::ParamSet params, QString pipelineName, QObject* parent)
    : QObject(parent), params_(std::move(params)), pipelineName_(std::move(pipelineName)) {}

double ParamModel::value(const QString& key) const { return params_.value(key.toStdString()); }

bool ParamModel::isDefault(const QString& key) const { return params_.isDefault(key.toStdString()); }

bool ParamModel::set(const QString& key, double value) {
  const std::string k = key.toStdString();
  try {
    if (params_.value(k) == value) return true;
    params_.set(k, value);
  } catch (const orchard::ParamError& e) {
    emit error(QString::fromStdString(e.what()));
    return false;
  }
  emit changed(key);
  return true;
}

void ParamModel::reset(const QString& key) {
  const std::string k = key.toStdString();
  if (!params_.has(k)) {
    emit error(QStringLiteral("unknown parameter '%1'").arg(key));
    return;
  }
  set(key, params_.spec(k).defaultValue);
}

void ParamModel::resetAll() {
  orchard::ParamSet next = params_;
  next.resetAll();
  replace(next);
}

bool ParamModel::loadPreset(const QString& path) {
  orchard::ParamSet next = params_;
  try {
    next.loadPreset(path.toStdString());
  } catch (const orchard::Error& e) {  // ParamError (bad key/value) or IoError (file)
    emit error(QString::fromStdString(e.what()));
    return false;
  } catch (const std::exception& e) {  // malformed JSON surfaces as nlohmann's exceptions
    emit error(QStringLiteral("%1: %2").arg(path, QString::fromStdString(e.what())));
    return false;
  }
  replace(next);
  return true;
}

bool ParamModel::savePreset(const QString& path) {
  try {
    params_.savePreset(path.toStdString(), pipelineName_.toStdString());
  } catch (const std::exception& e) {
    emit error(QString::fromStdString(e.what()));
    return false;
  }
  return true;
}

void ParamModel::replace(const orchard::ParamSet& next) {
  // Swap first, then notify: every listener sees the complete new set, not a
  // half-applied preset.
  std::vector<QString> differing;
  for (int i = 0; i < static_cast<int>(params_.specs().size()); ++i)
    if (params_.valueAt(i) != next.valueAt(i))
      differing.push_back(QString::fromStdString(params_.specs()[static_cast<std::size_t>(i)].key));
  params_ = next;
  for (const QString& key : differing) emit changed(key);
}

}  // namespace orchard::gui
