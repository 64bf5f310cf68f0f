#include "deep_check.hpp"

#include <memory>

#include "labecop/error.hpp"
#include "labecop/model_check.hpp"

namespace labecop::config_detail {

namespace {

// The point's model, or nullptr with a diagnostic (at the script's own
// position when the error has one, else at [model]).
std::unique_ptr<Model> build_model(const Registry& registry, const ValidatedPoint& p,
                                   std::shared_ptr<const ModelFactory>& factory, Diags& diags) {
  try {
    factory = registry.make_model(p.config.model);
    std::unique_ptr<Model> model = factory->create();
    // A script is only known to work once each of its functions has run.
    const ModelSpec& spec = p.config.model;
    if (!spec.script_path.empty() || !spec.script_source.empty()) smoke_check(*model);
    return model;
  } catch (const Error& e) {
    if (!e.file().empty()) {
      Diagnostic d;
      d.file = e.file();
      d.line = e.line();
      d.column = e.column();
      d.message = e.what();
      diags.add(std::move(d));
    } else {
      diags.add(p.model_loc, std::string("[model]: ") + e.what());
    }
  } catch (const std::exception& e) {
    diags.add(p.model_loc, std::string("[model]: ") + e.what());
  }
  return nullptr;
}

}  // namespace

void deep_check(const Registry& registry, const std::vector<ValidatedPoint>& points, Diags& diags) {
  for (const auto& p : points) {
    std::shared_ptr<const ModelFactory> factory;  // outlives the model it made
    const std::unique_ptr<Model> model = build_model(registry, p, factory, diags);
    if (!model) continue;
    for (std::size_t k = 0; k < p.config.solvers.size(); ++k) {
      const SolverEntry& s = p.config.solvers[k];
      try {
        registry.make_planner(s.name, *model, s.params, 0);
      } catch (const std::exception& e) {
        diags.add(p.solver_locs[k], "[[solver]] '" + s.label + "': " + e.what());
      }
    }
  }
}

}  // namespace labecop::config_detail
