# The league's messages that the project speaks (docs/ssl_interop.md): SSL-Vision,
# tracked vision, the simulation protocol and the game controller's common types.
# Each file names the public definition it is wire-compatible with.
include(SkubaProto)
skuba_proto_library(skuba_ssl_proto PROTOS
  ssl_gc_common.proto
  ssl_gc_geometry.proto
  ssl_vision_detection.proto
  ssl_vision_geometry.proto
  ssl_vision_wrapper.proto
  ssl_vision_detection_tracked.proto
  ssl_vision_wrapper_tracked.proto
  ssl_simulation_error.proto
  ssl_simulation_config.proto
  ssl_simulation_control.proto
  ssl_simulation_robot_control.proto
  ssl_simulation_robot_feedback.proto)
