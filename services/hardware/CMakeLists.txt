# tritonz_hardware: Linux device drivers behind small interfaces (I2C, PCA9685, ADS1115, MS5837,
# BNO055, sysfs PWM, GPIO through libgpiod), with fakes for tests, and neutral outputs from a
# fatal-signal handler. No DDS, no service logic: propulsion and manipulation both drive a PCA9685.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)
add_library(tritonz_hardware STATIC src/i2c_bus.cpp src/pca9685.cpp src/ads1115.cpp src/ms5837.cpp src/bno055.cpp src/sysfs_pwm.cpp
  src/fatal_neutral.cpp src/gpio.cpp src/serial_port.cpp src/framed_port.cpp)
target_include_directories(tritonz_hardware PUBLIC include)
target_link_libraries(tritonz_hardware PUBLIC tritonz_common PRIVATE PkgConfig::GPIOD tritonz_warnings)
