// The work of library calls, charged to the instruction budget of the call
// (docs/lua-models.md, "Limits"). Lua's count hook only sees VM instructions,
// so one call such as string.rep('x', 1e9) or a backtracking string.find
// would otherwise run unbounded. Each wrapped function first charges what its
// arguments announce (bytes to copy or scan, steps a pattern may take), then
// runs the original in the wrapper's own frame (so argument errors still name
// the function as the script called it), then charges the bytes of the
// strings it returned.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "lua_engine.hpp"

namespace labecop::lua_detail {

namespace {

using Cost = std::int64_t;
constexpr Cost kMaxCost = std::numeric_limits<Cost>::max();

Cost to_cost(double x) {
  return x >= static_cast<double>(kMaxCost) ? kMaxCost : static_cast<Cost>(x);
}

// Bytes of a string argument (numbers are converted to short strings; other
// types cost nothing here and the original raises its own error).
Cost bytes_at(lua_State* L, int index) {
  switch (lua_type(L, index)) {
    case LUA_TSTRING:
      return static_cast<Cost>(lua_rawlen(L, index));
    case LUA_TNUMBER:
      return 24;
    default:
      return 0;
  }
}

Cost integer_at(lua_State* L, int index, Cost fallback) {
  int is_integer = 0;
  const lua_Integer v = lua_tointegerx(L, index, &is_integer);
  return is_integer != 0 ? static_cast<Cost>(v) : fallback;
}

// ---- patterns --------------------------------------------------------------

// What drives the matcher's backtracking: `repeats` items that may match any
// length (`*`, `+`, `-` after a single-character class, `%b`, and
// back-references `%1`..`%9`) and `optionals` (`?`, two choices each).
struct PatternShape {
  int repeats = 0;
  int optionals = 0;
  bool anchored = false;
  bool has_specials = false;
};

// The end of the single-character class starting at p[i], as lstrlib's classEnd.
std::size_t class_end(const char* p, std::size_t m, std::size_t i) {
  if (p[i] == '%') return std::min(i + 2, m);
  if (p[i] != '[') return i + 1;
  std::size_t j = i + 1;
  if (j < m && p[j] == '^') ++j;
  do {  // the first character of a set is never its end, as in "[]]"
    if (j >= m) return m;
    if (p[j++] == '%' && j < m) ++j;
  } while (j < m && p[j] != ']');
  return std::min(j + 1, m);
}

PatternShape pattern_shape(const char* p, std::size_t m) {
  PatternShape shape;
  for (std::size_t i = 0; i < m; ++i)
    if (std::strchr("^$*+?.([%-", p[i]) != nullptr && p[i] != '\0') shape.has_specials = true;
  std::size_t i = 0;
  if (m > 0 && p[0] == '^') {
    shape.anchored = true;
    i = 1;
  }
  while (i < m) {
    const char c = p[i];
    if (c == '(' || c == ')' || (c == '$' && i + 1 == m)) {
      ++i;
      continue;
    }
    if (c == '%' && i + 1 < m) {
      const char e = p[i + 1];
      if (e == 'b' || (e >= '0' && e <= '9')) {
        ++shape.repeats;
        i += e == 'b' ? 4 : 2;
        continue;
      }
      if (e == 'f') {
        i = i + 2 < m ? class_end(p, m, i + 2) : m;
        continue;
      }
    }
    std::size_t end = class_end(p, m, i);
    if (end < m && (p[end] == '*' || p[end] == '+' || p[end] == '-')) {
      ++shape.repeats;
      ++end;
    } else if (end < m && p[end] == '?') {
      ++shape.optionals;
      ++end;
    }
    i = end;
  }
  return shape;
}

// An upper bound of the matcher's steps over an n-byte subject: at each start
// (every position, one when anchored) the repetition items choose lengths
// that sum to at most n, C(n + q, q) ways, times 2 per optional item.
Cost pattern_cost(Cost n, const char* p, std::size_t m, bool every_start) {
  const PatternShape shape = pattern_shape(p, m);
  const double subject = static_cast<double>(n);
  double ways = 1;
  for (int k = 1; k <= shape.repeats && ways < 1e30; ++k) ways = ways * (subject + k) / k;
  ways *= std::pow(2.0, std::min(shape.optionals, 100));
  const double starts = shape.anchored && !every_start ? 1 : subject + 1;
  return to_cost(subject + static_cast<double>(m) + starts * ways);
}

// string.find / match / gmatch / gsub (s, pattern, ...): with `plain` (find's
// fourth argument) or no special character, a substring search.
Cost scan_cost(lua_State* L, bool may_be_plain, bool every_start) {
  if (lua_type(L, 1) != LUA_TSTRING && lua_type(L, 1) != LUA_TNUMBER) return 0;
  if (lua_type(L, 2) != LUA_TSTRING) return bytes_at(L, 1);
  const Cost n = bytes_at(L, 1);
  std::size_t m = 0;
  const char* p = lua_tolstring(L, 2, &m);
  const bool plain =
      may_be_plain && (lua_toboolean(L, 4) != 0 || !pattern_shape(p, m).has_specials);
  if (plain) {
    const double tries = std::max<double>(0.0, static_cast<double>(n) - static_cast<double>(m) + 1);
    return to_cost(static_cast<double>(n) + tries * static_cast<double>(m));
  }
  return pattern_cost(n, p, m, every_start);
}

Cost find_cost(lua_State* L) { return scan_cost(L, true, false); }
Cost match_cost(lua_State* L) { return scan_cost(L, false, false); }
Cost gmatch_cost(lua_State* L) { return scan_cost(L, false, true); }  // '^' is no anchor there

// ---- the other functions ---------------------------------------------------

// string.rep(s, n, sep): n copies, and one step per copy even when empty.
Cost rep_cost(lua_State* L) {
  const Cost n = integer_at(L, 2, 0);
  if (n <= 0) return 0;
  const double each = static_cast<double>(bytes_at(L, 1) + bytes_at(L, 3)) + 1;
  return to_cost(static_cast<double>(n) * each);
}

Cost arguments_bytes(lua_State* L) {
  Cost total = 0;
  for (int i = 1, top = lua_gettop(L); i <= top; ++i) total += bytes_at(L, i);
  return total;
}

Cost first_argument_bytes(lua_State* L) { return bytes_at(L, 1); }

// Length of the table argument without calling metamethods (a __len of the
// script's own runs as counted instructions anyway).
Cost table_length(lua_State* L) {
  return lua_type(L, 1) == LUA_TTABLE ? static_cast<Cost>(lua_rawlen(L, 1)) : 0;
}

// table.concat(t, sep, i, j): one step per element and separator.
Cost concat_cost(lua_State* L) {
  const Cost first = integer_at(L, 3, 1);
  const Cost last = integer_at(L, 4, table_length(L));
  if (last < first) return 0;
  const double count = static_cast<double>(last) - static_cast<double>(first) + 1;
  return to_cost(count * static_cast<double>(1 + bytes_at(L, 2)));
}

Cost sort_cost(lua_State* L) {
  const double n = static_cast<double>(table_length(L));
  return to_cost(n * std::log2(n + 2));
}

// table.insert(t, pos, v) and table.remove(t, pos) shift the elements after
// pos; appending and removing the last element are cheap.
Cost insert_cost(lua_State* L) {
  if (lua_gettop(L) != 3) return 0;
  return std::max<Cost>(0, table_length(L) - integer_at(L, 2, table_length(L)) + 1);
}

Cost remove_cost(lua_State* L) {
  if (lua_gettop(L) < 2) return 0;
  return std::max<Cost>(0, table_length(L) - integer_at(L, 2, table_length(L)));
}

Cost unpack_cost(lua_State* L) {
  const Cost first = integer_at(L, 2, 1);
  const Cost last = integer_at(L, 3, table_length(L));
  return last < first ? 0 : to_cost(static_cast<double>(last) - static_cast<double>(first) + 1);
}

// ---- the wrappers ----------------------------------------------------------

struct Charged {
  const char* library;  // a field of the global table (LUA_GNAME: the table itself)
  const char* name;
  const char* shown;  // "string.rep", for messages
  Cost (*cost)(lua_State* L);
};

constexpr Charged kCharged[] = {
    {LUA_STRLIBNAME, "rep", "string.rep", rep_cost},
    {LUA_STRLIBNAME, "format", "string.format", arguments_bytes},
    {LUA_STRLIBNAME, "find", "string.find", find_cost},
    {LUA_STRLIBNAME, "match", "string.match", match_cost},
    {LUA_STRLIBNAME, "gmatch", "string.gmatch", gmatch_cost},
    {LUA_STRLIBNAME, "gsub", "string.gsub", match_cost},
    {LUA_STRLIBNAME, "upper", "string.upper", first_argument_bytes},
    {LUA_STRLIBNAME, "lower", "string.lower", first_argument_bytes},
    {LUA_STRLIBNAME, "reverse", "string.reverse", first_argument_bytes},
    {LUA_STRLIBNAME, "sub", "string.sub", nullptr},
    {LUA_STRLIBNAME, "byte", "string.byte", nullptr},
    {LUA_STRLIBNAME, "pack", "string.pack", arguments_bytes},
    {LUA_STRLIBNAME, "unpack", "string.unpack", arguments_bytes},
    {LUA_TABLIBNAME, "concat", "table.concat", concat_cost},
    {LUA_TABLIBNAME, "sort", "table.sort", sort_cost},
    {LUA_TABLIBNAME, "insert", "table.insert", insert_cost},
    {LUA_TABLIBNAME, "remove", "table.remove", remove_cost},
    {LUA_TABLIBNAME, "unpack", "table.unpack", unpack_cost},
    {LUA_UTF8LIBNAME, "len", "utf8.len", first_argument_bytes},
    {LUA_UTF8LIBNAME, "codepoint", "utf8.codepoint", first_argument_bytes},
    {LUA_UTF8LIBNAME, "offset", "utf8.offset", first_argument_bytes},
    {LUA_GNAME, "tonumber", "tonumber", first_argument_bytes},
};

// Upvalues: the original C function, the Charged entry. The original runs in
// this frame, so its argument errors name the function as the script called
// it ("bad argument #2 to 'rep'").
int charged_call(lua_State* L) {
  const auto* entry = static_cast<const Charged*>(lua_touserdata(L, lua_upvalueindex(2)));
  if (entry->cost != nullptr) charge_work(L, entry->cost(L), entry->shown);
  const lua_CFunction original = lua_tocfunction(L, lua_upvalueindex(1));
  const int results = original(L);
  Cost produced = static_cast<Cost>(results);
  for (int i = lua_gettop(L) - results + 1, top = lua_gettop(L); i <= top; ++i)
    if (lua_type(L, i) == LUA_TSTRING) produced += static_cast<Cost>(lua_rawlen(L, i));
  charge_work(L, produced, entry->shown);
  return results;
}

}  // namespace

void install_library_costs(lua_State* L, int globals) {
  for (const Charged& entry : kCharged) {
    lua_getfield(L, globals, entry.library);
    lua_getfield(L, -1, entry.name);
    if (lua_tocfunction(L, -1) == nullptr) {  // blocked or absent: leave it
      lua_pop(L, 2);
      continue;
    }
    lua_pushlightuserdata(L, const_cast<Charged*>(&entry));
    lua_pushcclosure(L, charged_call, 2);
    lua_setfield(L, -2, entry.name);
    lua_pop(L, 1);
  }
}

}  // namespace labecop::lua_detail
