# tritonz_hardware: Linux device drivers behind small interfaces (I2C, PCA9685, sysfs PWM), with
# fakes for tests. No DDS, no service logic: propulsion and manipulation both drive a PCA9685.
add_library(tritonz_hardware STATIC src/i2c_bus.cpp src/pca9685.cpp src/sysfs_pwm.cpp)
target_include_directories(tritonz_hardware PUBLIC include)
target_link_libraries(tritonz_hardware PRIVATE tritonz_warnings)
