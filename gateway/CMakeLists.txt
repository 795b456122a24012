tritonz_service(gateway LOGIC tritonz_gateway LOGIC_LIBS tritonz_hardware
  LOGIC_SOURCES src/handheld_mapping.cpp src/link_quality.cpp src/handheld_receiver.cpp src/lcd_layout.cpp
  NODE_SOURCES src/main.cpp src/gateway_node.cpp)
