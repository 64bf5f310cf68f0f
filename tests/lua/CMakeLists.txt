# Lua script models (lua/): the shipped examples, identity with the native
# LightDark1D, the sandbox and the errors scripts can make.
labecop_add_gtests(lua)
