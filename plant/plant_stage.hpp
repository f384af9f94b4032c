// Where the plant is in its run: one value instead of a set of flags. The
// stages follow each other in this order; a run that ends early (a failure,
// an interruption, a physical fault) closes its recording from any stage
// before kFinished and is kClosedEarly from then on.
#pragma once

namespace barsim::plant {

enum class PlantStage {
  kStartingUp,   ///< no state published yet (waiting for the vehicles, the run info, the first grant)
  kStepping,     ///< state 0 published: steps follow as the commands and grants allow
  kFaulted,      ///< a step broke the model: its state went out flagged, the run stops
  kFinished,     ///< the last state answered and its epilogue published: nothing more to integrate
  kHandedOver,   ///< finished, and the recording closed (handed over to the recorder)
  kClosedEarly,  ///< the recording closed before the last step (the run failed, stopped or was interrupted)
};

/// "starting up", "stepping", "faulted", "finished", "handed over", "closed early".
const char* stage_name(PlantStage stage);

}  // namespace barsim::plant
