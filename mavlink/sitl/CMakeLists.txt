#The gym's drone as a PX4 vehicle over MAVLink (the core of `airpilot sitl`): the endpoint of
#mavlink / and the drone of envs /.
airpilot_library(airpilot_sitl SOURCES sitl_vehicle.cc HEADERS sitl_vehicle.h DEPS airpilot_mavlink
                     airpilot_envs)
