#pragma once
// The frames of a FrameSet (framework/pipeline_interface.h): each one made
// from its input on first use and kept, with its stage cache, until
// released, and whether its last run finished. Every pipeline's FrameSet
// holds one, so a run, a re-score and a release mean the same everywhere.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "framework/pipeline.h"

namespace orchard {

template <class Frame>
class FrameSlots {
 public:
  // init(i, frame) gives a new frame its input.
  FrameSlots(std::size_t count, std::function<void(std::size_t, Frame&)> init)
      : frames_(count), ran_(count, false), init_(std::move(init)) {}

  Frame& frame(std::size_t i) {
    if (!frames_.at(i)) {
      frames_[i] = std::make_unique<Frame>();
      init_(i, *frames_[i]);
    }
    return *frames_[i];
  }
  // Whether frame i's last run finished; its outputs are then those of the
  // parameters it ran with.
  bool ran(std::size_t i) const { return ran_.at(i); }
  const Frame& ranFrame(std::size_t i) const { return *frames_.at(i); }  // only when ran(i)

  // Runs the pipeline on frame i (reusing what its cache holds): the results
  // JSON of `results(frame, report)` with the repeat's timings.
  template <class Results>
  nlohmann::json run(std::size_t i, const Pipeline<Frame>& pipeline, const ParamSet& params, int repeat,
                     const CancelToken& cancel, Results&& results) {
    Frame& f = frame(i);
    ran_[i] = false;
    const RepeatedRun timed = pipeline.runTimed(params, f, repeat, cancel);
    nlohmann::json out = results(f, timed.report);
    addRepeatJson(timed, out);
    ran_[i] = true;
    return out;
  }

  void release(std::size_t i) {
    frames_.at(i).reset();
    ran_[i] = false;
  }

 private:
  std::vector<std::unique_ptr<Frame>> frames_;
  std::vector<bool> ran_;
  std::function<void(std::size_t, Frame&)> init_;
};

}  // namespace orchard
