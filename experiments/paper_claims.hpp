#pragma once
// The paper's claims (its introduction, section 2 and conclusion) checked against our
// measurements, map by map: what it says, what we measured, and whether it holds.
#include <vector>

#include "experiments/report_summary.hpp"

namespace drift::experiments {

std::vector<ClaimCheck> check_paper_claims(const ExperimentResults& results, const ReportSummary& summary);

}  // namespace drift::experiments
