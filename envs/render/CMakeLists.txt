# Offscreen rendering: OSMesa by default (link -lOSMesa, not -lGL: MuJoCo 2.2 then finds
# OSMesa's GL functions itself); EGL is opened at run time with dlopen where a GPU exists.
airpilot_library(airpilot_render
  SOURCES frame_queue.cc frame_writers.cc gl_context.cc render_params.cc render_trajectory.cc
      scene_renderer.cc trajectory_replay.cc
  HEADERS frame_queue.h frame_writers.h gl_context.h render_params.h render_trajectory.h
      scene_renderer.h trajectory_replay.h
  DEPS airpilot_envs airpilot_common OSMesa PNG::PNG ${CMAKE_DL_LIBS})
