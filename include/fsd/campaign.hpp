// SPDX-License-Identifier: MIT
#pragma once
// fsd::campaign — campaigns of fsd-sim runs (compiled library; docs/campaigns.md).
#include "fsd/campaign/campaign_file.hpp"
#include "fsd/campaign/campaign_spec.hpp"
#include "fsd/campaign/case.hpp"
#include "fsd/campaign/case_hash.hpp"
#include "fsd/campaign/case_result.hpp"
#include "fsd/campaign/criteria.hpp"
#include "fsd/campaign/manifest.hpp"
#include "fsd/campaign/prepared_case.hpp"
#include "fsd/campaign/progress.hpp"
#include "fsd/campaign/report.hpp"
#include "fsd/campaign/runner.hpp"
#include "fsd/campaign/slurm.hpp"
