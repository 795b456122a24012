tritonz_service(sim LOGIC tritonz_sim_model
  LOGIC_SOURCES src/vehicle_model.cpp src/thruster_model.cpp src/disturbances.cpp src/simulator.cpp src/sensor_model.cpp src/navigation_sensors.cpp
  NODE_SOURCES src/main.cpp src/simulator_node.cpp)
