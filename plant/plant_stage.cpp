#include "plant/plant_stage.hpp"

namespace barsim::plant {

const char* stage_name(PlantStage stage) {
  switch (stage) {
    case PlantStage::kStartingUp:
      return "starting up";
    case PlantStage::kStepping:
      return "stepping";
    case PlantStage::kFaulted:
      return "faulted";
    case PlantStage::kFinished:
      return "finished";
    case PlantStage::kHandedOver:
      return "handed over";
    case PlantStage::kClosedEarly:
      return "closed early";
  }
  return "unknown stage";
}

}  // namespace barsim::plant
