# Core: random numbers, beliefs and the SIR filter, discretisers, parameters,
# configuration files and experiments.
labecop_add_gtests(core)

add_subdirectory(solvers)
