tritonz_service(propulsion LOGIC tritonz_propulsion LOGIC_LIBS tritonz_hardware
  LOGIC_SOURCES src/thruster_allocator.cpp src/pwm_mapping.cpp src/propulsion_controller.cpp src/pwm_output.cpp src/mcu_output.cpp src/safety_monitor.cpp src/run_record.cpp
    src/hold_control.cpp
  NODE_SOURCES src/main.cpp src/propulsion_node.cpp)
