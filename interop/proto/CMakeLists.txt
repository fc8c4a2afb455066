# The league's messages that the project speaks (docs/ssl_interop.md): SSL-Vision and the
# simulation protocol. Each file names the public definition it is wire-compatible with.
# The game controller's common types (Team, RobotId, Vector2/3) and the tracked-vision
# packets are interop/gc/proto's (package ssl_gc): one copy of each message.
include(SkubaProto)
skuba_proto_library(skuba_ssl_proto IMPORT_DIRS ${PROJECT_SOURCE_DIR}/interop/gc/proto LIBS skuba_gc_proto PROTOS
  ssl_vision_detection.proto
  ssl_vision_geometry.proto
  ssl_vision_wrapper.proto
  ssl_simulation_error.proto
  ssl_simulation_config.proto
  ssl_simulation_control.proto
  ssl_simulation_robot_control.proto
  ssl_simulation_robot_feedback.proto)
