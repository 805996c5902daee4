# The product layout config/can/fd_1m5m.yaml with the time tolerances the user-mode-linux bench
# needs (hil/main/run-main.sh uses it only there; natively the main job runs the product files).
# Inside UML the cycle is stretched to 10 ms and the whole kernel stalls for up to ~240 ms when
# the host is loaded (measured): the ms-based timeouts of the 1 kHz rig would trip on those
# stalls, not on a fault. Everything else, frames and bus budget included, is the product's.
name: fd_1m5m_bench
cycle_period_us: 1000
ceiling_percent: 70
tpdo_velocity: false
heartbeat_producer_ms: 100
heartbeat_consumer_ms: 1000       # UML stalls of 240 ms were measured under load
master_heartbeat_ms: 100
drive_master_timeout_ms: 1000
master_node_id: 127
tpdo_lost_cycles: 10              # 100 ms at the bench's 10 ms cycle (3 = 3 ms on the rig)
sdo_timeout_ms: 500                # SDO answers wait behind the stalls too
boot_timeout_ms: 3000
home_offset_m: 0.55              # leg length at encoder zero = fully retracted (electric500)
following_error_window_m: 0.005
following_error_timeout_ms: 20
node_ids: [1, 2, 3, 4, 5, 6]
buses:
  - name: can0
    fd: true
    brs: true
    nominal_bitrate_bps: 1000000
    data_bitrate_bps: 5000000
    legs: [0, 1, 2, 3, 4, 5]
