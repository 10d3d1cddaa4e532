#pragma once
// The report of a calibration (campaign.type: calibrate, analysis/README.md §8): history.csv (every
// evaluation's parameters, objective, N_U and CSR per target), report.md with the calibrated parameters
// and N_U against the targets, and plots/, in <store without .h5>-calibration/ beside the store.
#include <string>

#include "Campaign.h"
#include "SimplexCalibration.h"

namespace sgf {

std::string calibrationReportDir(const std::string& storePath);

/// Writes the report and prints it on stdout, unless one written after the store's last change is
/// there: that one is current, and is printed, not rewritten (a finished calibration reruns as a
/// no-op, in a read-only folder too).
void writeCalibrationReport(const CampaignSpec& spec, const CalibrationResult& result);

}  // namespace sgf
