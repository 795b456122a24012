add_executable(tritonz
  tritonz/main.cpp tritonz/topic_list.cpp tritonz/topic_echo.cpp tritonz/topic_hz.cpp tritonz/topic_pub.cpp)
target_link_libraries(tritonz PRIVATE tritonz_runtime tritonz_warnings)
