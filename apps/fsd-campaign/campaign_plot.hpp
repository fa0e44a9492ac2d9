// SPDX-License-Identifier: MIT
#pragma once
// campaign.png: the pass/fail grid (layouts x sensor seeds), the distribution of lap times
// over their QSS bound, and the failure reasons by count.
#include <filesystem>
#include <vector>

#include "fsd/campaign/report.hpp"

namespace fsd::app {

bool write_campaign_png(const campaign::Manifest& m, const std::vector<campaign::ReportRow>& rows,
                        const campaign::Aggregate& a, const std::filesystem::path& png);

}  // namespace fsd::app
