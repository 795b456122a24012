# tritonz-sensing. Units are in the key names.
backend: sim             # sim (readings from tritonz-sim) | linux (GPIO and I2C devices) | mcu (the I/O board)

environment:             # DHT11 in the hull
  interval_s: 2.0        # between reads (the sensor allows one a second at most)
  retries: 2             # extra reads after a failure, 1 s apart, before the reading is invalid

battery:                 # the paper's 2 x 12.5 V 2200 mAh LiPo, in parallel
  cells: 3
  capacity_mah: 4400
  internal_resistance_ohm: 0.04
  low_pct: 25            # low after debounce_s under this ...
  critical_pct: 10       # ... critical under this
  hysteresis_pct: 5      # and each clears only this far above its threshold, for debounce_s
  debounce_s: 10

leak:
  location: hull
  debounce_s: 0.5        # the probe must be wet this long
  dry_after_s: 5         # and dry this long to clear
  humidity_rise_pct: 8   # hull humidity up this much ...
  humidity_window_s: 60  # ... within this: an early warning

gpio:                    # linux backend
  chip: gpiochip0
  dht11_line: 4
  leak_line: 17
  leak_active_low: true
adc:                     # linux backend: ADS1115, AIN0 divided battery, AIN2-AIN3 current shunt
  device: /dev/i2c-1
  address: 0x48
  divider_ratio: 11.0
  shunt_ohm: 0.001
  amplifier_gain: 50
mcu:                     # mcu backend: the I/O board's Sensors frames (gateway/PROTOCOL.md)
  device: /dev/ttyACM0
  baud: 115200
  stale_after_s: 3       # readings older than this are missing

navigation:              # depth and attitude; backend defaults to the one above (none beside mcu)
  # backend: sim         # sim (sim/navigation) | linux (the chips on I2C) | none
  i2c_device: /dev/i2c-1
  pressure:              # MS5837-30BA (Bar30) at 0x76
    osr: 4096            # 256 .. 8192: 4096 reads in 2 x 9 ms, 0.28 mbar (3 mm) RMS
  imu:                   # BNO055
    address: 0x28        # 0x28 with COM3 low (most breakouts), 0x29 high
    mode: ndof           # ndof (magnetometer: heading from north) | imu (heading from where it started)
    placement: 1         # the datasheet's P0..P7 mounting (section 3.4); 1 is the chip's default
depth:
  water_density_kgpm3: 997   # fresh; sea water 1029
  # surface_pressure_pa: 101325  # fixed; otherwise the mean of the first reads at start (the sim backend: 101325)
attitude:
  heading_offset_deg: 0  # added to the IMU's heading (its mounting, magnetic declination)
