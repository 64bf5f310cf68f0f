// The experiment file's fixed sections: the top-level keys, [planning] and
// [experiment], and where a misplaced key belongs.
#pragma once

#include <string>
#include <vector>

#include "labecop/config.hpp"
#include "labecop/params.hpp"

namespace labecop::config_detail {

extern const std::vector<std::string> kRootKeys;

const ParamBinder<PlanningSettings>& planning_params();
const ParamBinder<ExperimentSettings>& experiment_params();
const ParamTable& planning_table();
const ParamTable& experiment_table();

// "unknown key 'k' in <where>", with a "did you mean", the section the key
// belongs in when it is misplaced, and the valid keys.
std::string unknown_key_message(const std::string& key, const std::string& where,
                                const std::vector<std::string>& valid);

}  // namespace labecop::config_detail
