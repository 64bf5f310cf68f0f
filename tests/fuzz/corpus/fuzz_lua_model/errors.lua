local t = setmetatable({}, { __index = function(_, k) error("no field " .. tostring(k)) end })
local s = string.format("%d %s %q", 3, "x", "y") .. ("ab"):rep(3) .. utf8.char(233)
assert(#s > 0)
local ok = pcall(function() return t.missing end)
return { state_dim = 0, obs_dim = 1, actions = {}, discount = 1.5, heurstic = ok }
