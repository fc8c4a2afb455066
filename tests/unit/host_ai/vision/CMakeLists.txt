# Unit tests of the VisionModule (docs/host_ai_vision.md lists them with their figures).
skuba_gtest(test_ai_vision_robot SOURCES test_robot_tracking.cpp LIBS skuba_ai_vision)
skuba_gtest(test_ai_vision_cameras SOURCES test_cameras.cpp LIBS skuba_ai_vision)
skuba_gtest(test_ai_vision_tracks SOURCES test_track_management.cpp LIBS skuba_ai_vision)
skuba_gtest(test_ai_vision_ball SOURCES test_ball.cpp LIBS skuba_ai_vision)
skuba_gtest(test_ai_model_estimators SOURCES test_model_estimators.cpp LIBS skuba_ai_vision)
