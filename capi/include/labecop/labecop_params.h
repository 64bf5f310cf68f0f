/* labecop_params.h: the typed registry and typed parameters of the C ABI.
   Part of labecop.h, which includes it: include labecop.h, not this file.
   The conventions of labecop.h hold here too. */
#ifndef LABECOP_PARAMS_H
#define LABECOP_PARAMS_H

#ifndef LABECOP_H
#error "include labecop/labecop.h, not this file"
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- typed registry --------------------------------------------------------- */

/* The same scenarios, solvers and parameters as lbc_registry_json, typed and
   indexed, for hosts without a JSON parser. The strings and arrays are the
   registry's own and never change.
   Ownership of every returned pointer: static storage; valid for the life of
   the process; do not free. Thread-safety of every function here: safe. */

/* What lbc_registry_count, _find, _get_entry and _get_param list. */
#define LBC_REGISTRY_SCENARIOS 0     /* the native scenarios */
#define LBC_REGISTRY_SOLVERS 1       /* the solvers */
#define LBC_REGISTRY_SCRIPT_MODELS 2 /* one entry, "script", whose parameters are the
                                        script engine's options (the [model] keys of a
                                        script model); no entry in a build without Lua */

/* Parameter types (lbc_param_info.type). */
#define LBC_PARAM_REAL 0
#define LBC_PARAM_INTEGER 1
#define LBC_PARAM_BOOLEAN 2
#define LBC_PARAM_STRING 3
#define LBC_PARAM_REAL_LIST 4 /* a list of reals; a single number is a list of one */

/* The number of entries of kind (an LBC_REGISTRY_* value) into *count.
   Errors: LBC_EINVAL (an unknown kind, count NULL). */
LBC_API int lbc_registry_count(int kind, size_t* count);

/* The index of the entry called name into *index.
   Errors: LBC_EINVAL, LBC_ENOTFOUND (the message lists the valid names). */
LBC_API int lbc_registry_find(int kind, const char* name, size_t* index);

/* A scenario, a solver or the script models. */
typedef struct lbc_registry_entry {
  uint32_t struct_size; /* sizeof(lbc_registry_entry), set by lbc_registry_entry_init */
  const char* name;     /* "labecop", "light_dark_1d", "script" */
  const char* doc;      /* a one-line description */
  size_t num_params;    /* parameter indices are 0 .. num_params-1 */
} lbc_registry_entry;

LBC_API int lbc_registry_entry_init(lbc_registry_entry* entry, size_t size);

/* Entry index of kind. Errors: LBC_EINVAL (bad kind, index out of range, entry
   NULL or not initialised). */
LBC_API int lbc_registry_get_entry(int kind, size_t index, lbc_registry_entry* entry);

/* One parameter: its name, doc, type, range, default and allowed words. */
typedef struct lbc_param_info {
  uint32_t struct_size; /* sizeof(lbc_param_info), set by lbc_param_info_init */
  const char* name;     /* dotted for nested tables: "discretisation.width" */
  const char* doc;
  int type;             /* an LBC_PARAM_* value */
  double min;           /* inclusive bounds of REAL, INTEGER and REAL_LIST values; */
  double max;           /* -INFINITY / INFINITY when unbounded or not numeric */
  double default_real;  /* the default of a REAL (may be infinite) */
  int64_t default_integer;    /* ... of an INTEGER */
  int default_boolean;        /* ... of a BOOLEAN (0 or 1) */
  const char* default_string; /* ... of a STRING; NULL for the other types */
  const double* default_list; /* ... of a REAL_LIST (default_list_len values); else NULL */
  size_t default_list_len;
  const char* const* choices; /* the words a STRING allows (num_choices of them);
                                 NULL when any string goes */
  size_t num_choices;
  const char* default_text; /* the default as TOML text: "20.0", "\"grid\"", "[1.0]" */
} lbc_param_info;

LBC_API int lbc_param_info_init(lbc_param_info* param, size_t size);

/* Parameter param of entry index of kind, in the order `labecop-cli list`
   shows them. Errors: LBC_EINVAL (bad kind, an index out of range, info NULL
   or not initialised). */
LBC_API int lbc_registry_get_param(int kind, size_t index, size_t param, lbc_param_info* info);

/* ---- typed parameters -------------------------------------------------------- */

/* A set of named, typed parameter values: the typed form of the TOML text
   that lbc_model_create and lbc_planner_create take. Setting a name again
   replaces its value. Names and values are checked when the set is used,
   against the scenario's, solver's or script engine's table, with the same
   rules and messages as TOML text; each problem cites the setter
   ("lbc_params_set_real c: error: 'c' = -2.0 is outside [-1, inf] in params
   of solver labecop"). A set may be used for any number of creations.
   Thread-safety: one thread at a time per set; a set that no thread changes
   may be used by several creations at once. */
typedef struct lbc_params lbc_params;

/* Ownership: *out is yours; release it with lbc_params_free.
   Errors: LBC_EINVAL (out is NULL). */
LBC_API int lbc_params_create(lbc_params** out);

/* Nullable: params. */
LBC_API void lbc_params_free(lbc_params* params);

/* Each sets name (dotted for nested tables: "discretisation.kind") to value;
   an integer also fits a REAL parameter and a real a REAL_LIST one, as in TOML.
   Errors: LBC_EINVAL (params or name NULL, name empty, a NULL string or list). */
LBC_API int lbc_params_set_real(lbc_params* params, const char* name, double value);
LBC_API int lbc_params_set_int(lbc_params* params, const char* name, int64_t value);
LBC_API int lbc_params_set_bool(lbc_params* params, const char* name, int value);
LBC_API int lbc_params_set_string(lbc_params* params, const char* name, const char* value);
LBC_API int lbc_params_set_real_list(lbc_params* params, const char* name, const double* values,
                                     size_t count);

/* As lbc_model_create, with typed parameters.
   Nullable: params (NULL gives the defaults).
   Ownership: *out is yours; release it with lbc_model_free.
   Errors: LBC_EINVAL, LBC_ENOTFOUND (unknown scenario), LBC_ECONFIG (bad
   parameters; the message names each setter). */
LBC_API int lbc_model_create_params(lbc_model** out, const char* scenario,
                                    const lbc_params* params);

/* As lbc_model_create_script, with typed parameters (the script's `params`
   table, free-form) and typed engine options (LBC_REGISTRY_SCRIPT_MODELS).
   Nullable: params, options.
   Ownership: *out is yours; release it with lbc_model_free.
   Errors: LBC_EINVAL, LBC_ENOTFOUND, LBC_ECONFIG (bad options), LBC_ESCRIPT,
   LBC_EUNSUPPORTED (no Lua). */
LBC_API int lbc_model_create_script_params(lbc_model** out, const char* script_path,
                                           const lbc_params* params, const lbc_params* options);

/* As lbc_planner_create, with typed parameters.
   Nullable: params (NULL gives the defaults).
   Ownership: *out is yours; release it with lbc_planner_free.
   Errors: LBC_EINVAL, LBC_ENOTFOUND (unknown solver), LBC_ECONFIG (bad
   parameters), LBC_EUNSUPPORTED (the model lacks what the solver needs). */
LBC_API int lbc_planner_create_params(lbc_planner** out, const lbc_model* model,
                                      const char* solver, const lbc_params* params, uint64_t seed);

#ifdef __cplusplus
}
#endif

#endif /* LABECOP_PARAMS_H */
