tritonz_service(video LOGIC tritonz_video
  LOGIC_SOURCES src/synthetic_scene.cpp src/object_detector.cpp src/quality_adapter.cpp src/receiver_stats.cpp
                src/frame_source.cpp src/byte_budget.cpp
  NODE_SOURCES src/main.cpp src/video_node.cpp)
target_link_libraries(tritonz_video PUBLIC tritonz::opencv_aruco tritonz::opencv_videoio tritonz::opencv_imgcodecs
  tritonz::opencv_imgproc tritonz::opencv_core)
