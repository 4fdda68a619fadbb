# The MAVLink room: the v2 codec (one table per message), its stream parser, the UDP and serial
# links, and PX4 v1.14's MAVLink behaviour as a vehicle endpoint (the base of `airpilot sitl`).
# The standard library and POSIX only: nothing of the gym.
airpilot_library(airpilot_mavlink
  SOURCES codec.cc link.cc parser.cc px4_endpoint.cc serial_link.cc udp_link.cc
  HEADERS codec.h link.h message_table.h messages.h parser.h px4_endpoint.h serial_link.h
      udp_link.h)
