# The MAVLink room: the v2 codec (one table per message), its stream parser, and the UDP and
# serial links. The standard library and POSIX only: nothing of the gym.
airpilot_library(airpilot_mavlink
  SOURCES codec.cc link.cc parser.cc serial_link.cc udp_link.cc
  HEADERS codec.h link.h message_table.h messages.h parser.h serial_link.h udp_link.h)
