#pragma once
// The paper-style report of a comparison (Chen et al., CVPR 2019, tables and figures):
//  - Table 1: per degradation kind on the car profile (each kind alone), paper metric
//    (mean absolute per-frame relative translation [m] / rotation [deg]) and ATE;
//  - Tables 2-4: normal / vision / all per profile (one table per dataset);
//  - Table 5: classical vs learned (and hybrid) under normal conditions, with KITTI t_rel/r_rel;
//  - failures under every condition with their reasons, robustness under `all`,
//    the per-degradation split under `all`;
//  - figures: trajectories per condition (Fig. 3), error over distance, and when
//    estimators wrote per-frame measurements, selection rates per degradation (Fig. 4)
//    and against angular / linear speed (Fig. 5).
// A cell averages the runs of its seeds that succeeded; "Fail" when none did, and
// "(k/n Fail)" is appended when some did not.
#include "ssf/report/comparison.h"
#include "ssf/report/document.h"

namespace ssf::report {

Document buildComparisonReport(const ComparisonInput& input);

}  // namespace ssf::report
