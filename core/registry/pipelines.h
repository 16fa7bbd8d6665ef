#pragma once
// The registry of pipelines: the one place that lists them (pipelines.cpp).
// Everything generic -- CLI commands, datasets, sessions, the GUI -- finds a
// pipeline here by its id or by the inputs it accepts.
#include <memory>
#include <string>
#include <vector>

#include "framework/pipeline_interface.h"

namespace orchard {

// Every pipeline, in the order the CLI and the GUI list them.
std::vector<const PipelineInterface*> pipelines();
// nullptr when no pipeline has that id.
const PipelineInterface* findPipeline(const std::string& id);
// Throws orchard::Error naming the id and the known ones.
const PipelineInterface& pipelineById(const std::string& id);
// "trunks, apples"
std::string pipelineIds();
// The first pipeline (in registry order) that accepts every file of
// `frames`; Error naming the files when none does. A cloud is read by the
// trunk and the apple pipelines alike: the order decides, --pipeline overrides.
const PipelineInterface& pipelineForFrames(const std::vector<std::string>& frames);
// Adds a pipeline after the built-in ones (tests, extensions). Error when
// its id is taken.
void registerPipeline(std::unique_ptr<PipelineInterface> pipeline);

}  // namespace orchard
