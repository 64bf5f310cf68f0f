# The scenarios (scenarios/<name>/): the models against their definitions and
# closed forms, and the solvers on them, named by the scenario first
# (passage_despot_test: DESPOT on Passage). passage_runs.hpp holds the Passage
# solver runs shared by those files.
labecop_add_gtests(scenarios
  STATISTICAL
    tiger_test "Tiger.OptimalPolicyOnTheModelEarnsTheExactValue"
    passage_test "Passage.LaneValuesMatchMonteCarloOfTheLanePolicy"
    passage_baselines_test "*"
    passage_despot_test "*"
    passage_labecop_test "*")
