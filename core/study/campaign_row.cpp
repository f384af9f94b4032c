// The words of a sample's outcome in campaign.csv: no equation.

#include "core/study/campaign_row.hpp"

namespace barsim {

const char* outcome_word(SampleOutcome outcome) {
  switch (outcome) {
    case SampleOutcome::kCompleted:
      return "completed";
    case SampleOutcome::kStopped:
      return "stopped";
    case SampleOutcome::kRefused:
      return "refused";
  }
  return "?";
}

}  // namespace barsim
