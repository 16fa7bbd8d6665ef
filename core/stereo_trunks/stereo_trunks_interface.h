#pragma once
// The stereo-trunks chain (stereo pair -> matcher -> cloud -> trunks) behind
// the generic pipeline interface (registered in registry/pipelines.cpp).
#include <memory>

#include "framework/pipeline_interface.h"

namespace orchard::stereo_trunks {

std::unique_ptr<PipelineInterface> makeStereoTrunksPipelineInterface();

}  // namespace orchard::stereo_trunks
