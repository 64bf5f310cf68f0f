# The solvers (core/src/solvers): exact checks on toy models, then statistical
# checks of planning quality. Files are named by the solver first
# (pomcp_rock_sample_test: POMCP on RockSample). The private solver headers
# (core/src/solvers/*.hpp) are included as "solvers/<name>.hpp".
labecop_add_gtests(solvers
  INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/core/src
  STATISTICAL
    pomcp_abt_test "TreeSolverRuns/*"
    pomcpow_test "Pomcpow.TigerListensUntilConfidentThenOpensTheRightDoor:Pomcpow.BeatsTheBestOpenLoopPolicyOnLightDark1D"
    despot_test "Despot.TigerListensUntilConfidentThenOpensTheRightDoor:Despot.RockSample7x8CheapBudget:Despot.TagCheapBudget:Despot.BeatsTheBestOpenLoopPolicyOnLightDark1D"
    labecop_light_dark_test "*"
    pomcp_rock_sample_test "*"
    exploration_test "Solvers/SenseThenGuessRuns.*"
    pomcp_preferred_test "PomcpPreferred.TagReachesThePublishedLevelAtAThousandEpisodes:PomcpPreferred.RockSampleLegalActionsLiftPreferredPomcpAtAThousandEpisodes")
