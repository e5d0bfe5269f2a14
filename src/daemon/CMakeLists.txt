# The daemon: real-time infrastructure, the operator interface, and stictiond.
add_subdirectory(rt)    # stiction_rt: scan timer, latency stats, RT setup, lock-free queues, sd_notify
add_subdirectory(ctl)   # stiction_ctl: control socket server/client, stictionctl
