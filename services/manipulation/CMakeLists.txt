tritonz_service(manipulation LOGIC tritonz_manipulation LOGIC_LIBS tritonz_hardware
  LOGIC_SOURCES src/gripper_controller.cpp src/servo_output.cpp
  NODE_SOURCES src/main.cpp src/manipulation_node.cpp)
