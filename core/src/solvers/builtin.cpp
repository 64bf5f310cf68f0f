// The solvers that ship with core, in the order `labecop-cli list` shows them:
// labecop, pomcpow, pomcp, abt, despot.
#include "abt.hpp"
#include "despot.hpp"
#include "labecop/planner.hpp"
#include "labecop/solvers/labecop.hpp"
#include "pomcp.hpp"
#include "pomcpow.hpp"

namespace labecop {

const std::vector<SolverInfo>& builtin_solvers() {
  static const std::vector<SolverInfo> all = {
      labecop_solver_info(), pomcpow_solver_info(), pomcp_solver_info(),
      abt_solver_info(),     despot_solver_info(),
  };
  return all;
}

}  // namespace labecop
