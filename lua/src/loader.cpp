// Loading script models: the factory (script text read once, checked in a
// throwaway instance), the engine limits as loader options ([model] keys of an
// experiment file), and the ScriptLoader the registry calls for `script = ...`.
#include "labecop/error.hpp"
#include "labecop/input_file.hpp"
#include "labecop/lua_model.hpp"

namespace labecop {

LuaModelFactory::LuaModelFactory(LuaScript script)
    : script_(std::make_shared<const LuaScript>(std::move(script))) {
  LuaModel probe(script_);  // a broken script fails here, once, with its message
}

std::unique_ptr<Model> LuaModelFactory::create() const { return create_lua(); }

std::unique_ptr<LuaModel> LuaModelFactory::create_lua() const {
  return std::make_unique<LuaModel>(script_);
}

namespace {

// The limits as [model] options, bound to LuaLimits: its initialisers are the
// defaults.
const ParamBinder<LuaLimits>& lua_limit_binder() {
  static const ParamBinder<LuaLimits> binder =
      ParamBinder<LuaLimits>()
          .integer(&LuaLimits::memory_limit_mb, "memory_limit_mb",
                   "memory cap of each Lua model instance (its lua_State), in MiB", 1, 1 << 20)
          .integer(&LuaLimits::instruction_limit, "instruction_limit",
                   "Lua VM instructions allowed per model-function call (a batch call over n "
                   "states gets n times as many; the script's top level 100 times); string and "
                   "table library calls are charged about one instruction per byte or pattern "
                   "step; 0 = no limit",
                   0)
          .integer(&LuaLimits::time_limit_ms, "time_limit_ms",
                   "wall-clock milliseconds allowed per model-function call, checked every 10000 "
                   "instructions; 0 = no limit",
                   0, std::int64_t{1} << 40);
  return binder;
}

}  // namespace

ParamTable lua_limit_params() { return lua_limit_binder().table(); }

LuaLimits lua_limits_from(const Params& resolved) { return lua_limit_binder().options(resolved); }

std::shared_ptr<const LuaModelFactory> load_lua_model(const ModelSpec& spec) {
  LuaScript script;
  script.path = spec.script_path;
  if (!spec.script_source.empty()) {
    script.source = spec.script_source;
  } else {
    if (spec.script_path.empty())
      throw Error(ErrorCode::invalid, "a script model needs a script path or the script text");
    script.source = read_input_file(spec.script_path, kScriptFile);
  }
  script.params = spec.params;
  script.limits =
      lua_limits_from(spec.script_options.resolved(lua_limit_params(), "[model] of a Lua script"));
  return std::make_shared<const LuaModelFactory>(std::move(script));
}

ScriptLoader lua_script_loader() {
  ScriptLoader loader;
  loader.options = lua_limit_params();
  loader.load = [](const ModelSpec& spec) -> std::shared_ptr<const ModelFactory> {
    return load_lua_model(spec);
  };
  return loader;
}

void register_lua_loader(Registry& registry) { registry.set_script_loader(lua_script_loader()); }

}  // namespace labecop
