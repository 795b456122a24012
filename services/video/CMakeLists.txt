# What a receiver of video counts (frames, gaps, lateness) for video/feedback: no OpenCV, so the
# topside's `tritonz` can link it without loading OpenCV.
add_library(tritonz_video_feedback STATIC src/receiver_stats.cpp)
target_include_directories(tritonz_video_feedback PUBLIC include)
target_link_libraries(tritonz_video_feedback PUBLIC tritonz_common PRIVATE tritonz_warnings)

tritonz_service(video LOGIC tritonz_video
  LOGIC_SOURCES src/synthetic_scene.cpp src/object_detector.cpp src/quality_adapter.cpp
                src/frame_source.cpp src/byte_budget.cpp
  NODE_SOURCES src/main.cpp src/video_node.cpp
  LOGIC_LIBS tritonz_video_feedback)
target_link_libraries(tritonz_video PUBLIC tritonz::opencv_aruco tritonz::opencv_videoio tritonz::opencv_imgcodecs
  tritonz::opencv_imgproc tritonz::opencv_core)
