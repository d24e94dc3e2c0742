---
rostopic: /imu0
update_rate: -5
foo: bar
: nokey
