#include "beckon/engine.h"

namespace beckon {

FeatureSet RequiredFeatures(const EngineConfig& config) {
  FeatureSet f = RequiredFeatures(config.learner);
  if (config.descriptor.kind == DescriptorKind::kStatistics) f = static_cast<FeatureSet>(f | Bit(Feature::kStatistics));
  if (config.descriptor.evolution == Evolution::kPeronaMalik) f = static_cast<FeatureSet>(f | Bit(Feature::kPeronaMalik));
  return f;
}

Status EngineConfig::Validate() const {
  BECKON_TRY(descriptor.Validate());
  BECKON_TRY(gng.Validate());
  BECKON_TRY(learner.Validate());
  if (!(max_abs_coordinate_m > 0.0F && max_abs_coordinate_m <= 1e6F)) return Status::kInvalidConfig;
  if (!(max_abs_descriptor > 0.0F && max_abs_descriptor <= 1e6F)) return Status::kInvalidConfig;
  return Status::kOk;
}

}  // namespace beckon
