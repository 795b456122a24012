tritonz_service(sensing LOGIC tritonz_sensing LOGIC_LIBS tritonz_hardware
  LOGIC_SOURCES src/dht11.cpp src/monitors.cpp src/navigation.cpp src/navigation_backend.cpp src/sensor_backend.cpp
  NODE_SOURCES src/main.cpp src/sensing_node.cpp)
