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
