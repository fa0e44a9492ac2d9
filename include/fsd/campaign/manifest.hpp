// SPDX-License-Identifier: MIT
#pragma once
// DIR/campaign.json: the campaign's cases (parameters and hashes) and criteria, written by
// `run` and `slurm` before any case runs, so `report` knows every case, also those that
// ran on other machines or have not run yet.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fsd/campaign/criteria.hpp"
#include "fsd/campaign/prepared_case.hpp"
#include "fsd/core/status.hpp"

namespace fsd::campaign {

/// One case's parameters as the report shows them.
struct CaseParams {
  std::size_t index = 0;
  std::string id;
  std::string hash;
  std::string layout;
  std::string mission;
  std::int64_t seed = 0;
  std::optional<std::int64_t> seed_offset;
  std::string profile;                  ///< "" without a profile
  std::vector<Setting> sweep_values;    ///< in the campaign's sweep order
};

struct Manifest {
  std::string name;
  std::filesystem::path campaign_file;
  Criteria criteria;
  std::vector<std::string> sweep_keys;
  std::vector<CaseParams> cases;
};

CaseParams params_of(const PreparedCase& pc);
Manifest make_manifest(const CampaignSpec& spec, const std::vector<PreparedCase>& cases);

std::string manifest_json(const Manifest& m);
Expected<Manifest> parse_manifest(const std::string& json, const std::string& source);

/// Writes `m` to out_dir/campaign.json (atomically: a unique temporary file, then rename).
Status write_manifest(const Manifest& m, const std::filesystem::path& out_dir);
Expected<Manifest> read_manifest(const std::filesystem::path& out_dir);

}  // namespace fsd::campaign
